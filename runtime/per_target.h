// Compiles one source once per SIMD target: the portable build, then SSE4, AVX2 and AVX-512
// builds, each in a namespace of its own and (but the first) in a region compiled for that
// instruction set (target_region.h). The lane loops (vm_internal.h), the grid loops (kernels.cpp),
// the renderer's stages (render/stages/lanes.cpp) and the native baselines (bench/vm_bench.cpp)
// all come through here. To use it:
//
//   #define MORTAR_PER_TARGET_FILE "runtime/lane_loops.inc"  // up to two more: _FILE_2, _FILE_3
//   #define MORTAR_PER_TARGET_PREFIX lanes   // namespaces lanes_scalar, lanes_sse4, lanes_avx2, lanes_avx512
//   #include "runtime/per_target.h"
//
// and a function that picks the machine's build ends with MORTAR_PER_TARGET_CALL(lanes, fn, args).
//
// It undefines those macros at its end, so it can be included again for another source. No include
// guard, on purpose. The included files have no include guards and no includes of their own.
#include "runtime/target_region.h"

#if !defined(MORTAR_PER_TARGET_FILE) || !defined(MORTAR_PER_TARGET_PREFIX)
#error "define MORTAR_PER_TARGET_FILE and MORTAR_PER_TARGET_PREFIX before including runtime/per_target.h"
#endif

#ifndef MORTAR_PER_TARGET_NS
#define MORTAR_PER_TARGET_NS2(PREFIX, SET) PREFIX##_##SET
#define MORTAR_PER_TARGET_NS(PREFIX, SET) MORTAR_PER_TARGET_NS2(PREFIX, SET)
// Returns fn(args...) from the build for the target the kernels use (simd_internal.h's
// target_index()): the body of a function that dispatches to PREFIX_scalar::fn and the others.
#ifdef MORTAR_LANES_X86
#define MORTAR_PER_TARGET_CALL(PREFIX, fn, ...)                                   \
    switch (::mortar::simd::target_index()) {                                   \
    case 1: return MORTAR_PER_TARGET_NS(PREFIX, sse4)::fn(__VA_ARGS__);         \
    case 2: return MORTAR_PER_TARGET_NS(PREFIX, avx2)::fn(__VA_ARGS__);         \
    case 3: return MORTAR_PER_TARGET_NS(PREFIX, avx512)::fn(__VA_ARGS__);       \
    default: return MORTAR_PER_TARGET_NS(PREFIX, scalar)::fn(__VA_ARGS__);      \
    }
#else
#define MORTAR_PER_TARGET_CALL(PREFIX, fn, ...) return MORTAR_PER_TARGET_NS(PREFIX, scalar)::fn(__VA_ARGS__);
#endif
#endif

namespace MORTAR_PER_TARGET_NS(MORTAR_PER_TARGET_PREFIX, scalar) {
#include MORTAR_PER_TARGET_FILE
#ifdef MORTAR_PER_TARGET_FILE_2
#include MORTAR_PER_TARGET_FILE_2
#endif
#ifdef MORTAR_PER_TARGET_FILE_3
#include MORTAR_PER_TARGET_FILE_3
#endif
}  // namespace

#ifdef MORTAR_LANES_X86
MORTAR_TARGET_BEGIN(MORTAR_SET_SSE4)
namespace MORTAR_PER_TARGET_NS(MORTAR_PER_TARGET_PREFIX, sse4) {
#include MORTAR_PER_TARGET_FILE
#ifdef MORTAR_PER_TARGET_FILE_2
#include MORTAR_PER_TARGET_FILE_2
#endif
#ifdef MORTAR_PER_TARGET_FILE_3
#include MORTAR_PER_TARGET_FILE_3
#endif
}  // namespace
MORTAR_TARGET_END

MORTAR_TARGET_BEGIN(MORTAR_SET_AVX2)
namespace MORTAR_PER_TARGET_NS(MORTAR_PER_TARGET_PREFIX, avx2) {
#include MORTAR_PER_TARGET_FILE
#ifdef MORTAR_PER_TARGET_FILE_2
#include MORTAR_PER_TARGET_FILE_2
#endif
#ifdef MORTAR_PER_TARGET_FILE_3
#include MORTAR_PER_TARGET_FILE_3
#endif
}  // namespace
MORTAR_TARGET_END

MORTAR_TARGET_BEGIN(MORTAR_SET_AVX512)
namespace MORTAR_PER_TARGET_NS(MORTAR_PER_TARGET_PREFIX, avx512) {
#include MORTAR_PER_TARGET_FILE
#ifdef MORTAR_PER_TARGET_FILE_2
#include MORTAR_PER_TARGET_FILE_2
#endif
#ifdef MORTAR_PER_TARGET_FILE_3
#include MORTAR_PER_TARGET_FILE_3
#endif
}  // namespace
MORTAR_TARGET_END
#endif

#undef MORTAR_PER_TARGET_FILE
#undef MORTAR_PER_TARGET_FILE_2
#undef MORTAR_PER_TARGET_FILE_3
#undef MORTAR_PER_TARGET_PREFIX
