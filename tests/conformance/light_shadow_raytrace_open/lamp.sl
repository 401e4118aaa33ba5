/* a point light and a distant light, both asking "raytrace" for their shadows */
light lamp()
{
    illuminate(point(0.5, 0, -1))
        Cl = color(1 - shadow("raytrace", Ps), 0, 0);
    solar(vector(0, 0, 1), 0)
        Cl += color(0, 1 - shadow("raytrace", Ps), 0);
}
