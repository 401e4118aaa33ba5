// slrender's cost: the lecture's brick on a sphere at 1024x1024, 1 spp, through the VM and through
// the native C++ brick in the same renderer, with 1 and 2 threads, in one run. Prints the medians,
// the VM/native ratio, the 2-thread speed-up and the largest difference between the two images.
// Then the renderer's own cost per sample: a flat shader (Ci = (u, v, 0.5)) on the sphere at
// 1024x1024 on 1 thread, shade time over samples shaded, and the same from another slrender
// (`bench_render RUNS OLD_SLRENDER`: its --stats, run as a process) for comparison.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <cstring>
#include <string>
#include <vector>

#include "bench/native_shaders.h"
#include "compiler/frontend.h"
#include "runtime/render/render.h"

using namespace mortar;

namespace {

render::ShaderInstance compile(const std::string& path) {
    FrontEnd fe;
    render::ShaderInstance s;
    if (!fe.run_file(path, {}) || !fe.generate(s.program)) {
        std::fputs(fe.report().c_str(), stderr);
        std::exit(1);
    }
    return s;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    int runs = argc > 1 ? std::atoi(argv[1]) : 5;
    const std::string shaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";
    render::ShaderInstance brick = compile(shaders + "brick.sl");
    render::ShaderInstance ambient = compile(shaders + "ambientlight.sl");
    ambient.params = {{"intensity", {0.2f}}};
    render::ShaderInstance key = compile(shaders + "distantlight.sl");
    key.params = {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}};
    std::vector<render::ShaderInstance> lights{ambient, key};
    render::RenderOptions opt;
    opt.width = opt.height = 1024;
    render::NativeSurface native = native::surface_for("brick");

    std::vector<double> vm1, vm2, nat1, nat2;
    render::Image img_vm, img_native;
    render::RenderStats stats;
    std::string err;
    for (int r = 0; r < runs; ++r) {
        for (int threads : {1, 2}) {
            opt.threads = threads;
            auto t0 = std::chrono::steady_clock::now();
            if (!render::render(brick, lights, opt, img_vm, stats, err)) return std::fprintf(stderr, "%s\n", err.c_str()), 1;
            auto t1 = std::chrono::steady_clock::now();
            if (!render::render_native(native, lights, opt, img_native, stats, err)) return std::fprintf(stderr, "%s\n", err.c_str()), 1;
            auto t2 = std::chrono::steady_clock::now();
            (threads == 1 ? vm1 : vm2).push_back(std::chrono::duration<double>(t1 - t0).count());
            (threads == 1 ? nat1 : nat2).push_back(std::chrono::duration<double>(t2 - t1).count());
        }
    }
    float diff = 0;
    for (size_t i = 0; i < img_vm.rgb.size(); ++i) diff = std::max(diff, std::abs(img_vm.rgb[i] - img_native.rgb[i]));
    double v1 = median(vm1), v2 = median(vm2), n1 = median(nat1), n2 = median(nat2);
    std::printf("brick on a sphere, 1024x1024, 1 spp (medians of %d runs): VM %.3f s (1 thread), %.3f s (2 threads); "
                "native %.3f s, %.3f s; VM/native %.2f (1 thread), %.2f (2 threads); 2-thread speed-up VM %.2f, native %.2f; "
                "max |VM - native| = %g\n",
                runs, v1, v2, n1, n2, v1 / n1, v2 / n2, v1 / v2, n1 / n2, static_cast<double>(diff));

    // The renderer per sample, with a shader that costs next to nothing.
    const std::string flat_sl = shaders + "../bench/shaders/equal_work/flat.sl";
    render::ShaderInstance flat = compile(flat_sl);
    opt.threads = 1;
    std::vector<double> per_sample, vm_share, old_per_sample;
    for (int r = 0; r < runs; ++r) {
        if (!render::render(flat, lights, opt, img_vm, stats, err)) return std::fprintf(stderr, "%s\n", err.c_str()), 1;
        per_sample.push_back(stats.shade_seconds / static_cast<double>(stats.samples) * 1e9);
        vm_share.push_back(stats.surface_seconds / static_cast<double>(stats.samples) * 1e9);
        if (argc > 2) {
            // The other build's --stats line: "shade S s, ...; N samples shaded".
            const std::string cmd = std::string(argv[2]) + " " + flat_sl + " --stats --res 1024 1024 --threads 1 -o /tmp/bench_render_old.png 2>&1";
            std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
            char line[512];
            double shade = 0, samples = 0;
            while (p && std::fgets(line, sizeof line, p.get())) {
                const char* at = std::strstr(line, "shade ");
                const char* n = std::strstr(line, "s, write");
                if (at && n) {
                    shade = std::atof(at + 6);
                    const char* semi = std::strchr(n, ';');
                    if (semi) samples = std::atof(semi + 1);
                }
            }
            if (samples > 0) old_per_sample.push_back(shade / samples * 1e9);
        }
    }
    std::printf("renderer per sample (flat shader on the sphere, 1024x1024, 1 thread, medians of %d runs): %.1f ns "
                "(the surface VM's share %.1f ns)",
                runs, median(per_sample), median(vm_share));
    if (!old_per_sample.empty()) std::printf("; %s: %.1f ns", argv[2], median(old_per_sample));
    std::printf("\n");
    return 0;
}
