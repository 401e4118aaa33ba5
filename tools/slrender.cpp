// slrender: renders a shader on a plane or a sphere and writes an image.
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "tools/cli.h"

#include "runtime/render/image_io.h"
#include "runtime/render/render.h"
#include "runtime/render/shadow_map.h"
#include "tools/interrupt.h"
#include "tools/serve.h"
#include "tools/tool_util.h"
#include "tools/watch.h"

namespace {

using namespace mortar;

// SHADER[:name=value,...]: a component list continues the previous setting (from=0,1,-4).
// `kind` is the kind of shader the option takes (a light, a displacement, an atmosphere, an imager).
bool parse_shader_spec(const std::string& spec, bc::ShaderKind kind, const std::vector<std::string>& includes,
                       render::ShaderInstance& out, std::string& error) {
    auto colon = spec.find(':');
    std::string name = spec.substr(0, colon);
    const char* what = kind == bc::ShaderKind::Light ? "light"
                     : kind == bc::ShaderKind::Volume ? "volume shader"
                     : kind == bc::ShaderKind::Imager ? "imager shader"
                                                       : "displacement shader";
    if (!tools::load_named_shader(name, includes, out.program, error)) {
        if (error.empty()) error = fmt::format("{} '{}' does not compile", what, name);
        return false;
    }
    if (out.program.kind != kind) {
        const char* kind_name = bc::shader_kind_name(out.program.kind);
        error = fmt::format("'{}' is {} {} shader, not {} {}", name, kind_name[0] == 'i' ? "an" : "a", kind_name,
                            kind == bc::ShaderKind::Imager ? "an" : "a", what);
        return false;
    }
    if (colon == std::string::npos) return true;
    std::vector<std::string> settings;
    std::string rest = spec.substr(colon + 1), item;
    size_t start = 0;
    while (start <= rest.size()) {
        size_t comma = rest.find(',', start);
        item = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (item.find('=') != std::string::npos || settings.empty())
            settings.push_back(item);
        else
            settings.back() += "," + item;
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    for (const auto& s : settings) {
        tools::ParamValue v;
        if (!tools::parse_param(out.program, s, v, error)) return false;
        if (v.is_string) out.string_params.emplace_back(v.name, v.text);
        else out.params.emplace_back(v.name, v.numbers);
    }
    return true;
}

// slrender --shadowmap: the depth map of the scene from the camera given, written as a TIFF.
int make_shadow_map(const std::string& spec, render::Object object, int width, int height, const std::string& output) {
    render::ShadowCamera cam;
    std::string error;
    if (!render::parse_shadow_camera(spec, cam, error)) {
        std::fprintf(stderr, "error: --shadowmap %s: %s\n", spec.c_str(), error.c_str());
        return 2;
    }
    if (output.empty()) {
        std::fprintf(stderr, "error: --shadowmap needs -o FILE for the map\n");
        return 2;
    }
    auto t0 = std::chrono::steady_clock::now();
    DepthMap map;
    if (!render::render_depth_map(object, cam, width, height, map, error)) {
        std::fprintf(stderr, "error: --shadowmap %s: %s\n", spec.c_str(), error.c_str());
        return 2;
    }
    if (!render::write_depth_map(output, map, error)) {
        std::fprintf(stderr, "error: %s: %s\n", output.c_str(), error.c_str());
        return 1;
    }
    std::printf("slrender: wrote %s (%dx%d shadow map from %g,%g,%g toward %g,%g,%g, %.2f s)\n", output.c_str(), width, height,
                cam.from.x, cam.from.y, cam.from.z, cam.to.x, cam.to.y, cam.to.z,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"slrender: render a shader on a plane or a sphere and write an image.\n"
                 "With no shader it renders the lecture's brick shader on a sphere.\n"
                 "With no --light, the default rig lights the scene: ambientlight (intensity 0.2) and a\n"
                 "distantlight from the upper left behind the camera (from -1,1.5,-2 to the origin).\n"
                 "Exit status: 0 success, 1 a shader, render or output error, 2 a usage error."};
    app.set_version_flag("--version", std::string("slrender (Mortar) ") + tools::kVersion);
    std::string shader, output, object = "sphere", filter = "box", noise_name = "gradient", displacement, environment, atmosphere, imager;
    std::vector<int> res{512, 512};
    int spp = 1, threads = 1;
    uint32_t seed = 1;
    std::vector<std::string> params, lights, includes, aovs;
    std::vector<float> camera, look_at, background;
    bool progress = false;
    float fov = 30.0f;
    bool stats = false, check_nan = false, profile = false, bandlimit = false, coverage = false,
         point_outline = false;
    std::vector<float> crop;
    app.add_option("shader", shader, "the surface shader: a .sl or .slo file, or a shipped shader's name (default: brick)");
    app.add_option("-o,--output", output, "the image to write; the format follows the extension (default: NAME.png)");
    app.add_option("--object", object, "what to shade")->check(CLI::IsMember({"plane", "sphere", "sphere+plane"}));
    std::string shadowmap;
    app.add_option("--shadowmap", shadowmap,
                   "render no image but the shadow map (a TIFF of depths with PRMan's worldtocamera and worldtoscreen) "
                   "of --object as a light at from sees it: from=X,Y,Z,to=X,Y,Z[,fov=DEGREES|coneangle=RADIANS|"
                   "ortho=HALF]; --res sets its size, -o its file")
        ->type_name("CAMERA");
    app.add_option("--res", res, "image size in pixels")->expected(2)->type_name("W H");
    app.add_option("--spp", spp, "samples per pixel, stratified and jittered")->check(CLI::Range(1, 4096));
    app.add_option("--aov", aovs, "also write an output varying parameter of the shader as extra channels (EXR only)")
        ->type_name("NAME");
    app.add_option("--filter", filter, "pixel reconstruction: box, or gaussian (radius 1.5 pixels)")
        ->check(CLI::IsMember({"box", "gaussian"}));
    app.add_flag("--bandlimit", bandlimit, "shade with the surface shader's smoothed version (slc --bandlimit): each "
                                           "nonlinear operation averaged over the sample's footprint; turns on "
                                           "--coverage too, since no shader can smooth the object's outline");
    CLI::Option* coverage_flag =
        app.add_flag("--coverage", coverage, "weigh each sample by the part of its cell the object covers (shaded inside "
                                             "it): outlines without stair steps, at 1 spp as at many");
    app.add_flag("--point-outline", point_outline, "with --bandlimit, leave the outline point-sampled (no --coverage)")
        ->excludes(coverage_flag);
    app.add_option("--seed", seed, "seed of the jitter and of random()");
    app.add_option("--noise", noise_name, "the noise behind noise(), snoise() and pnoise(): gradient (the lecture's), "
                                          "value, improved (Perlin 2002) or simplex")
        ->check(CLI::IsMember({"gradient", "value", "improved", "simplex"}));
    app.add_option("--param", params, "set a shader parameter: NAME=V1[,V2,...] or NAME=\"text\"")->type_name("NAME=VALUE");
    app.add_option("--light", lights, "add a light: SHADER[:name=value,...] (replaces the default rig)")->type_name("SPEC");
    app.add_option("--displacement", displacement,
                   "run a displacement shader before the surface: SHADER[:name=value,...]; rays hit the undisplaced "
                   "object, so it bumps the shading without moving the silhouette")
        ->type_name("SPEC");
    app.add_option("--atmosphere", atmosphere,
                   "a volume shader run after the surface on every hit, changing Ci and Oi along the eye ray "
                   "(RenderMan's Atmosphere: fog, depthcue): SHADER[:name=value,...]")
        ->type_name("SPEC");
    app.add_option("--imager", imager,
                   "an imager shader run on every pixel after filtering, with Ci and alpha writable (RenderMan's "
                   "Imager: background, exposure): SHADER[:name=value,...]; pixels the object misses start black "
                   "with alpha 0, so --background is not drawn")
        ->type_name("SPEC");
    app.add_option("--environment", environment,
                   "an environment map (lat-long, a cube cross, or six faces NAME_%s.EXT) drawn behind the object; "
                   "shaders reach it by name and as "
                   "environment(\"raytrace\", R) and trace()")
        ->type_name("FILE");
    app.add_option("--camera", camera, "camera position in world space (default 0 0 -4.7)")->expected(3)->type_name("X Y Z");
    app.add_option("--look-at", look_at, "the point the camera looks at (default: the origin)")->expected(3)->type_name("X Y Z");
    app.add_flag("--progress", progress, "show the progress bar even when stderr is not a terminal");
    app.add_option("--fov", fov, "field of view in degrees")->check(CLI::Range(1.0, 170.0));
    app.add_option("--background", background, "background colour (linear)")->expected(3)->type_name("R G B");
    app.add_option("--threads", threads, "worker threads (the image is the same for any count)")->check(CLI::Range(1, 256));
    app.add_option("--crop", crop, "render only this window of the frame (RenderMan's CropWindow, fractions of the "
                                   "frame); the image keeps the full frame as its display window")
        ->expected(4)->type_name("X0 X1 Y0 Y1");
    app.add_flag("--stats", stats, "print the time spent compiling, shading and writing, and the VM's instructions per sample");
    app.add_flag("--profile", profile, "print where the surface shader's time goes, per source line (its includes' "
                                       "too), most expensive first: share of VM time, instructions, instructions x "
                                       "lanes, the builtins that dominate each line");
    app.add_flag("--check-nan", check_nan, "trace the first NaN or infinity to the shader line and instruction that made it");
    app.add_option("-I", includes, "#include search path for a .sl file")->type_name("DIR")->allow_extra_args(false);
    std::string serve_port;
    auto* serve = app.add_option("--serve", serve_port, "serve a live preview (editor, controls, image) on "
                                                        "http://127.0.0.1:PORT/ (default 8731; 0: any free port)")
                      ->expected(0, 1)->type_name("[PORT]");
    bool watch = false;
    app.add_flag("--watch", watch, "render, then render again each time the shader file or a file it #includes changes, "
                                   "until Ctrl-C; a failed compile or render keeps the last good image")
        ->excludes(serve);
    std::string simd_target;
    tools::add_simd_option(app, simd_target);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    if (int status = tools::apply_simd_option(simd_target); status >= 0) return status;
    auto object_of = [](const std::string& name) {
        return name == "plane" ? render::Object::Plane : name == "sphere" ? render::Object::Sphere : render::Object::SpherePlane;
    };
    if (!shadowmap.empty()) return make_shadow_map(shadowmap, object_of(object), res[0], res[1], output);
    if (serve->count()) {
        // The scene comes from the same flags as a render's; the page sets the image's size,
        // samples, object and parameters itself.
        tools::ServeOptions so;
        so.shader = shader;
        so.includes = includes;
        so.port = serve_port;
        so.threads = app.count("--threads") ? threads : 0;
        std::string error;
        for (const auto& spec : lights) {
            render::ShaderInstance l;
            if (!parse_shader_spec(spec, bc::ShaderKind::Light, includes, l, error)) {
                std::fprintf(stderr, "error: --light %s: %s\n", spec.c_str(), error.c_str());
                return 2;
            }
            so.lights.push_back(std::move(l));
        }
        if (!displacement.empty()) {
            so.displacement.emplace();
            if (!parse_shader_spec(displacement, bc::ShaderKind::Displacement, includes, *so.displacement, error)) {
                std::fprintf(stderr, "error: --displacement %s: %s\n", displacement.c_str(), error.c_str());
                return 2;
            }
        }
        std::error_code ec;
        if (!environment.empty() && !std::filesystem::is_regular_file(environment, ec) &&
            environment.find("%s") == std::string::npos) {
            std::fprintf(stderr, "error: --environment %s: no such file\n", environment.c_str());
            return 2;
        }
        so.environment = environment;
        so.camera.fov = fov;
        for (size_t i = 0; i < camera.size(); ++i) so.camera.position[i] = camera[i];
        for (size_t i = 0; i < look_at.size(); ++i) so.camera.look_at[i] = look_at[i];
        if (!background.empty()) so.background = std::array<float, 3>{background[0], background[1], background[2]};
        for (const char* flag : {"--atmosphere", "--imager"})
            if (app.count(flag)) std::fprintf(stderr, "warning: --serve ignores %s (the preview has no atmosphere or imager stage)\n", flag);
        if (bandlimit) std::fprintf(stderr, "warning: --serve ignores --bandlimit (the preview compiles shaders as written)\n");
        for (const char* flag : {"--output", "--object", "--res", "--spp", "--param", "--aov", "--crop", "--filter",
                                 "--seed", "--noise", "--stats", "--profile", "--check-nan", "--progress"})
            if (app.count(flag))
                std::fprintf(stderr, "warning: --serve ignores %s (the page sets the object, the size, the samples "
                                     "and the parameters)\n", flag);
        return tools::serve(so);
    }
    if (std::string why; watch && !tools::watchable(shader, why)) {
        std::fprintf(stderr, "error: --watch %s\n", why.c_str());
        return 2;
    }
    constexpr int kMaxSide = 16384;
    if (res[0] < 1 || res[1] < 1 || res[0] > kMaxSide || res[1] > kMaxSide) {
        std::fprintf(stderr, "error: --res %d %d: each side must be between 1 and %d pixels\n", res[0], res[1], kMaxSide);
        return 2;
    }
    if (!crop.empty() && !(crop[0] >= 0 && crop[0] < crop[1] && crop[1] <= 1 && crop[2] >= 0 && crop[2] < crop[3] &&
                           crop[3] <= 1)) {
        std::fprintf(stderr, "error: --crop %g %g %g %g: need 0 <= X0 < X1 <= 1 and 0 <= Y0 < Y1 <= 1\n", crop[0], crop[1],
                     crop[2], crop[3]);
        return 2;
    }
    // SIGINT and SIGTERM stop the render at the next grid; nothing half written is left behind.
    tools::catch_interrupts();
    // One compile, render and write; --watch repeats it. Returns the exit status; `sources` (if given)
    // receives the files the compile read.
    bool wrote = false;
    auto render_frame = [&](std::vector<std::string>* sources) -> int {
        auto t0 = std::chrono::steady_clock::now();
        std::string name = shader.empty() ? "brick" : shader, error;
        render::ShaderInstance surface;
        if (!tools::load_named_shader(name, includes, surface.program, error, sources, bandlimit)) {
            if (!error.empty()) std::fprintf(stderr, "error: %s\n", error.c_str());
            return 1;
        }
        if (surface.program.kind != bc::ShaderKind::Surface) {
            std::fprintf(stderr, "error: %s: slrender renders surface shaders; this is a %s shader\n", name.c_str(),
                         bc::shader_kind_name(surface.program.kind));
            return 1;
        }
        for (const auto& p : params) {
            tools::ParamValue v;
            if (!tools::parse_param(surface.program, p, v, error)) {
                std::fprintf(stderr, "error: --param %s\n", error.c_str());
                return 2;
            }
            if (v.is_string) surface.string_params.emplace_back(v.name, v.text);
            else surface.params.emplace_back(v.name, v.numbers);
        }
        std::vector<render::ShaderInstance> rig;
        std::vector<std::string> light_specs = lights;
        if (light_specs.empty()) light_specs = {"ambientlight:intensity=0.2", "distantlight:from=-1,1.5,-2,to=0,0,0"};
        for (const auto& spec : light_specs) {
            render::ShaderInstance l;
            if (!parse_shader_spec(spec, bc::ShaderKind::Light, includes, l, error)) {
                std::fprintf(stderr, "error: --light %s: %s\n", spec.c_str(), error.c_str());
                return lights.empty() ? 1 : 2;
            }
            rig.push_back(std::move(l));
        }
        render::ShaderInstance displacer;
        if (!displacement.empty() &&
            !parse_shader_spec(displacement, bc::ShaderKind::Displacement, includes, displacer, error)) {
            std::fprintf(stderr, "error: --displacement %s: %s\n", displacement.c_str(), error.c_str());
            return 2;
        }
        render::ShaderInstance volume, imaging;
        if (!atmosphere.empty() && !parse_shader_spec(atmosphere, bc::ShaderKind::Volume, includes, volume, error)) {
            std::fprintf(stderr, "error: --atmosphere %s: %s\n", atmosphere.c_str(), error.c_str());
            return 2;
        }
        if (!imager.empty() && !parse_shader_spec(imager, bc::ShaderKind::Imager, includes, imaging, error)) {
            std::fprintf(stderr, "error: --imager %s: %s\n", imager.c_str(), error.c_str());
            return 2;
        }
        if (!imager.empty() && !environment.empty()) {
            std::fprintf(stderr, "error: --imager replaces the background; it cannot be combined with --environment\n");
            return 2;
        }
        std::error_code ec;
        if (!environment.empty() && !std::filesystem::is_regular_file(environment, ec) && environment.find("%s") == std::string::npos) {
            std::fprintf(stderr, "error: --environment %s: no such file\n", environment.c_str());
            return 2;
        }
        if (output.empty()) output = surface.program.str(surface.program.name) + ".png";
        if (!shader.empty() && std::filesystem::exists(shader, ec) && std::filesystem::exists(output, ec) &&
            std::filesystem::equivalent(shader, output, ec)) {
            std::fprintf(stderr, "error: -o %s would overwrite the shader itself\n", output.c_str());
            return 2;
        }
        if (!render::can_write(output, error)) {
            std::fprintf(stderr, "error: -o %s: %s\n", output.c_str(), error.c_str());
            return 2;
        }
        auto t1 = std::chrono::steady_clock::now();
        render::RenderOptions opt;
        opt.width = res[0];
        opt.height = res[1];
        opt.spp = spp;
        opt.seed = seed;
        opt.coverage = coverage || (bandlimit && !point_outline);
        opt.filter = filter == "gaussian" ? render::Filter::Gaussian : render::Filter::Box;
        opt.alpha = false;  // the files carry the colour only
        noise::variant_from_name(noise_name, opt.noise);
        opt.check_nonfinite = check_nan;
        opt.profile = profile;
        std::unique_ptr<TextureSource> textures = render::make_texture_source();
        opt.textures = textures.get();
        opt.environment = environment;
        if (!displacement.empty()) opt.displacement = &displacer;
        if (!atmosphere.empty()) opt.atmosphere = &volume;
        if (!imager.empty()) opt.imager = &imaging;
        opt.aovs = aovs;
        if (!aovs.empty() && std::filesystem::path(output).extension() != ".exr") {
            std::fprintf(stderr, "error: --aov needs an OpenEXR output (.exr), not %s\n", output.c_str());
            return 2;
        }
        opt.threads = threads;
        opt.object = object_of(object);
        opt.camera.fov = fov;
        if (!camera.empty())
            for (int i = 0; i < 3; ++i) opt.camera.position[i] = camera[static_cast<size_t>(i)];
        if (!crop.empty())
            for (int i = 0; i < 4; ++i) opt.crop[i] = crop[static_cast<size_t>(i)];
        if (!look_at.empty())
            for (int i = 0; i < 3; ++i) opt.camera.look_at[i] = look_at[static_cast<size_t>(i)];
        if (!background.empty())
            for (int i = 0; i < 3; ++i) opt.background[i] = background[static_cast<size_t>(i)];
        // A progress bar on a terminal, for renders that take more than half a second.
        bool tty = progress || isatty(fileno(stderr));
        bool drew = false;
        int shown = -1;
        if (tty)
            opt.progress = [&, start = std::chrono::steady_clock::now()](int done, int total) {
                if (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(500) && !drew) return;
                drew = true;
                int width = 40, filled = done * width / total;
                if (done * 100 / total == shown) return;
                shown = done * 100 / total;
                std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(static_cast<size_t>(filled), '#').c_str(),
                             std::string(static_cast<size_t>(width - filled), ' ').c_str(), done * 100 / total);
                if (done == total) std::fputs("\n", stderr);
                std::fflush(stderr);
            };
        render::Image image;
        render::RenderStats st;
        opt.cancel = &tools::interrupted();
        const std::string untouched =
            std::filesystem::exists(output, ec) ? "no image written, " + output + " left as it was" : "no image written";
        if (!render::render(surface, rig, opt, image, st, error)) {
            if (tools::interrupted()) {
                if (drew) std::fputc('\n', stderr);
                tools::stop_for_interrupt("slrender", untouched);
            }
            std::fprintf(stderr, "error: %s\n", error.c_str());
            return 1;
        }
        auto t2 = std::chrono::steady_clock::now();
        auto write = [&](const std::string& file, std::string& e) { return render::write_image(file, image, e, threads); };
        if (!tools::write_unless_interrupted(output, write, "slrender", untouched, error)) {
            std::fprintf(stderr, "error: %s: %s\n", output.c_str(), error.c_str());
            return 1;
        }
        auto t3 = std::chrono::steady_clock::now();
        auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
        std::printf("slrender: wrote %s (%dx%d, %d spp, %s on a %s, %.2f s)\n", output.c_str(), image.width, image.height, spp,
                    surface.program.str(surface.program.name).c_str(), object.c_str(), secs(t0, t3));
        wrote = true;
        if (stats) {
            double samples = static_cast<double>(st.samples);
            // Microseconds: a fast render's shade time over its samples is read from these.
            std::printf("  compile %.6f s, shade %.6f s, write %.6f s; %.0f samples shaded, %.2f M samples/s; "
                        "%.3f VM instructions per sample (%.1f per grid)\n",
                        secs(t0, t1), secs(t1, t2), secs(t2, t3), samples, samples / st.shade_seconds / 1e6,
                        samples > 0 ? static_cast<double>(st.instructions) / samples : 0.0,
                        st.grids ? static_cast<double>(st.instructions) / static_cast<double>(st.grids) : 0.0);
            std::printf("  surface shader: %.4f s of CPU time in the VM over %llu grids, %llu instructions (light "
                        "shaders not counted)\n",
                        st.surface_seconds, static_cast<unsigned long long>(st.grids),
                        static_cast<unsigned long long>(st.instructions));
            if (opt.atmosphere || opt.imager)
                std::printf("  CPU time in the atmosphere %.3f s, in the imager %.3f s\n", st.atmosphere_seconds, st.imager_seconds);
            std::printf("  %llu NaN or infinite samples\n", static_cast<unsigned long long>(st.nonfinite_samples));
        }
        if (profile) {
            tools::SourceLines text;
            std::string table = format_profile(profile_by_line(surface.program, st.profile),
                                               [&](const std::string& f, uint32_t n) { return text.line(f, n); });
            std::fputs(table.c_str(), stdout);
        }
        for (const std::string& w : st.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        if (!st.first_nonfinite.empty()) std::fprintf(stderr, "slrender: first NaN or infinity: %s\n", st.first_nonfinite.c_str());
        if (st.nonfinite_samples > 0)
            std::fprintf(stderr, "warning: %llu samples came out NaN or infinite and were shaded black%s\n",
                         static_cast<unsigned long long>(st.nonfinite_samples),
                         check_nan ? "" : " (--check-nan traces the first one to its shader line)");
        std::fflush(stdout);
        return 0;
    };
    if (!watch) return render_frame(nullptr);
    int status = tools::watch(shader, [&](std::vector<std::string>& sources) { return render_frame(&sources); });
    if (tools::interrupted())
        tools::stop_for_interrupt("slrender", wrote ? "stopped watching; " + output + " holds the last good render"
                                                    : "stopped watching; no image written");
    return status;
}
