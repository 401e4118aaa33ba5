/* illuminance in a volume (atmosphere) shader. RI 3.2 section 13.3 describes illuminance for surface
   shaders and is silent on volumes; PRMan and BMRT ran atmospheres that gather light this way (the
   smoke shader of "Advanced RenderMan", Apodaca and Gritz 2000, chapter 12, sums Cl over
   illuminance(P) in a volume shader). Here the one light (Cl = 0.25) is gathered at every point, and
   L points from P toward the light: L = (0.5, 0, -1) - P, so at u = 0 (P = (0,0,0)) L = (0.5, 0, -1). */
volume v()
{
    color gathered = 0;
    vector toward = 0;
    illuminance(P) {
        gathered += Cl;
        toward = L;
    }
    Ci = gathered;
    Oi = color(xcomp(toward), ycomp(toward), zcomp(toward));
}
