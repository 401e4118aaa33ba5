// The noise kernels' one switch: how the avx512 target reads the permutation table.
#pragma once

namespace mortar::simd {

/// Whether this CPU has AVX-512 VBMI, whose byte permutes the avx512 target's gradient noise uses
/// to read the permutation from registers instead of gathering it from memory.
bool byte_permutes_available() noexcept;
/// Turns the byte permutes on or off (on by default where available). The bits are the same
/// either way; tests turn them off to check the gather path, which machines without VBMI run.
/// Returns false, changing nothing, when asked to turn them on where the CPU lacks them.
bool use_byte_permutes(bool on) noexcept;
/// Whether the avx512 target uses them now.
bool byte_permutes_in_use() noexcept;

}  // namespace mortar::simd
