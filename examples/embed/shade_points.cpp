// An example host of Mortar's embedding API: compiles shaders from strings, reports diagnostics
// as data, lists and sets parameters, shades a batch of points it made up and renders an image in
// memory. Usage: shade_points [R G B] (the colour given to the constant shader; default 0.25 0.5 0.75).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <mortar/mortar.h>

int main(int argc, char** argv) {
    float colour[3] = {0.25f, 0.5f, 0.75f};
    if (argc == 4)
        for (int i = 0; i < 3; ++i) colour[i] = std::strtof(argv[i + 1], nullptr);
    std::printf("mortar %s, %d points per chunk\n", mortar::version(), mortar::chunk_size());
    mortar::ShadingSystem sys;

    // A mistake: the messages come back as data, and as the text slc would print.
    mortar::CompileResult bad = sys.compile_string("surface oops() {\n    Ci = colr(1, 0, 0);\n}\n", "oops.sl");
    for (const mortar::CompileMessage& m : bad.messages)
        std::printf("message: %s %s:%d:%d: %s\n",
                    m.severity == mortar::MessageSeverity::Error ? "error" : "other", m.file.c_str(), m.line, m.column,
                    m.message.c_str());

    // A constant shader: Ci is exactly the colour set, at every point of the batch.
    mortar::CompileResult flat = sys.compile_string("surface flat(color c = 1; float unused = 2 * 3) { Ci = c; Oi = 1; }",
                                                    "flat.sl");
    if (!flat.ok()) {
        std::fputs(flat.text.c_str(), stderr);
        return 1;
    }
    for (const mortar::ParamInfo& p : flat.shader.params()) {
        std::printf("param: %s %s %s =", p.varying ? "varying" : "uniform", mortar::param_type_name(p.type), p.name.c_str());
        for (float v : p.default_value) std::printf(" %g", v);
        std::printf("\n");
    }
    std::string error;
    if (!flat.shader.set_param("c", {colour[0], colour[1], colour[2]}, &error)) {
        std::fprintf(stderr, "set_param: %s\n", error.c_str());
        return 1;
    }
    const size_t n = 1000;  // not a multiple of the chunk size, on purpose
    std::vector<float> s(n), t(n);
    for (size_t i = 0; i < n; ++i) {
        s[i] = static_cast<float>(i) / static_cast<float>(n);
        t[i] = static_cast<float>(i % 37) / 37.0f;
    }
    mortar::Batch batch;
    batch.size = n;
    batch.set("s", s.data()).set("t", t.data());
    mortar::BatchResult result;
    if (!sys.run(flat.shader, batch, result, &error)) {
        std::fprintf(stderr, "run: %s\n", error.c_str());
        return 1;
    }
    const std::vector<float>& ci = *result.find("Ci");
    size_t differ = 0;
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) differ += ci[i * 3 + static_cast<size_t>(c)] != colour[c];
    std::printf("constant: %zu points, first Ci %.9g %.9g %.9g, %zu components differ from the colour set\n", n, ci[0],
                ci[1], ci[2], differ);

    // Ci = color(s, t, 0): the batch's own coordinates come back.
    mortar::CompileResult st = sys.compile_string("surface st() { Ci = color(s, t, 0); Oi = 1; }", "st.sl");
    if (!st.ok() || !sys.run(st.shader, batch, result, &error)) {
        std::fprintf(stderr, "st: %s%s\n", st.text.c_str(), error.c_str());
        return 1;
    }
    const std::vector<float>& c2 = *result.find("Ci");
    for (size_t i = 0; i < n; i += 101)
        std::printf("st: point %zu s %.9g t %.9g Ci %.9g %.9g %.9g\n", i, s[i], t[i], c2[i * 3], c2[i * 3 + 1], c2[i * 3 + 2]);

    // The constant shader on the plane, in memory: the centre is the colour, a corner the background.
    mortar::RenderSettings settings;
    settings.width = settings.height = 32;
    settings.object = mortar::Object::Plane;
    mortar::Image image;
    if (!sys.render(flat.shader, settings, image, &error)) {
        std::fprintf(stderr, "render: %s\n", error.c_str());
        return 1;
    }
    const float* centre = image.pixel(16, 16);
    const float* corner = image.pixel(0, 0);
    std::printf("render: %dx%d, centre %.9g %.9g %.9g, corner %.9g %.9g %.9g\n", image.width, image.height, centre[0],
                centre[1], centre[2], corner[0], corner[1], corner[2]);
    return 0;
}
