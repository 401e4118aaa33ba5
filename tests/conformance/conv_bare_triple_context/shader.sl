/* a bare parenthesised triple `(a, b, c)` is a triple constant of whatever type its context asks for
   (RI 3.2 sections 11.2 and 11.3 write color and point constants that way; BMRT and PRMan read
   `Cs * (1, .8, .2)` as a color). Contexts: the other operand of an operator, the type the
   expression is assigned to, a builtin's or a function's parameter. Cs = 1, so Cs * (1, .5, .25)
   = (1, .5, .25); (0.25, 0.5, 0.5) * 2 assigned to Oi is the color (.5, 1, 1); mix((1,0,0), Cs,
   0.5) = (1, .5, .5); half((1, 1, 0)) = (.5, .5, 0); P + (1, 2, 3) on P = (u, 0, 0), u = 0, 0.5, 1,
   is (1+u, 2, 3); Cs == (1, 1, 1) is 1. */
color half(color c) { return c * 0.5; }

surface t()
{
    Ci = Cs * (1, .5, .25);
    Oi = (0.25, 0.5, 0.5) * 2;
    color m = mix((1, 0, 0), Cs, 0.5);
    color h = half((1, 1, 0));
    P = P + (1, 2, 3);
    float same = Cs == (1, 1, 1) ? 1 : 0;
    N = normal(m + h + same);
}
