/* the body of illuminance runs, light by light, at the points each light reaches (RI 3.2 section
   13.3); a uniform variable assigned there is assigned once per light that reaches any point (the
   rule of PRMan and BMRT shaders, as Aqsis's VM implements it; section 11.7 is silent). Both lights
   shine along (0,0,1) onto the grid whose N is (0,0,-1), so both count: 2 at every point. */
surface t()
{
    uniform float lights = 0;
    illuminance(P, N, PI / 2) {
        lights += 1;
    }
    Ci = lights;
}
