/* a light with a uniform and a varying parameter */
light lamp(float intensity = 2; varying float spread = 0.5)
{
    solar(vector(0, 0, 1), 0)
        Cl = intensity * spread;
}
