/* exposure: RenderMan's exposure (RiExposure: each component becomes (gain * c)^(1/gamma)) as an
   imager, for renders that want it as a stage of their own. Alpha is left as it is. */
imager exposure(float gain = 1, gamma = 1;)
{
    Ci = pow(gain * Ci, 1 / gamma);
}
