// The VM's insides shared by its dispatch loop (vm.cpp) and its builtin kernels (kernels.cpp):
// the prepared instruction, the execution state, and the lane-loop templates every kernel uses.
#pragma once

#include <array>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "runtime/noise.h"
#include "runtime/rsl_math.h"
#include "runtime/simd_internal.h"
#include "runtime/target_region.h"
#include "runtime/vm.h"

namespace mortar::vmi {

using rsl::Mat4;
using rsl::Vec3;
constexpr int N = kGridSize;

struct Exec;
struct PInstr;
using Kernel = void (*)(Exec&, const PInstr&);

/// An instruction prepared for dispatch: its kernel, chosen for the operands' kinds and
/// uniformity, and the operands' storage.
struct PInstr {
    Kernel fn = nullptr;
    bc::Op op = bc::Op::END;
    bool control = false;   // runs even when no lane is active
    uint32_t raw[4] = {};    // the bytecode operands
    float* p[8] = {};        // storage of the register operands (CALL: of its arguments)
    uint32_t regs[8] = {};   // their register numbers
    bool varying[8] = {};
    uint32_t nargs = 0;
    uint32_t first_arg = 0;  // CALL: offset into the program's argument table
};

enum class FrameKind : uint8_t { If, Loop, Func };

struct Frame {
    // The lane arrays are not zeroed on construction: push_frame writes what each kind reads (an
    // If frame's `extra` is written by IFV, and no If frame reads `broken`).
    Frame() {}
    FrameKind kind = FrameKind::If;
    std::array<uint8_t, N> saved;
    std::array<uint8_t, N> extra;   // If: the lanes that took the branch; Loop: lanes that continued
    std::array<uint8_t, N> broken;  // Loop: lanes that left with break (an illuminance loop restarts
                                    // from `saved` for each light, less these)
    int light = -1;                 // illuminance: the light being gathered
    // The lanes on in `saved`, and for an If in `extra`, so that ELSEV and the pop need not count
    // them again; `counted` is cleared when break, continue or return change the arrays.
    int saved_count = 0, extra_count = 0;
    bool counted = true;
};

/// Execution state of one run.
struct Exec {
    Vm::Impl* vm = nullptr;
    int n = 0;                 // lanes in this grid
    int width = 0, height = 0;
    alignas(64) uint8_t mask[N];  // Vm::run sets all N (the lanes past n to 0)
    int count = 0;             // active lanes
    bool full = false;         // every lane of the grid is active
    uint32_t pc = 0;
    std::vector<Frame> frames;
    uint32_t seed = 0;
    uint32_t random_calls = 0;
    const std::vector<LightValues>* lights = nullptr;  // fetched on the first lighting call
    int light_form = -1;       // the last __lightform: 0 illuminate, 1 solar, -1 neither yet
    std::string error;         // a kernel's runtime error stops the run

