/* RI 3.2 section 11.1 writes float constants as in C without a suffix; classic shaders ported from C
   carry C's float suffix (`0.0f`, `1.5F`), which Aqsis and BMRT read as the same number. */
surface t()
{
    float a = 0.5f, b = 1.5F, c = 2.f, d = 1e1f, e = .25f;
    Ci = color(a, b, c);
    Oi = color(d, e, 0.0f);
}
