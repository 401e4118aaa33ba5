/* shadow() of a map that cannot be read gives 0, unshadowed (and one warning for the file): the
   light is not lost for a missing file. RI 3.2 section 15.8 leaves a missing map to the renderer;
   PRMan warns and returns 0 (its texture errors go to the message log and the lookup returns
   the unshadowed value), which is the rule taken here. */
surface t()
{
    Ci = 0;
    illuminance(P) {
        Ci += Cl;
    }
}
