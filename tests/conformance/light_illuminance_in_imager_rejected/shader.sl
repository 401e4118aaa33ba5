/* illuminance gathers light at a point in space (RI 3.2 section 13.3), which an imager shader, run on
   finished pixels, does not have: PRMan and BMRT allowed it in surface and volume shaders only. */
imager i()
{
    illuminance(P) {
        Ci += Cl;
    }
}
