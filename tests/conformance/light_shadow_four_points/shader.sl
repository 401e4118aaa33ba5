/* shadow(name, P1, P2, P3, P4, ...) takes the filter region's four corners (RI 3.2 section 15.8)
   and returns a float: the fraction blocked, 0 here for an empty name and for a map that cannot
   be read (the same rules as the one-point form). */
surface t()
{
    Ci = 0;
    illuminance(P) {
        Ci += Cl;
    }
}
