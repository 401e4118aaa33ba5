/* shadow()'s four-point form: the filter region given by its corners */
light lamp(string shadowname = "")
{
    illuminate(point(0.5, 0, -1)) {
        point p1 = Ps, p2 = Ps + vector(0.1, 0, 0), p3 = Ps + vector(0, 0.1, 0), p4 = Ps + vector(0.1, 0.1, 0);
        Cl = 1 - shadow(shadowname, p1, p2, p3, p4) - shadow("no-such-map.tex", p1, p2, p3, p4, "samples", 4);
    }
}
