/* a light whose shadow map cannot be read */
light lamp(string shadowname = "no-such-map.tex")
{
    illuminate(point(0.5, 0, -1))
        Cl = 1 - shadow(shadowname, Ps, "bias", 0.1);
}
