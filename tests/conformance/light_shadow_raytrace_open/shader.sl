/* shadow("raytrace", P) casts a ray from P to the light (BMRT's and PRMan's "raytrace" map name,
   RI 3.2 section 15.8's shadow() otherwise): with no objects to meet, as on this bare grid,
   nothing is blocked and it gives 0, inside illuminate and inside solar alike. Each light
   statement's Cl is kept in one component. */
surface t()
{
    Ci = 0;
    illuminance(P) {
        Ci += Cl;
    }
}
