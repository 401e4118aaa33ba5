/* An imager shader reads and writes Ci, Oi and alpha (RI 3.2 section 12.1, table 12.5, "Predefined
   Imager Shader Variables": Ci and Oi are the output pixel colour and opacity; the standard
   background imager of Appendix A assigns alpha = 1). The grid runner starts alpha at 1. */
imager i()
{
    Ci = color(alpha, 2 * alpha, 0);
    alpha = alpha * 0.25;
    Oi = alpha;
}
