/* a white light along (0,0,1) */
light b()
{
    solar(vector(0, 0, 1), 0)
        Cl = 1;
}
