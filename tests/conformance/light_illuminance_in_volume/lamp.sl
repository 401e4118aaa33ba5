/* a light of colour 0.25 at (0.5, 0, -1) */
light lamp()
{
    illuminate(point(0.5, 0, -1))
        Cl = 0.25;
}
