/* shadowdistant: light from far away along one direction, blocked where a shadow map says so */
light
shadowdistant(float intensity = 1;
              color lightcolor = 1;
              point from = point "shader" (0,0,0);
              point to = point "shader" (0,0,1);
              string shadowname = "";
              float samples = 16;
              float width = 1;
              float blur = 0;
              float bias = -1;)
{
    float blocked;

    /* Every point receives the light along to - from; a distant light's map is orthographic
       (slrender --shadowmap ...,ortho=HALF), and "raytrace" casts the ray toward it. */
    solar(to - from, 0.0) {
        blocked = 0;
        if (shadowname != "")
            blocked = shadow(shadowname, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
        Cl = (1 - blocked) * intensity * lightcolor;
    }
}
