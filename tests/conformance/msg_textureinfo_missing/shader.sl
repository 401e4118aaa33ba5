/* textureinfo(texturename, paramname, var) returns 1 and sets var when the map can be read and
   paramname names something it knows with var's type; otherwise 0, leaving var as it was
   (RI 3.2 section 15.7). Nothing can be read here, so every query gives 0. */
surface t()
{
    float res[2] = {-1, -2};
    float channels = 5;
    string kind = "unset";
    matrix view = 2;
    float a = textureinfo("no_such_map.tx", "resolution", res);
    float b = textureinfo("no_such_map.tx", "channels", channels);
    float c = textureinfo("no_such_map.tx", "type", kind);
    float d = textureinfo("no_such_map.tx", "viewingmatrix", view);
    Ci = color(a, b, c + d);
    Oi = color(res[0], res[1], channels);
    printf("%s %g\n", kind, comp(view, 1, 1));
}
