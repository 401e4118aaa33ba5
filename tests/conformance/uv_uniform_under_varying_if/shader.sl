/* a uniform variable assigned under a varying if is assigned once when any point takes the branch
   (the rule of PRMan and BMRT shaders that Aqsis's shader VM implements: uniform variables are
   written whenever any point is running; RI 3.2 section 11.7 is silent). The then branch runs
   before the else branch. On u = 0, 0.5, 1: only u = 1 takes `u > 0.5`, so x becomes 1; the points
   inside the branch read 1 there (Oi's red). The else branch runs for the other two and adds k = 2:
   x is then 3 at every point of the grid (Ci). y is set only in a branch no point takes (u > 2),
   so it keeps its 5. */
surface t(float k = 2)
{
    uniform float x = 0, y = 5;
    float inside = -1;
    if (u > 0.5) {
        x = 1;
        inside = x;
    } else {
        x += k;
    }
    if (u > 2)
        y = 0;
    Ci = color(x, y, 0);
    Oi = color(inside, 0, 0);
}
