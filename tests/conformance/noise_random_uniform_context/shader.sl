/* random() assigned to a uniform variable gives one number for the grid, as PRMan and BMRT did (RI
   3.2 section 15.1 defines random() in [0, 1) without saying per point or per grid); assigned to a
   varying one it gives one per point. A value that is the same at every point has no derivative,
   so Du of the uniform draws is 0 at every point; the per-point draws differ (not checked: their
   values are not specified). All draws lie in [0, 1]; 0.5 + 0.5 * random() in [0.5, 1]. */
surface t()
{
    uniform float r = random();
    uniform color c = random();
    uniform float h = 0.5 + 0.5 * random();
    float vr = r, vh = h;
    color vc = c;
    Ci = color(r, h, comp(c, 1));
    Oi = color(abs(Du(vr)), abs(Du(vh)), abs(comp(Du(vc), 0)));
    float d = random();
    P = point(d, h, 0);
}
