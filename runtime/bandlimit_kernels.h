// The smoothed operations of --bandlimit (issue 19) as the VM runs them: each takes the mean of
// its argument (filtercenter's value) and the argument's footprint width w (filterwidth's, the
// width of a box with the footprint's variance), reads the argument as a gaussian of standard
// deviation w / sqrt(12), and gives the operation's mean under it in closed form. The compiler's
// pass (compiler/codegen.cpp) emits calls to the __bl_* builtins; the moment rules these follow
// are compiler/bandlimit.h's, which the tests hold them to.
#pragma once

#include <string_view>

#include "runtime/vm_internal.h"

namespace mortar::bandlimit_lanes {

/// The gaussian's standard deviation for a footprint width w: the box's, w / sqrt(12).
inline constexpr double kSigmaPerWidth = 0.28867513459481288225;

/// Each with the mean m and the footprint width w of x; w <= 0 (or not a number) gives the
/// point-sampled operation.
float step(float edge, float m, float w) noexcept;
float floor(float m, float w) noexcept;
float ceil(float m, float w) noexcept;
float mod(float m, float w, float period) noexcept;
float abs(float m, float w) noexcept;
float max(float m, float w, float c) noexcept;
float min(float m, float w, float c) noexcept;
float clamp(float m, float w, float lo, float hi) noexcept;
float sin(float m, float w) noexcept;
float cos(float m, float w) noexcept;
float smoothstep(float e0, float e1, float m, float w) noexcept;
/// step(edge, mod(x, period)) for x of mean m and width w: unlike the rules above, the exact mean
/// over the footprint's box [m - w/2, m + w/2] (the sample's cell, which is what the renderer's
/// jittered strata average; its pixel filter, box or gaussian, then weighs the cells as it weighs
/// point samples): the share of the box on the pulses [k period + edge, (k + 1) period).
float stepfract(float edge, float m, float w, float period) noexcept;
/// Below this half-width (in periods) the box is narrower than a float's resolution of the
/// pattern, and stepfract point-samples.
inline constexpr double kTinyHalfWidth = 1e-9;
/// A noise value n (RSL's noise, centred on `centre`: 0.5 for noise, 0 for snoise) at a point whose
/// footprint is w wide in the noise's lattice units, pulled towards its centre as a gaussian of that
/// width averages the noise: by exp(-kNoiseDecay sigma^2).
float noise(float n, float w, float centre) noexcept;
/// The decay of gradient noise's mean under a gaussian of standard deviation sigma, exp(-k sigma^2):
/// k fitted to the noise's own gaussian averages (tests/compiler/bandlimit_pass_test.cpp checks it).
inline constexpr double kNoiseDecay = 6.5;

/// E[fract(x)] for x ~ N(m, s^2).
double fract_mean(double m, double s) noexcept;

}  // namespace mortar::bandlimit_lanes

namespace mortar::vmi {
/// The kernel of a __bl_* builtin row ("name signature"); null for any other row.
Kernel select_bandlimit_builtin(std::string_view row, const PInstr& in);
}  // namespace mortar::vmi