    void recount() {
        int c = 0;
        for (int i = 0; i < n; ++i) c += mask[i];
        count = c;
        full = c == n;
    }
};

// --- lane access ---------------------------------------------------------------------------------

template <class T> struct Lane;

template <> struct Lane<float> {
    template <bool V> static float load(const float* p, int i) { return V ? p[i] : p[0]; }
    static void store(float* p, int i, float v) { p[i] = v; }
    static void store_masked(float* p, int i, float v, uint8_t on) { p[i] = on ? v : p[i]; }
};

template <> struct Lane<Vec3> {
    template <bool V> static Vec3 load(const float* p, int i) {
        return V ? Vec3(p[i], p[i + N], p[i + 2 * N]) : Vec3(p[0], p[1], p[2]);
    }
    static void store(float* p, int i, const Vec3& v) {
        p[i] = v.x;
        p[i + N] = v.y;
        p[i + 2 * N] = v.z;
    }
    static void store_masked(float* p, int i, const Vec3& v, uint8_t on) {
        p[i] = on ? v.x : p[i];
        p[i + N] = on ? v.y : p[i + N];
        p[i + 2 * N] = on ? v.z : p[i + 2 * N];
    }
};

template <> struct Lane<Mat4> {
    template <bool V> static Mat4 load(const float* p, int i) {
        Mat4 m;
        float* d = &m[0][0];
        for (int k = 0; k < 16; ++k) d[k] = V ? p[i + k * N] : p[k];
        return m;
    }
    static void store(float* p, int i, const Mat4& m) {
        const float* s = &m[0][0];
        for (int k = 0; k < 16; ++k) p[i + k * N] = s[k];
    }
    static void store_masked(float* p, int i, const Mat4& m, uint8_t on) {
        if (on) store(p, i, m);
    }
};

/// Uniform destinations hold one value: lane index 0 with a varying layout of stride 1.
template <class T> void store_uniform(float* p, const T& v);
template <> inline void store_uniform<float>(float* p, const float& v) { p[0] = v; }
template <> inline void store_uniform<Vec3>(float* p, const Vec3& v) {
    p[0] = v.x;
    p[1] = v.y;
    p[2] = v.z;
}
template <> inline void store_uniform<Mat4>(float* p, const Mat4& m) { std::memcpy(p, &m[0][0], 16 * sizeof(float)); }

// --- lane loops ----------------------------------------------------------------------------------

// Lanes<F> (runtime/lane_loops.inc) once per instruction set the SIMD kernels have (simd.h): the
// portable build in lanes_scalar, then SSE4, AVX2 and AVX-512 builds, each compiled for its set
// only in its own region, so nothing they emit is shared with code the baseline machine runs.
// `lanes<F>(in)` picks the build for the target in use when the program is prepared.
#define MORTAR_PER_TARGET_FILE "runtime/lane_loops.inc"
#define MORTAR_PER_TARGET_PREFIX lanes
#include "runtime/per_target.h"

/// The kernel of the lane loop for F and these operands, built for the SIMD target in use.
template <auto F> Kernel lanes(const PInstr& in) {
#ifdef MORTAR_LANES_X86
    switch (simd::target_index()) {
    case 1: return lanes_sse4::Lanes<F>::select(in);
    case 2: return lanes_avx2::Lanes<F>::select(in);
    case 3: return lanes_avx512::Lanes<F>::select(in);
    default: break;
    }
#endif
    return lanes_scalar::Lanes<F>::select(in);
}

/// Calls `fn(lane)` for each active lane, in lane order.
template <class Fn> void for_active(const Exec& x, Fn fn) {
    if (x.full) {
        for (int i = 0; i < x.n; ++i) fn(i);
    } else {
        for (int i = 0; i < x.n; ++i)
            if (x.mask[i]) fn(i);
    }
}

/// What choosing a builtin's kernel may depend on besides its operands.
struct SelectContext {
    const bc::Program& program;
    noise::Variant noise;  // the function behind noise, snoise and pnoise
};

/// Selects the kernel for a CALL of builtin row `row`; null if this runtime lacks it.
Kernel select_builtin(uint32_t row, const PInstr& in, const SelectContext& c);

/// Services and program data that builtin kernels reach through the execution state.
ShadingServices& services(Exec& x);
/// The varying u, v, du or dv register (0..3) when the program uses it, for derivatives; else null.
const float* deriv_global(Exec& x, int which);
/// The grid's lights, asked of the services once per run.
const std::vector<LightValues>& grid_lights(Exec& x);
const bc::Program& program(Exec& x);
std::string& string_reg(Exec& x, uint32_t reg);
std::string& output(Exec& x);
/// Records a warning for the host, once per key (and source line).
void warn_once(Exec& x, const std::string& key, const std::string& message);
float* reg_ptr(Exec& x, uint32_t reg);
/// The storage of global `name` if the program uses it (varying or uniform as declared), else null.
const float* global_data(Exec& x, std::string_view name, bool& varying);
bool reg_varying(Exec& x, uint32_t reg);

}  // namespace mortar::vmi
