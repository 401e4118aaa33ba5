// The VM against native C++ on the lecture's brick pattern: 1024x1024 points, one thread, the
// same builtin code on both sides. Prints each side's median, their ratio, and the VM's
// instructions per point. Both sides read s and t from the same arrays, 16x16 points a grid.
// Then the equal-work table: the four shaders other shading systems are measured on
// (bench/shaders/equal_work) plus fractalsum and wood_noise, per point on one thread at the
// scalar SIMD target and the best one, as (T(2048^2 grid) - T(1024^2 grid)) / (3 * 1024^2).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/native_shaders.h"
#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/simd.h"
#include "runtime/simd_internal.h"
#include "runtime/target_region.h"
#include "runtime/vm.h"

// The equal-work shaders in native C++, once per SIMD target (bench/equal_work_native.inc).
namespace native_eq {
namespace rsl = mortar::rsl;
namespace simd = mortar::simd;
constexpr int kGrid = mortar::kGridSize;
#define MORTAR_PER_TARGET_FILE "bench/equal_work_native.inc"
#define MORTAR_PER_TARGET_PREFIX eq
#include "runtime/per_target.h"

using Shader = void (*)(const float* u, const float* v, int n, float* ci, float* oi);
struct Builds {
    Shader at[mortar::simd::kTargets];
};
#ifdef MORTAR_LANES_X86
#define MORTAR_NATIVE_BUILDS(NAME) \
    ::native_eq::Builds { {&::native_eq::eq_scalar::NAME, &::native_eq::eq_sse4::NAME, &::native_eq::eq_avx2::NAME, &::native_eq::eq_avx512::NAME} }
#else
#define MORTAR_NATIVE_BUILDS(NAME) \
    ::native_eq::Builds { {&::native_eq::eq_scalar::NAME, &::native_eq::eq_scalar::NAME, &::native_eq::eq_scalar::NAME, &::native_eq::eq_scalar::NAME} }
#endif

// Runs `fn` over a side_u x side_v grid in 16x16 tiles with u and v as slrun's runner sets them;
// `ci` and `oi`, if given, receive Ci and Oi point-major. The work per tile is what the VM's
// runner does that a shading system must: u and v built once into the arrays the shader reads,
// Ci and Oi written where the caller reads them.
void run(Shader fn, int side_u, int side_v, std::vector<float>* ci, std::vector<float>* oi, float& checksum) {
    const float su = side_u > 1 ? 1.0f / static_cast<float>(side_u - 1) : 0.0f;
    const float sv = side_v > 1 ? 1.0f / static_cast<float>(side_v - 1) : 0.0f;
    alignas(64) float u[kGrid], v[kGrid], out[3 * kGrid], out_oi[3 * kGrid];
    if (ci) ci->assign(static_cast<size_t>(side_u * side_v * 3), 0.0f);
    if (oi) oi->assign(static_cast<size_t>(side_u * side_v * 3), 0.0f);
    for (int ty = 0; ty < side_v; ty += 16)
        for (int tx = 0; tx < side_u; tx += 16) {
            const int w = std::min(16, side_u - tx), h = std::min(16, side_v - ty);
            // As run_grid builds a tile (runtime/grid.cpp).
            for (int i = 0; i < w; ++i) u[i] = static_cast<float>(tx + i) * su;
            for (int j = 0; j < h; ++j) {
                if (j > 0) std::copy_n(u, w, u + j * w);
                std::fill_n(v + j * w, w, static_cast<float>(ty + j) * sv);
            }
            fn(u, v, w * h, out, out_oi);
            checksum += out[0] + out_oi[0];
            for (auto [to, from] : {std::pair{ci, out}, std::pair{oi, out_oi}})
                if (to)
                    for (int j = 0; j < h; ++j)
                        for (int i = 0; i < w; ++i)
                            for (int c = 0; c < 3; ++c)
                                (*to)[static_cast<size_t>(((ty + j) * side_u + tx + i) * 3 + c)] = from[j * w + i + c * kGrid];
        }
}

}  // namespace native_eq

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

