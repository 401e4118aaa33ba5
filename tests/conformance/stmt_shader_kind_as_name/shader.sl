/* the shader kinds (surface, displacement, light, volume, imager) start a shader definition (RI 3.2
   section 12); classic shaders also use them as variable names (`color light = ...`), which PRMan and
   BMRT accepted. So a kind's name is a keyword only before a shader's name and '(': here they are
   variables, and a function too. light * surface = (1, 0.5, 0.25) * 0.5; the rest add to 2 + 3 + 4. */
float volume(float a) { return a + 1; }

surface t()
{
    color light = color(1, 0.5, 0.25);
    float surface = 0.5, displacement = 2;
    uniform float imager = 3;
    Ci = light * surface;
    Oi = displacement + imager + volume(3);
}
