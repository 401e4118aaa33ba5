/* raylevel() and isshadowray() are BMRT's (and later PRMan's) extensions, not RI 3.2's: raylevel is 0
   for a point seen from the camera and one more for each bounce of a traced ray, isshadowray 1 when
   the point is shaded for a shadow ray. This renderer shades camera rays only: 0 and 0, one value
   for the grid (so they can be assigned to uniform variables). */
surface t()
{
    uniform float level = raylevel(), shadow = isshadowray();
    Ci = color(level, shadow, 1);
}
