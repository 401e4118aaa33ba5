// The SIMD kernels alone, per point, on every target this machine has: the lecture's gradient noise
// in 1 to 4 dimensions over a 256-lane grid (the VM's batch), against the scalar library function.
// What a shader's noise call costs without the VM around it.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "runtime/noise.h"
#include "runtime/simd.h"

namespace {

constexpr int kLanes = 256;

// Points spread over many lattice cells, as a shader's octaves give.
std::vector<float> coords(int axis) {
    std::vector<float> v(kLanes);
    for (int i = 0; i < kLanes; ++i) v[static_cast<size_t>(i)] = 0.37f * static_cast<float>(i % 16) + 1.91f * static_cast<float>(i / 16) + 0.13f * static_cast<float>(axis);
    return v;
}

void BM_GradientSimd(benchmark::State& state, std::string target, int dims) {
    std::string error;
    if (!mortar::simd::use_target(target, error)) {
        state.SkipWithError(error.c_str());
        return;
    }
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
    mortar::simd::use_target("best", error);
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
}

}  // namespace

int main(int argc, char** argv) {
    for (const std::string& target : mortar::simd::available_targets())
        for (int dims = 1; dims <= 4; ++dims)
            benchmark::RegisterBenchmark(("gradient" + std::to_string(dims) + "d/" + target).c_str(), BM_GradientSimd, target, dims);
    benchmark::RegisterBenchmark("gradient1d/library", BM_GradientScalarLibrary<1>);
    benchmark::RegisterBenchmark("gradient2d/library", BM_GradientScalarLibrary<2>);
    benchmark::RegisterBenchmark("gradient3d/library", BM_GradientScalarLibrary<3>);
    benchmark::RegisterBenchmark("gradient4d/library", BM_GradientScalarLibrary<4>);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
