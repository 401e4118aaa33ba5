/* the dot operator `.` (RI 3.2 section 13.1: the dot product of two points, vectors or normals, a
   float) keeps the uniformity of its operands (section 11.7): two uniform vectors give a uniform
   float that a uniform variable can hold, a varying operand a varying one. It binds tighter than
   `*` and `+` and looser than unary minus, so `-N . dir` is (-N) . dir. With N = (0,0,-1),
   dir = (0,0,1), P = (u,0,0) on u = 0, 0.5, 1: dir . dir = 1, up . dir = 0, -N . dir = 1,
   P . (1,0,0) = u, and 2 * dir . dir + 1 = 3. In the loop, whose condition varies (i < 2u: 0, 1,
   2 repetitions), acc adds dir . dir each time, and each point reads it as its own count: -1 (no
   repetition), 1, 2. */
surface t(uniform vector dir = vector(0, 0, 1))
{
    uniform float k = dir . dir;
    uniform vector up = (0, 1, 0);
    uniform float zero = up . dir;
    uniform float three = 2 * dir . dir + 1;
    float facing = -N . dir;
    float along = P . (1, 0, 0);
    uniform float acc = 0;
    float i = 0, seen = -1;
    while (i < u * 2) {
        acc += dir . dir;
        seen = acc;
        i += 1;
    }
    Ci = color(k, zero, facing);
    Oi = color(along, three, seen);
}
