/* shadowpoint: point light shadowed by six maps, one for each direction along the axes */
light
shadowpoint(float intensity = 1;
            color lightcolor = 1;
            point from = point "shader" (0,0,0);
            string sfpx = ""; string sfnx = "";
            string sfpy = ""; string sfny = "";
            string sfpz = ""; string sfnz = "";
            float samples = 16;
            float width = 1;
            float blur = 0;
            float bias = -1;)
{
    float blocked, ax, ay, az;
    vector Ls;

    illuminate(from) {
        /* The map that saw this point: the one whose axis is nearest the direction from the
           light, in the shader's space, where the six maps were rendered (90 degrees each, or a
           little more so that neighbouring maps overlap at the edges). A
           negative bias asks for the renderer's own. */
        Ls = vtransform("shader", L);
        ax = abs(xcomp(Ls));
        ay = abs(ycomp(Ls));
        az = abs(zcomp(Ls));
        blocked = 0;
        if (ax >= ay && ax >= az) {
            if (xcomp(Ls) > 0) {
                if (sfpx != "") blocked = shadow(sfpx, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
            } else {
                if (sfnx != "") blocked = shadow(sfnx, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
            }
        } else if (ay >= az) {
            if (ycomp(Ls) > 0) {
                if (sfpy != "") blocked = shadow(sfpy, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
            } else {
                if (sfny != "") blocked = shadow(sfny, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
            }
        } else {
            if (zcomp(Ls) > 0) {
                if (sfpz != "") blocked = shadow(sfpz, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
            } else {
                if (sfnz != "") blocked = shadow(sfnz, Ps, "samples", samples, "width", width, "blur", blur, "bias", bias);
            }
        }
        /* Inverse-square falloff with distance from the light. */
        Cl = (1 - blocked) * intensity * lightcolor / (L . L);
    }
}