// Nanoseconds per point of the native build for the current target, measured as the VM is.
double native_ns_per_point(const native_eq::Builds& b, int reps) {
    const native_eq::Shader fn = b.at[mortar::simd::target_index()];
    float checksum = 0;
    auto seconds = [&](int side) {
        auto t0 = std::chrono::steady_clock::now();
        native_eq::run(fn, side, side, nullptr, nullptr, checksum);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    std::vector<double> small, large;
    for (int i = 0; i < reps; ++i) {
        small.push_back(seconds(1024));
        large.push_back(seconds(2048));
    }
    benchmark::DoNotOptimize(checksum);
    return (median(large) - median(small)) / (3.0 * 1024 * 1024) * 1e9;
}

// Values where the VM's Ci and Oi and the native build's differ (bits), on a 70 x 45 grid (ragged tiles).
int native_mismatches(const mortar::bc::Program& prog, const native_eq::Builds& b) {
    mortar::GridOptions opt;
    opt.width = 70;
    opt.height = 45;
    opt.capture = {"Ci", "Oi"};
    mortar::GridResult r;
    std::string error;
    if (!mortar::run_grid(prog, opt, r, error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        std::exit(1);
    }
    std::vector<float> ci, oi;
    float checksum = 0;
    native_eq::run(b.at[mortar::simd::target_index()], opt.width, opt.height, &ci, &oi, checksum);
    int wrong = 0;
    for (const auto& [native, vm] : {std::pair{&ci, &r.values[0].second}, std::pair{&oi, &r.values[1].second}})
        for (size_t i = 0; i < native->size(); ++i) wrong += std::memcmp(&(*native)[i], &(*vm)[i], sizeof(float)) != 0;
    return wrong;
}

void equal_work_table() {
    const std::string root = MORTAR_SOURCE_DIR;
    struct Row {
        const char* name;
        std::string path;
        const native_eq::Builds* native;
    };
    static const native_eq::Builds flat = MORTAR_NATIVE_BUILDS(flat), brick = MORTAR_NATIVE_BUILDS(brick),
                                   wood = MORTAR_NATIVE_BUILDS(wood), marble = MORTAR_NATIVE_BUILDS(marble);
    const Row rows[] = {{"flat", root + "/bench/shaders/equal_work/flat.sl", &flat},
                        {"brick", root + "/bench/shaders/equal_work/brick.sl", &brick},
                        {"wood", root + "/bench/shaders/equal_work/wood.sl", &wood},
                        {"marble", root + "/bench/shaders/equal_work/marble.sl", &marble},
                        {"fractalsum", root + "/shaders/fractalsum.sl", nullptr},
                        {"wood_noise", root + "/shaders/wood_noise.sl", nullptr}};
    std::string error;
    std::vector<std::string> targets = mortar::simd::available_targets();
    std::printf("\nequal-work shaders, ns per point, one thread (medians of 3; best = %s; native: the same shader in C++\n"
                "on the best target, batched over the grid like the VM, with the same kernels)\n", targets.back().c_str());
    std::printf("%-12s %10s %10s %8s %10s %10s %10s\n", "shader", "scalar", "best", "ratio", "native", "VM/native", "mismatch");
    for (const Row& row : rows) {
        const mortar::bc::Program prog = compile(row.path);
        mortar::simd::use_target("scalar", error);
        const double scalar = ns_per_point(prog, 3);
        mortar::simd::use_target("best", error);
        const double best = ns_per_point(prog, 3);
        if (row.native) {
            const double native = native_ns_per_point(*row.native, 3);
            std::printf("%-12s %10.1f %10.1f %8.2f %10.1f %10.2f %10d\n", row.name, scalar, best, scalar / best, native,
                        best / native, native_mismatches(prog, *row.native));
        } else {
            std::printf("%-12s %10.1f %10.1f %8.2f %10s %10s %10s\n", row.name, scalar, best, scalar / best, "-", "-", "-");
        }
    }
}

// `bench_vm --native SHADER SIDE` runs the native build of one equal-work shader once over a
// SIDE x SIDE grid at the current target and exits: for counting its instructions per grid under
// callgrind, (Ir(128) - Ir(64)) / 48, beside `slrun --grid` for the VM.
int run_native_once(const char* name, int side) {
    static const native_eq::Builds flat = MORTAR_NATIVE_BUILDS(flat), brick = MORTAR_NATIVE_BUILDS(brick),
                                   wood = MORTAR_NATIVE_BUILDS(wood), marble = MORTAR_NATIVE_BUILDS(marble);
    const std::string n = name;
    const native_eq::Builds* b = n == "flat" ? &flat : n == "brick" ? &brick : n == "wood" ? &wood : n == "marble" ? &marble : nullptr;
    if (!b || side < 1 || side > 8192) {
        std::fprintf(stderr, "bench_vm --native: expected flat, brick, wood or marble and a side of 1 to 8192, got '%s' %d\n", name, side);
        return 2;
    }
    float checksum = 0;
    native_eq::run(b->at[mortar::simd::target_index()], side, side, nullptr, nullptr, checksum);
    benchmark::DoNotOptimize(checksum);
    return 0;
}

int main(int argc, char** argv) {
    if (argc >= 2 && std::string(argv[1]) == "--native") {
        std::string error;
        if (!mortar::simd::use_target_from_environment(error)) {
            std::fprintf(stderr, "bench_vm: %s\n", error.c_str());
            return 2;
        }
        return argc == 4 ? run_native_once(argv[2], std::atoi(argv[3])) : run_native_once("", 0);
    }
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
