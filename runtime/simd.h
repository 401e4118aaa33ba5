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
    /// False: the coordinates are read as they are, offsets not added (a float-valued noise, whose
    /// scalar form sees -0 as -0; adding a zero offset makes it +0).
    bool add_offset = true;
    /// A periodic noise's periods per axis, read like p (`period[k][i]` when `period_varying[k]`);
    /// null for a noise that is not periodic.
    const float* period[4] = {};
    bool period_varying[4] = {};
};

/// The noise functions lattice_noise computes, each the scalar function of runtime/noise.h.
enum class NoiseKind : unsigned char { Gradient, Value, Improved, Simplex, Cell };

/// The lecture's gradient noise of dimension `dims` (1..4) at n points, signed, or in RSL's [0, 1]
/// form when `unit`: bit for bit what noise::gradient<D> (and noise::to_unit) give at each point.
/// `out` holds n floats; the inputs are read for lanes 0..n-1 only.
void gradient_noise(int dims, const Coords& at, int n, bool unit, float* out);

/// Any of the noise family at n points, bit for bit its scalar function at each point:
/// noise::gradient<D>, value<D> or improved<D> (periodic when `at.period[0]` is set), simplex<D>
/// (never periodic: the caller asks for periodic gradient noise instead, as noise::evaluate does)
/// or cell<D> (in [0, 1) already; `unit` is ignored). Signed, or in RSL's [0, 1] form when `unit`.
/// Vectors holding a coordinate or period too large for the vector arithmetic's exact range
/// (magnitude 2^21 and up, NaN, infinities) are computed lane by lane by the scalar function.
void lattice_noise(NoiseKind kind, int dims, const Coords& at, int n, bool unit, float* out);

}  // namespace mortar::simd
