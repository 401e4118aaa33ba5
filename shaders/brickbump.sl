/* brickbump: the lecture's brick pattern as relief. The mortar joints are grooves: P sinks along
   the normal by `depth` (shader-space units) in the mortar, with a smoothstep shoulder of width
   `bevel` (a fraction of the joint) so the brick edges tilt the normal instead of stepping.
   Pair it with the brick surface: slrender brick --displacement brickbump. */
#define BRICKWIDTH 0.25
#define BRICKHEIGHT 0.08
#define MORTARTHICKNESS 0.01
#define BMWIDTH (BRICKWIDTH+MORTARTHICKNESS)
#define BMHEIGHT (BRICKHEIGHT+MORTARTHICKNESS)
#define MWF (MORTARTHICKNESS*0.5/BMWIDTH)
#define MHF (MORTARTHICKNESS*0.5/BMHEIGHT)

displacement brickbump(uniform float depth = 0.006;
                       uniform float bevel = 0.6;)
{
    float ss = s / BMWIDTH, tt = t / BMHEIGHT;
    if (mod(tt * 0.5, 1) > 0.5)
        ss += 0.5; /* shift alternate rows */
    ss -= floor(ss);
    tt -= floor(tt);
    /* 1 on the brick face, 0 in the middle of a joint, a smooth shoulder between. */
    float w = smoothstep(MWF * (1 - bevel), MWF * (1 + bevel), ss) -
              smoothstep(1 - MWF * (1 + bevel), 1 - MWF * (1 - bevel), ss);
    float h = smoothstep(MHF * (1 - bevel), MHF * (1 + bevel), tt) -
              smoothstep(1 - MHF * (1 + bevel), 1 - MHF * (1 - bevel), tt);
    normal Nn = normalize(N);
    float unit = length(vtransform("shader", vector Nn));
    P -= Nn * (depth * (1 - w * h) / max(unit, 1e-6));
    N = calculatenormal(P);
}
