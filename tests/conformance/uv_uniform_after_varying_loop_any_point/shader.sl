/* after a loop whose condition varies, a uniform counter holds the count of the point that stayed
   longest, at every point: the loop repeats while any point's condition holds and each repetition
   assigns the uniform counter once (the rule PRMan and BMRT shaders rely on and Aqsis's shader VM
   implements; RI 3.2 section 11.7 is silent on it). On u = 0, 0.5, 1 the condition i < u * 3 holds
   for 0, 2 and 3 repetitions, so i ends at 3 and n, incremented in the body, at 3 too, everywhere
   in the grid. Only a whole grid shows this: a point run alone would see its own count. */
surface t()
{
    uniform float i;
    uniform float n = 0;
    for (i = 0; i < u * 3; i += 1)
        n += 1;
    Ci = color(i, n, 0);
}
