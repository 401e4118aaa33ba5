/* A volume shader sees P, the end of the ray, I, the ray (RI 3.2 section 12.1, table "Predefined
   Volume Shader Variables": "I: incident ray direction", pointing toward P), E, and Ci and Oi, which
   it attenuates. On the grid runner I = P - E with E = (0, 0, -1); at u = 1, P = (1, 0, 0), so
   I = (1, 0, 1) and length(I) = sqrt(2). The fog formula of Appendix A with distance 1 keeps
   exp(-sqrt(2)) of Ci = 0 and blends toward background 1: Ci = 1 - exp(-length(I)). */
volume v()
{
    float d = 1 - exp(-length(I));
    Ci = mix(Ci, color(1), d);
    Oi = color(xcomp(E), ycomp(E), zcomp(E));
}
