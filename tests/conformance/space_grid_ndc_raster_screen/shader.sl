/* "screen", "NDC" and "raster" on a bare grid, which has no camera (RI 3.2 section 4.1.1 defines
   them from the camera; Mortar documents the grid's stand-in in docs/language.md, "Running shaders
   without a renderer"): the grid is the frame seen straight on, so NDC is P itself, raster is NDC
   times the grid's size (4 x 2 here) and screen maps NDC onto the screen window of a frame twice
   as wide as high, [-2, 2] x [-1, 1] with y up (RI's default window for aspect ratio 2).
   At point (3, 1): u = 1, v = 1, P = (1, 1, 0). */
surface t(output varying color sc = 0;)
{
    point n = transform("NDC", P);
    point r = transform("raster", P);
    point s = transform("screen", P);
    Ci = color(xcomp(n), ycomp(n), zcomp(n));
    Oi = color(xcomp(r), ycomp(r), zcomp(r));
    sc = color(xcomp(s), ycomp(s), zcomp(s));
    P = transform("raster", "current", point(2, 1, 0));
}
