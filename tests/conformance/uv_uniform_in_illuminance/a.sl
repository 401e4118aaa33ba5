/* a white light along (0,0,1) */
light a()
{
    solar(vector(0, 0, 1), 0)
        Cl = 1;
}
