// The SIMD kernels' interface: which instruction set they run on, and the batch functions the VM's
// builtins and the native baselines call (Highway underneath, one source compiled per target).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mortar::simd {

/// The targets by the names the tools take: "scalar" (Highway's portable emulation, the same
/// source as the others), "sse4", "avx2", "avx512". Every target gives the same bits.
std::vector<std::string> available_targets();
/// The target the kernels use now.
std::string current_target();
/// Makes the kernels use `name` (one of available_targets(), or "best"); false with a message
/// naming what this machine has when it cannot. Process-wide: a VM prepared afterwards, and every
/// kernel call, use it.
bool use_target(std::string_view name, std::string& error);
/// use_target(MORTAR_SIMD) when that environment variable is set; "best" otherwise.
bool use_target_from_environment(std::string& error);

/// Where a batch function reads axis k of its points: `p[k][i]` for lane i when `varying[k]`, else
/// the one value `p[k][0]`; `offset[k]` is added to the coordinate first (the components of a
/// triple-valued noise are the same noise at offset points).
struct Coords {
    const float* p[4] = {};
    bool varying[4] = {};
    float offset[4] = {};
};

/// The lecture's gradient noise of dimension `dims` (1..4) at n points, signed, or in RSL's [0, 1]
/// form when `unit`: bit for bit what noise::gradient<D> (and noise::to_unit) give at each point.
/// `out` holds n floats; the inputs are read for lanes 0..n-1 only.
void gradient_noise(int dims, const Coords& at, int n, bool unit, float* out);

}  // namespace mortar::simd
