/* a uniform loop counter and a uniform amplitude in a loop whose condition varies (Gritz's fBm:
   `for (i = 0; i < octaves && fw < 1; i += 1)` with fw varying). RI 3.2 section 11.7 defines uniform
   but is silent on assigning one under a varying condition; PRMan and BMRT accepted this loop, with
   the rule Aqsis's shader VM implements: a uniform variable is assigned whenever any point runs the
   assignment, and the loop repeats while any point's condition holds. Every point that runs an
   iteration is in the same one, so inside the loop i and amp are what that point alone would see.
   At u = 0, .25, .5, .75, 1 the width starts at 1, 1/2, 1/4, 1/8, 1/16 and doubles each time, so
   the points run 0, 1, 2, 3 and 3 (octaves stops the last) iterations: sum = 1 + 1/2 + ... over
   them (0, 1, 1.5, 1.75, 1.75) and the last i each saw is -1 (none), 0, 1, 2, 2. */
surface t(uniform float octaves = 3)
{
    float fw = 1, k;
    for (k = 0; k < u * 4; k += 1)
        fw *= 0.5;
    uniform float amp = 1;
    uniform float i;
    float sum = 0, last = -1;
    for (i = 0; i < octaves && fw < 1; i += 1) {
        sum += amp;
        last = i;
        amp *= 0.5;
        fw *= 2;
    }
    Ci = color(sum, last, fw);
}
