// The VM against native C++ on the lecture's brick pattern: 1024x1024 points, one thread, the
// same builtin code on both sides. Prints each side's median, their ratio, and the VM's
// instructions per point. Both sides read s and t from the same arrays, 16x16 points a grid.
// Then the equal-work table: the four shaders other shading systems are measured on
// (bench/shaders/equal_work) plus fractalsum and wood_noise, per point on one thread at the
// scalar SIMD target and the best one, as (T(2048^2 grid) - T(1024^2 grid)) / (3 * 1024^2).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/native_shaders.h"
#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/simd.h"
#include "runtime/vm.h"

namespace {

constexpr int kSide = 1024, kTile = 16;

struct Inputs {
    std::vector<float> s, t;  // tile-major: each run of 256 values is one 16x16 grid
    Inputs() {
        for (int ty = 0; ty < kSide; ty += kTile)
            for (int tx = 0; tx < kSide; tx += kTile)
                for (int j = 0; j < kTile; ++j)
                    for (int i = 0; i < kTile; ++i) {
                        s.push_back(static_cast<float>(tx + i) / (kSide - 1));
                        t.push_back(static_cast<float>(ty + j) / (kSide - 1));
                    }
    }
};

const Inputs& inputs() {
    static const Inputs in;
    return in;
}

mortar::bc::Program compile(const std::string& path) {
    mortar::FrontEnd fe;
    mortar::bc::Program p;
    if (!fe.run_file(path, {}) || !fe.generate(p)) {
        std::fputs(fe.report().c_str(), stderr);
        std::exit(1);
    }
    return p;
}

std::vector<double> g_native, g_vm;
uint64_t g_instructions = 0;
float g_max_diff = 0;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

void BM_BrickNative(benchmark::State& state) {
    const Inputs& in = inputs();
    std::vector<float> out(in.s.size() * 3);
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        for (size_t i = 0; i < in.s.size(); ++i) {
            mortar::rsl::Vec3 c = mortar::native::brick_pattern(in.s[i], in.t[i]);
            out[i * 3] = c.x;
            out[i * 3 + 1] = c.y;
            out[i * 3 + 2] = c.z;
        }
        benchmark::DoNotOptimize(out.data());
        g_native.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * kSide * kSide);
}

void BM_BrickVM(benchmark::State& state) {
    static const mortar::bc::Program prog = compile(std::string(MORTAR_SOURCE_DIR) + "/bench/shaders/brick_pattern.sl");
    std::string error;
    auto vm = mortar::Vm::create(prog, error);
    if (!vm) {
        state.SkipWithError(error.c_str());
        return;
    }
    const Inputs& in = inputs();
    float* s = vm->global("s");
    float* t = vm->global("t");
    float* ci = vm->global("Ci");
    std::vector<float> out(in.s.size() * 3);
    for (auto _ : state) {
        auto t0 = std::chrono::steady_clock::now();
        uint64_t instructions = 0;
        for (size_t g = 0; g < in.s.size(); g += 256) {
            std::copy_n(&in.s[g], 256, s);
            std::copy_n(&in.t[g], 256, t);
            if (!vm->run(kTile, kTile, error)) {
                state.SkipWithError(error.c_str());
                return;
            }
            instructions += vm->executed();
            for (int i = 0; i < 256; ++i)
                for (int c = 0; c < 3; ++c) out[(g + static_cast<size_t>(i)) * 3 + static_cast<size_t>(c)] = ci[i + c * 256];
        }
        benchmark::DoNotOptimize(out.data());
        g_vm.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        g_instructions = instructions;
    }
    // The VM's image must equal the native one.
    for (size_t i = 0; i < in.s.size(); ++i) {
        mortar::rsl::Vec3 c = mortar::native::brick_pattern(in.s[i], in.t[i]);
        g_max_diff = std::max({g_max_diff, std::abs(c.x - out[i * 3]), std::abs(c.y - out[i * 3 + 1]),
                               std::abs(c.z - out[i * 3 + 2])});
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * kSide * kSide);
}

}  // namespace

BENCHMARK(BM_BrickNative)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_BrickVM)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Seconds for one run of `prog` over a side x side grid (slrun's runner, 16x16 tiles).
double grid_seconds(const mortar::bc::Program& prog, int side) {
    mortar::GridOptions opt;
    opt.width = opt.height = side;
    mortar::GridResult r;
    std::string error;
    auto t0 = std::chrono::steady_clock::now();
    if (!mortar::run_grid(prog, opt, r, error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        std::exit(1);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Nanoseconds per point at the current target: the difference of medians of `reps` runs each.
double ns_per_point(const mortar::bc::Program& prog, int reps) {
    std::vector<double> small, large;
    for (int i = 0; i < reps; ++i) {
        small.push_back(grid_seconds(prog, 1024));
        large.push_back(grid_seconds(prog, 2048));
    }
    return (median(large) - median(small)) / (3.0 * 1024 * 1024) * 1e9;
}

void equal_work_table() {
    const std::string root = MORTAR_SOURCE_DIR;
    const std::pair<const char*, std::string> shaders[] = {
        {"flat", root + "/bench/shaders/equal_work/flat.sl"},     {"brick", root + "/bench/shaders/equal_work/brick.sl"},
        {"wood", root + "/bench/shaders/equal_work/wood.sl"},     {"marble", root + "/bench/shaders/equal_work/marble.sl"},
        {"fractalsum", root + "/shaders/fractalsum.sl"},          {"wood_noise", root + "/shaders/wood_noise.sl"}};
    std::string error;
    std::vector<std::string> targets = mortar::simd::available_targets();
    std::printf("\nequal-work shaders, ns per point, one thread (medians of 3; best = %s)\n", targets.back().c_str());
    std::printf("%-12s %10s %10s %8s\n", "shader", "scalar", "best", "ratio");
    for (const auto& [name, path] : shaders) {
        const mortar::bc::Program prog = compile(path);
        mortar::simd::use_target("scalar", error);
        const double scalar = ns_per_point(prog, 3);
        mortar::simd::use_target("best", error);
        const double best = ns_per_point(prog, 3);
        std::printf("%-12s %10.1f %10.1f %8.2f\n", name, scalar, best, scalar / best);
    }
}

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    double n = median(g_native), v = median(g_vm);
    double points = static_cast<double>(kSide) * kSide;
    std::printf("brick pattern, %dx%d points: native %.2f ns/point, VM %.2f ns/point (medians of %zu and %zu runs); "
                "VM/native %.2f; %.1f VM instructions per 256-point grid (%.3f per point); max |VM - native| = %g\n",
                kSide, kSide, n / points * 1e9, v / points * 1e9, g_native.size(), g_vm.size(), v / n,
                static_cast<double>(g_instructions) / (points / 256), static_cast<double>(g_instructions) / points,
                static_cast<double>(g_max_diff));
    equal_work_table();
    benchmark::Shutdown();
    return 0;
}
