/* projected: a texture or a procedural pattern through one of the lecture's sphere
   parametrisations (below), lit like matte. With no texturename it draws a checker of
   `frequency` x `frequency`/2 cells with a thin grid, so the seam, the poles and the stretching of
   each projection show. The derivatives of ss and tt are what they are: near a pole or the seam
   they blow up, and a texture lookup there blurs, which the images in docs/textures.md show. */
/* The lecture's three ways to put 2D texture coordinates on a sphere, as functions of a point in
   shader space (the unit sphere; z is its pole axis and the renderer turns +y toward the camera).
   Each reads the right way round from outside: s grows to the right and t downwards, as in an
   image. None avoids a singularity:

   planar       the lecture's (x, y, z) -> (u, v) = (x, y), with the sphere's front axis (y) in
                the role of the lecture's z: s = (x + 1) / 2, t = (1 - z) / 2. The back hemisphere
                gets the same texture mirrored, and toward the silhouette one texel stretches
                over a whole band of the surface.
   spherical    polar coordinates: longitude and colatitude. A seam at the back (longitude -90
                degrees), and the two poles, where a whole row of the texture collapses into a point.
   cylindrical  longitude and height z, a projection onto the enclosing cylinder: the seam and
                the poles as above, and rows of equal height crowding together toward the poles
                (the spacing in t falls with the cosine of the latitude).
*/
#define PROJ_PI 3.14159265358979

/* Longitude as s: 0.5 at the front (+y), growing to the right seen from outside, seam at the back. */
float longitude_s(point p)
{
    float a = 0.75 - atan(ycomp(p), xcomp(p)) / (2 * PROJ_PI);
    return a - floor(a);
}

void planar_st(point p; output float ss; output float tt)
{
    ss = (xcomp(p) + 1) * 0.5;
    tt = (1 - zcomp(p)) * 0.5;
}

void spherical_st(point p; output float ss; output float tt)
{
    float r = max(length(vector p), 1e-12);
    ss = longitude_s(p);
    tt = acos(clamp(zcomp(p) / r, -1, 1)) / PROJ_PI;
}

void cylindrical_st(point p; output float ss; output float tt)
{
    ss = longitude_s(p);
    tt = (1 - clamp(zcomp(p), -1, 1)) * 0.5;
}

/* The projection named `how` ("planar", "spherical", "cylindrical"); any other name keeps the
   object's own s and t. */
void project_st(string how; point p; output float ss; output float tt)
{
    if (how == "planar")
        planar_st(p, ss, tt);
    else if (how == "spherical")
        spherical_st(p, ss, tt);
    else if (how == "cylindrical")
        cylindrical_st(p, ss, tt);
    else {
        ss = s;
        tt = t;
    }
}

surface projected(uniform string projection = "spherical";
                  uniform string texturename = "";
                  uniform float frequency = 16;
                  uniform float Ka = 1;
                  uniform float Kd = 1;
                  uniform color Ca = color(0.9, 0.85, 0.7);
                  uniform color Cb = color(0.2, 0.35, 0.6);)
{
    float ss, tt;
    project_st(projection, transform("shader", P), ss, tt);
    color Ct;
    if (texturename != "") {
        Ct = color texture(texturename, ss, tt);
    } else {
        float cs = floor(ss * frequency), ct = floor(tt * frequency * 0.5);
        Ct = mod(cs + ct, 2) == 0 ? Ca : Cb;
        /* grid lines at every cell edge, a twentieth of a cell wide */
        float fs = mod(ss * frequency, 1), ft = mod(tt * frequency * 0.5, 1);
        if (fs < 0.05 || ft < 0.05)
            Ct = color(0.05, 0.05, 0.05);
    }
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
