/* brick_aa: the lecture's brick, antialiased: the brick/mortar pattern filtered over each sample's footprint with the renderer's pixel filter */
#define BRICKWIDTH 0.25
#define BRICKHEIGHT 0.08
#define MORTARTHICKNESS 0.01
#define BMWIDTH (BRICKWIDTH+MORTARTHICKNESS)
#define BMHEIGHT (BRICKHEIGHT+MORTARTHICKNESS)
#define MWF (MORTARTHICKNESS*0.5/BMWIDTH)
#define MHF (MORTARTHICKNESS*0.5/BMHEIGHT)
/* The gaussian's standard deviation for a footprint of width w: the box's, w / sqrt(12). */
#define GAUSSIANSIGMA(w) ((w) * 0.288675135)
/* The integral from 0 to x of the 1-D brick indicator (1 in the brick, 0 in the mortar at each end). */
#define brickintegral(x, m) (floor(x) * (1 - 2 * (m)) + max(0, (x) - floor(x) - (m)) - max(0, (x) - floor(x) - (1 - (m))))

/* The 1-D brick indicator (1 on [k + m, k + 1 - m] for each whole k, mortar elsewhere) filtered
   with `filter` over [lo, hi]: the filtered steps up at k + m and down at k + 1 - m, for the
   periods k from -2 to 2, which hold every interval inside [-2, 3]. */
float brickrow(float lo, hi, m; string filter)
{
    float r = 0, k;
    for (k = -2; k <= 2; k += 1)
        r += filterstep(k + m, lo, hi, "filter", filter) - filterstep(k + 1 - m, lo, hi, "filter", filter);
    return r;
}

/* The indicator at x in [0, 1) filtered over a footprint of width w (filterwidth's, the width of a
   box with the footprint's variance): with the pixel filter's shape, a box of width w or a gaussian
   of the same variance. A box within three periods is the sum of the three bricks' filtered pulses
   (exact, and cheap: one vectorised builtin each), a wider one the integral's difference; a
   gaussian is the sum of five periods' filtered steps, and beyond what they hold the train's mean
   (its first harmonic is then below 1e-4). */
float brickfiltered(float x, w, m; string filter)
{
    float r;
    if (filter == "gaussian") {
        float sigma = GAUSSIANSIGMA(w);
        if (sigma < 0.6)
            r = brickrow(x - 2 * sigma, x + 2 * sigma, m, "gaussian");
        else
            r = 1 - 2 * m;
    } else {
        if (w < 2)
            r = filteredpulse(m - 1, -m, x, w) + filteredpulse(m, 1 - m, x, w) + filteredpulse(1 + m, 2 - m, x, w);
        else
            r = (brickintegral(x + 0.5 * w, m) - brickintegral(x - 0.5 * w, m)) / w;
    }
    return clamp(r, 0, 1);
}

surface brick_aa(uniform float Ka = 1; uniform float Kd = 1;
                 uniform color Cbrick = color (0.5, 0.15, 0.14);
                 uniform color Cmortar = color (0.5, 0.5, 0.5);)
{
    color Ct;
    normal Nf;
    float ss, tt, swidth, twidth, w, h;
    uniform string filter = "box";

    option("PixelFilter", filter);
    ss = s / BMWIDTH;
    tt = t / BMHEIGHT;
    /* The footprint's extent in ss and tt, taken before the rows' shift (which jumps), and the
       pattern filtered around its centre: the sample's share of the pixel, wherever the jitter put
       the sample in it. */
    swidth = filterwidth(ss);
    twidth = filterwidth(tt);
    ss = filtercenter(ss);
    tt = filtercenter(tt);
    if (mod(tt * 0.5, 1) > 0.5)
        ss += 0.5; /* shift alternate rows */

    w = brickfiltered(ss - floor(ss), swidth, MWF, filter);
    h = brickfiltered(tt - floor(tt), twidth, MHF, filter);

    Ct = mix(Cmortar, Cbrick, w * h);
    Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
