// --bandlimit against supersampling (issue 19's done-when figures, docs/study.md): for each shader
// and object, a converged reference (the native shader, octaves summed in full, `--ref-spp`
// samples over independent seeds), then the unmodified shader through the VM at each sample count
// and its bandlimited version at 1 and 4 spp; each with its surface-shader CPU time (the median
// of --runs renders), RMSE and largest difference against the reference, and the colour range it
// reached, and its mean difference inside (bias_inside: a wrong mean, as against noise or blur).
// One CSV row per configuration on stdout; --images DIR also writes each image (.png)
// and its difference from the reference, for the study's page of failures. Every render weighs its
// samples by the object's coverage of their cells (RenderOptions::coverage; --point-outline: not).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bench/bench_util.h"
#include "bench/native_shaders.h"
#include "compiler/frontend.h"
#include "runtime/render/image_io.h"
#include "runtime/render/render.h"

using namespace mortar;

namespace {

bc::Program compile(const std::string& path, bool bandlimit) {
    FrontEnd fe;
    bc::Program p;
    if (!fe.run_file(path, {}) || !fe.generate(p, true, bandlimit)) {
        std::fputs(fe.report().c_str(), stderr);
        std::exit(1);
    }
    return p;
}

using mortar::bench::split;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> shaders = {"brick", "wood", "wood_trig", "wood_z", "wood_noise", "marble", "fractalsum"};
    std::vector<std::string> objects = {"plane", "sphere"};
    std::vector<int> spps = {1, 4, 16, 64};
    int size = 256, ref_spp = 1024, runs = 3, threads = 2;
    std::string images;
    std::vector<std::pair<std::string, std::vector<float>>> params;  // --param name=value, on the surface
    bool coverage = true;  // every render weighs its samples by the object's coverage (stages/coverage.h)
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "bench_bandlimit: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--shaders") shaders = split(next());
        else if (a == "--objects") objects = split(next());
        else if (a == "--spps") {
            spps.clear();
            for (const auto& v : split(next())) spps.push_back(std::atoi(v.c_str()));
        } else if (a == "--size") size = std::atoi(next().c_str());
        else if (a == "--ref-spp") ref_spp = std::atoi(next().c_str());
        else if (a == "--runs") runs = std::atoi(next().c_str());
        else if (a == "--images") images = next();
        else if (a == "--point-outline") coverage = false;
        else if (a == "--param") {
            const std::string nv = next();
            const size_t eq = nv.find('=');
            char* end = nullptr;
            const float value = eq == std::string::npos ? 0.0f : std::strtof(nv.c_str() + eq + 1, &end);
            if (eq == std::string::npos || eq == 0 || !end || *end != '\0' || end == nv.c_str() + eq + 1) {
                std::fprintf(stderr, "bench_bandlimit: --param wants name=number, not '%s'\n", nv.c_str());
                return 2;
            }
            params.push_back({nv.substr(0, eq), {value}});
        }
        else {
            std::fprintf(stderr,
                         "usage: bench_bandlimit [--shaders a,b] [--objects plane,sphere] [--spps 1,4,16] [--size N]\n"
                         "                       [--ref-spp N] [--runs N] [--images DIR] [--point-outline] [--param name=value]\n");
            return 2;
        }
    }
    const std::string dir = std::string(MORTAR_SOURCE_DIR) + "/shaders/";
    std::vector<render::ShaderInstance> lights = {
        {compile(dir + "ambientlight.sl", false), {{"intensity", {0.2f}}}, {}},
        {compile(dir + "distantlight.sl", false), {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}}, {}}};
    std::printf("shader,object,technique,spp,surface_seconds,rmse,rmse_inside,bias_inside,max_error,min_value,max_value\n");
    for (const auto& shader : shaders) {
        const bc::Program plain = compile(dir + shader + ".sl", false), smooth = compile(dir + shader + ".sl", true);
        for (const auto& object : objects) {
            render::RenderOptions base;
            base.width = base.height = size;
            base.object = object == "plane" ? render::Object::Plane : render::Object::Sphere;
            base.threads = threads;
            base.coverage = coverage;
            // The reference: batches of 64 spp with their own seeds, averaged.
            std::vector<double> ref, coverage;
            const int batch = std::min(64, ref_spp);
            for (int b = 0; b < ref_spp / batch; ++b) {
                render::RenderOptions o = base;
                o.spp = batch;
                o.seed = 1001 + static_cast<uint32_t>(b);
                native::NativeOptions no;
                no.clampoctaves = false;
                render::Image img;
                render::RenderStats st;
                std::string err;
                if (!render::render_native(native::surface_for(shader, no), lights, o, img, st, err)) {
                    std::fprintf(stderr, "bench_bandlimit: %s: %s\n", shader.c_str(), err.c_str());
                    return 1;
                }
                if (ref.empty()) ref.assign(img.rgb.size(), 0.0);
                if (coverage.empty()) coverage.assign(img.alpha.size(), 0.0);
                for (size_t k = 0; k < ref.size(); ++k) ref[k] += img.rgb[k];
                for (size_t k = 0; k < coverage.size(); ++k) coverage[k] += img.alpha[k];
            }
            for (double& v : ref) v /= ref_spp / batch;
            for (double& v : coverage) v /= ref_spp / batch;
            // The pixels no silhouette reaches (they and their 8 neighbours fully covered): no
            // surface shader can filter the object's outline, so these show the shading's error alone.
            std::vector<bool> inside(static_cast<size_t>(size) * static_cast<size_t>(size), false);
            for (int y = 1; y + 1 < size; ++y)
                for (int x = 1; x + 1 < size; ++x) {
                    bool all = true;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) all = all && coverage[static_cast<size_t>((y + dy) * size + x + dx)] >= 1.0;
                    inside[static_cast<size_t>(y * size + x)] = all;
                }
            auto measure = [&](const std::string& technique, const bc::Program& program, int spp) {
                std::vector<double> seconds;
                render::Image img;
                for (int r = 0; r < runs; ++r) {
                    render::RenderOptions o = base;
                    o.spp = spp;
                    o.seed = 1;
                    o.threads = 1;  // the surface shader's CPU time, without a second thread's contention
                    render::ShaderInstance surface{program, params, {}};
                    render::RenderStats st;
                    std::string err;
                    if (!render::render(surface, lights, o, img, st, err)) {
                        std::fprintf(stderr, "bench_bandlimit: %s: %s\n", shader.c_str(), err.c_str());
                        std::exit(1);
                    }
                    seconds.push_back(st.surface_seconds);
                }
                double sum = 0, worst = 0, lo = INFINITY, hi = -INFINITY, sum_in = 0, bias_in = 0;
                size_t count_in = 0;
                for (size_t k = 0; k < ref.size(); ++k) {
                    const double d = img.rgb[k] - ref[k];
                    sum += d * d;
                    if (inside[k / 3]) {
                        sum_in += d * d;
                        bias_in += d;
                        ++count_in;
                    }
                    worst = std::max(worst, std::fabs(d));
                    lo = std::min(lo, static_cast<double>(img.rgb[k]));
                    hi = std::max(hi, static_cast<double>(img.rgb[k]));
                }
                std::printf("%s,%s,%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", shader.c_str(), object.c_str(), technique.c_str(),
                            spp, median(seconds), std::sqrt(sum / static_cast<double>(ref.size())),
                            std::sqrt(sum_in / static_cast<double>(std::max<size_t>(count_in, 1))),
                            bias_in / static_cast<double>(std::max<size_t>(count_in, 1)), worst, lo, hi);
                std::fflush(stdout);
                if (!images.empty()) {
                    std::string err;
                    const std::string stem = fmt::format("{}/{}_{}_{}_{}", images, shader, object, technique, spp);
                    render::Image diff = img;
                    for (size_t k = 0; k < ref.size(); ++k)
                        diff.rgb[k] = static_cast<float>(std::min(1.0, 0.5 + 4.0 * (img.rgb[k] - ref[k])));
                    if (!render::write_image(stem + ".png", img, err) || !render::write_image(stem + "_diff.png", diff, err))
                        std::fprintf(stderr, "bench_bandlimit: %s\n", err.c_str());
                }
            };
            for (int spp : spps) measure("supersampling", plain, spp);
            for (int spp : {1, 4}) measure("bandlimit", smooth, spp);
            if (!images.empty()) {
                render::Image img;
                img.width = img.full_width = img.height = img.full_height = size;
                img.rgb.assign(ref.begin(), ref.end());
                std::string err;
                if (!render::write_image(fmt::format("{}/{}_{}_reference.png", images, shader, object), img, err))
                    std::fprintf(stderr, "bench_bandlimit: %s\n", err.c_str());
            }
        }
    }
    return 0;
}
