/* pow of a color and a float is Aqsis's extension (RI 3.2 section 15.1 has pow(float, float) only):
   each component raised to the exponent. Mortar accepts it so Aqsis's shaders compile; pow(point,
   float) stays an error. (4, 9, 0.25)^0.5 = (2, 3, 0.5); Cs^2 = 1; on u = 0, 0.5, 1,
   (u, 2u, 1)^2 = (u*u, 4u*u, 1). */
surface t()
{
    Ci = pow(color(4, 9, 0.25), 0.5);
    Oi = pow(Cs, 2);
    color c = pow(color(u, 2 * u, 1), 2);
    P = point(c);
}
