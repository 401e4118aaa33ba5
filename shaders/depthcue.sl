/* depthcue: the standard RenderMan depth cue (RI 3.2, Appendix A.4). Between mindistance and
   maxdistance, measured as depth() measures (0 at the near clipping plane, 1 at the far one), the
   surface fades linearly to the background colour; nearer it is untouched, farther it is all
   background. */
volume depthcue(float mindistance = 0, maxdistance = 1; color background = 0;)
{
    float fade = clamp((depth(P) - mindistance) / (maxdistance - mindistance), 0, 1);
    Ci = mix(Ci, background, fade);
    Oi = mix(Oi, color(1, 1, 1), fade);
}
