/* background: the standard RenderMan imager (RI 3.2, Appendix A.6). Whatever the objects leave
   uncovered (1 - alpha of each pixel) is filled with the background colour, and the pixel becomes
   opaque. */
imager background(color background = 1;)
{
    Ci += (1 - alpha) * background;
    Oi = 1;
    alpha = 1;
}
