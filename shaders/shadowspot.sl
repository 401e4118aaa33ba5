/* shadowspot: spotlight whose light is blocked where a shadow map (or "raytrace") says so */
light
shadowspot(float intensity = 1;
           color lightcolor = 1;
           point from = point "shader" (0,0,0);
           point to = point "shader" (0,0,1);
           float coneangle = radians(30);
           float conedeltaangle = radians(5);
           float beamdistribution = 2;
           string shadowname = "";
           float samples = 16;
           float width = 1;
           float blur = 0;
           float bias = -1;)
{
    uniform vector A = (to - from) / length(to - from);
    float cosangle, atten, blocked;

    illuminate(from, A, coneangle) {
        cosangle = (L . A) / length(L);
        /* The spotlight's beam: brightest on the axis, inverse-square with distance, fading
           out over the outer conedeltaangle of the cone. */
        atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(cos(coneangle), cos(coneangle - conedeltaangle), cosangle);
        /* No map named: unshadowed. A negative bias asks for the renderer's own. */
        blocked = 0;
        if (shadowname != "")
            blocked = shadow(shadowname, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
        Cl = (1 - blocked) * atten * intensity * lightcolor;
    }
}
