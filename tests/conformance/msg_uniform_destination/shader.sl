/* message passing into uniform variables (RI 3.2 section 15.9: lightsource() returns 1 and sets the
   variable when the light has the named parameter with the variable's type, else 0 and leaves it
   alone). A uniform variable holds one value for the grid, so it takes a uniform parameter: the
   light's uniform `intensity` (2) arrives in k and the call returns 1. The light's varying `spread`
   has no one value to give, so w keeps its -1 and the call returns 0 (Mortar's rule, where the
   specification is silent). A varying variable takes either. */
surface t()
{
    uniform float k = -1, w = -1;
    float found_k = -1, found_w = -1, spread = -1;
    illuminance(P) {
        found_k = lightsource("intensity", k);
        found_w = lightsource("spread", w);
        lightsource("spread", spread);
    }
    Ci = color(k, found_k, 0);
    Oi = color(w, found_w, spread);
}
