// The SIMD kernels alone, per point, on every target this machine has: the noise family (the
// lecture's gradient noise, value, improved, simplex and cellular noise, periodic forms) in 1 to 4
// dimensions over a 256-lane grid (the VM's batch), against the scalar library function, which is
// what the VM ran lane by lane before the kernels. What a shader's noise call costs without the VM.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "runtime/noise.h"
#include "runtime/simd.h"
#include "runtime/simd_noise.h"

namespace {

constexpr int kLanes = 256;

// The time per point, printed as its own column ("per_point", in seconds: 12.3n is 12.3 ns).
void per_point(benchmark::State& state) {
    state.counters["per_point"] = benchmark::Counter(static_cast<double>(state.iterations()) * kLanes,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Points spread over many lattice cells, as a shader's octaves give.
std::vector<float> coords(int axis) {
    std::vector<float> v(kLanes);
    for (int i = 0; i < kLanes; ++i) v[static_cast<size_t>(i)] = 0.37f * static_cast<float>(i % 16) + 1.91f * static_cast<float>(i / 16) + 0.13f * static_cast<float>(axis);
    return v;
}

// `target` "avx512-gathers" is the avx512 target with its byte permutes off: what a machine with
// AVX-512 but no VBMI runs.
void BM_GradientSimd(benchmark::State& state, std::string target, int dims) {
    std::string error;
    const bool gathers = target == "avx512-gathers";
    if (!mortar::simd::use_target(gathers ? "avx512" : target, error)) {
        state.SkipWithError(error.c_str());
        return;
    }
    if (gathers) mortar::simd::use_byte_permutes(false);
    std::vector<float> axes[4] = {coords(0), coords(1), coords(2), coords(3)};
    mortar::simd::Coords at;
    for (int k = 0; k < dims; ++k) {
        at.p[k] = axes[k].data();
        at.varying[k] = true;
    }
    std::vector<float> out(kLanes);
    for (auto _ : state) {
        mortar::simd::gradient_noise(dims, at, kLanes, true, out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * kLanes);
    per_point(state);
    mortar::simd::use_target("best", error);
    mortar::simd::use_byte_permutes(mortar::simd::byte_permutes_available());
}

template <int D> void BM_GradientScalarLibrary(benchmark::State& state) {
    std::vector<float> axes[4] = {coords(0), coords(1), coords(2), coords(3)};
    std::vector<float> out(kLanes);
    for (auto _ : state) {
        for (int i = 0; i < kLanes; ++i) {
            float p[4];
            for (int k = 0; k < D; ++k) p[k] = axes[k][static_cast<size_t>(i)];
            out[static_cast<size_t>(i)] = mortar::noise::to_unit(mortar::noise::gradient<D>(p));
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * kLanes);
    per_point(state);
}

const char* kKindNames[] = {"gradient", "value", "improved", "simplex", "cell"};
using mortar::simd::NoiseKind;

// Periods as a shader passes them: small whole numbers, the same for the grid.
const float kPeriods[4] = {5.0f, 7.0f, 3.0f, 4.0f};

void BM_FamilySimd(benchmark::State& state, std::string target, NoiseKind kind, int dims, bool periodic) {
    std::string error;
    if (!mortar::simd::use_target(target, error)) {
        state.SkipWithError(error.c_str());
        return;
    }
    std::vector<float> axes[4] = {coords(0), coords(1), coords(2), coords(3)};
    mortar::simd::Coords at;
    at.add_offset = false;
    for (int k = 0; k < dims; ++k) {
        at.p[k] = axes[k].data();
        at.varying[k] = true;
        if (periodic) at.period[k] = &kPeriods[k];
    }
    std::vector<float> out(kLanes);
    for (auto _ : state) {
        mortar::simd::lattice_noise(kind, dims, at, kLanes, true, out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * kLanes);
    per_point(state);
    mortar::simd::use_target("best", error);
}

template <int D> float library(NoiseKind kind, const float* p, const float* period) {
    namespace nz = mortar::noise;
    switch (kind) {
    case NoiseKind::Gradient: return nz::to_unit(nz::gradient<D>(p, period));
    case NoiseKind::Value: return nz::to_unit(nz::value<D>(p, period));
    case NoiseKind::Improved: return nz::to_unit(nz::improved<D>(p, period));
    case NoiseKind::Simplex: return nz::to_unit(nz::simplex<D>(p));
    case NoiseKind::Cell: return nz::cell<D>(p);
    }
    return 0;
}

template <int D> void BM_FamilyLibrary(benchmark::State& state, NoiseKind kind, bool periodic) {
    std::vector<float> axes[4] = {coords(0), coords(1), coords(2), coords(3)};
    std::vector<float> out(kLanes);
    for (auto _ : state) {
        for (int i = 0; i < kLanes; ++i) {
            float p[4];
            for (int k = 0; k < D; ++k) p[k] = axes[k][static_cast<size_t>(i)];
            out[static_cast<size_t>(i)] = library<D>(kind, p, periodic ? kPeriods : nullptr);
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * kLanes);
    per_point(state);
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> targets = mortar::simd::available_targets();
    if (mortar::simd::byte_permutes_available()) targets.push_back("avx512-gathers");
    for (const std::string& target : targets)
        for (int dims = 1; dims <= 4; ++dims)
            benchmark::RegisterBenchmark(("gradient" + std::to_string(dims) + "d/" + target).c_str(), BM_GradientSimd, target, dims);
    benchmark::RegisterBenchmark("gradient1d/library", BM_GradientScalarLibrary<1>);
    benchmark::RegisterBenchmark("gradient2d/library", BM_GradientScalarLibrary<2>);
    benchmark::RegisterBenchmark("gradient3d/library", BM_GradientScalarLibrary<3>);
    benchmark::RegisterBenchmark("gradient4d/library", BM_GradientScalarLibrary<4>);
    // The rest of the family: every dimension for each kind, and the periodic forms in 3D.
    struct Row {
        NoiseKind kind;
        bool periodic;
        int dims;
    };
    std::vector<Row> rows;
    for (NoiseKind kind : {NoiseKind::Value, NoiseKind::Improved, NoiseKind::Simplex, NoiseKind::Cell})
        for (int dims = 1; dims <= 4; ++dims) rows.push_back({kind, false, dims});
    for (NoiseKind kind : {NoiseKind::Gradient, NoiseKind::Value, NoiseKind::Improved}) rows.push_back({kind, true, 3});
    for (const Row& r : rows) {
        const std::string name = std::string(r.periodic ? "p" : "") + kKindNames[static_cast<int>(r.kind)] + std::to_string(r.dims) + "d/";
        for (const std::string& target : mortar::simd::available_targets())
            benchmark::RegisterBenchmark((name + target).c_str(), BM_FamilySimd, target, r.kind, r.dims, r.periodic);
        switch (r.dims) {
        case 1: benchmark::RegisterBenchmark((name + "library").c_str(), BM_FamilyLibrary<1>, r.kind, r.periodic); break;
        case 2: benchmark::RegisterBenchmark((name + "library").c_str(), BM_FamilyLibrary<2>, r.kind, r.periodic); break;
        case 3: benchmark::RegisterBenchmark((name + "library").c_str(), BM_FamilyLibrary<3>, r.kind, r.periodic); break;
        default: benchmark::RegisterBenchmark((name + "library").c_str(), BM_FamilyLibrary<4>, r.kind, r.periodic); break;
        }
    }
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
