// Regions of code compiled for one x86 instruction set inside a program built for the baseline
// machine: what the VM's lane loops (vm_internal.h) and the native baselines (bench/) use to build
// one source once per SIMD target. Only functions defined between MORTAR_TARGET_BEGIN and
// MORTAR_TARGET_END get the set's instructions; inline functions they call are defined outside,
// for the baseline, and inlined into them (allowed: the callee's set is a subset of the caller's),
// so no out-of-line copy the baseline machine might run ever holds the set's instructions.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define MORTAR_LANES_X86 1
#endif

#define MORTAR_TARGET_STR(X) #X
#if defined(__clang__)
#define MORTAR_TARGET_BEGIN(SET) \
    _Pragma(MORTAR_TARGET_STR(clang attribute push(__attribute__((target(SET))), apply_to = function)))
#define MORTAR_TARGET_END _Pragma("clang attribute pop")
#else
#define MORTAR_TARGET_BEGIN(SET) _Pragma("GCC push_options") _Pragma(MORTAR_TARGET_STR(GCC target(SET)))
#define MORTAR_TARGET_END _Pragma("GCC pop_options")
#endif

/// The sets, in the order of simd_internal.h's targets 1..3 (target 0 is the baseline build).
#define MORTAR_SET_SSE4 "sse4.2"
#define MORTAR_SET_AVX2 "avx2"
#if defined(__clang__)
// clang takes no vector-width preference in a target attribute (GCC's build is the one measured).
#define MORTAR_SET_AVX512 "avx512f,avx512vl,avx512bw,avx512dq"
#else
#define MORTAR_SET_AVX512 "avx512f,avx512vl,avx512bw,avx512dq,prefer-vector-width=512"
#endif
