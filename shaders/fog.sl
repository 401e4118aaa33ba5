/* fog: the standard RenderMan atmosphere (RI 3.2, Appendix A.4). Light along the eye ray is
   absorbed exponentially with the distance travelled, and replaced by the fog's own colour: after
   a length d of fog the surface keeps exp(-d / distance) of itself. Opacity goes toward full in
   the same proportion, so fogged objects also hide what is behind them. */
volume fog(float distance = 1; color background = 0;)
{
    float travelled = length(I);
    float veil = 1 - exp(-travelled / distance);
    Ci = mix(Ci, background, veil);
    Oi = mix(Oi, color(1, 1, 1), veil);
}
