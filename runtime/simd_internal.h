// Inside the SIMD kernels: the index of the target in use, and the table that picks a kernel's
// build for it. Each runtime/simd_*.cpp fills one table per kernel from Highway's per-target
// namespaces (N_SCALAR, N_SSE4, N_AVX2, N_AVX3).
#pragma once

namespace mortar::simd {

/// The targets the kernels are built for: scalar, sse4, avx2, avx512.
inline constexpr int kTargets = 4;
/// The one in use (0 .. kTargets-1), chosen by use_target(); the best the machine has by default.
int target_index() noexcept;

}  // namespace mortar::simd

// The portable target's namespace: Highway builds EMU128 (four emulated lanes) where the compiler
// handles it (clang) and the one-lane SCALAR target where it does not (GCC 12).
#ifdef HWY_TARGETS
#if HWY_TARGETS & HWY_EMU128
#define MORTAR_SIMD_PORTABLE N_EMU128
#else
#define MORTAR_SIMD_PORTABLE N_SCALAR
#endif
#endif

/// A kernel's table, in target order, from the function `NAME` in each per-target namespace.
#define MORTAR_SIMD_TABLE(NAME)                                                                              \
    {                                                                                                        \
        &::mortar::simd::MORTAR_SIMD_PORTABLE::NAME, &::mortar::simd::N_SSE4::NAME,                          \
            &::mortar::simd::N_AVX2::NAME, &::mortar::simd::N_AVX3::NAME                                     \
    }
