/* shadow() with an empty map name is unshadowed: it returns 0, so Cl keeps the whole light.
   RI 3.2 section 15.8 (shadow: "the fraction of the light blocked", 0 where nothing blocks it)
   says nothing of an empty name; PRMan's shipped shadowspot and shadowdistant default
   shadowname to "" and mean "no shadow", and PRMan returns 0 for it without opening a file. */
surface t()
{
    Ci = 0;
    illuminance(P) {
        Ci += Cl;
    }
}
