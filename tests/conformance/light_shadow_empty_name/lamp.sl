/* a light whose shadow map name is empty, as shadowspot's default */
light lamp(string shadowname = "")
{
    illuminate(point(0.5, 0, -1))
        Cl = 1 - shadow(shadowname, Ps, "samples", 16, "blur", 0.1);
}
