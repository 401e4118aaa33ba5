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
    FrameKind kind;
    std::array<uint8_t, N> saved;
    std::array<uint8_t, N> extra;   // If: the lanes that took the branch; Loop: lanes that continued
    std::array<uint8_t, N> broken;  // Loop: lanes that left with break (an illuminance loop restarts
                                    // from `saved` for each light, less these)
    int light = -1;                 // illuminance: the light being gathered
};

/// Execution state of one run.
struct Exec {
    Vm::Impl* vm = nullptr;
    int n = 0;                 // lanes in this grid
    int width = 0, height = 0;
    alignas(64) uint8_t mask[N] = {};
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

/// Kernels for a pure function F applied lane by lane: operand 0 is the result, operands 1..k the
/// arguments. One instantiation per pattern of uniform/varying arguments, so uniform operands are
/// read as scalars inside the loop; a uniform result is computed once.
template <auto F, class Sig = decltype(F)> struct Lanes;

template <auto F, class R, class... A> struct Lanes<F, R (*)(A...)> {
    static constexpr size_t K = sizeof...(A);
    using Result = std::decay_t<R>;

    template <unsigned VMask, size_t... I>
    static void varying(Exec& x, const PInstr& in, std::index_sequence<I...>) {
        float* d = in.p[0];
        const int n = x.n;
        if (x.full) {
            for (int i = 0; i < n; ++i)
                Lane<Result>::store(d, i, F(Lane<std::decay_t<A>>::template load<((VMask >> I) & 1) != 0>(in.p[I + 1], i)...));
        } else {
            const uint8_t* m = x.mask;
            for (int i = 0; i < n; ++i)
                Lane<Result>::store_masked(
                    d, i, F(Lane<std::decay_t<A>>::template load<((VMask >> I) & 1) != 0>(in.p[I + 1], i)...), m[i]);
        }
    }
    template <unsigned VMask> static void varying_kernel(Exec& x, const PInstr& in) {
        varying<VMask>(x, in, std::index_sequence_for<A...>{});
    }
    template <size_t... I> static void uniform(const PInstr& in, std::index_sequence<I...>) {
        store_uniform<Result>(in.p[0], F(Lane<std::decay_t<A>>::template load<false>(in.p[I + 1], 0)...));
    }
    static void uniform_kernel(Exec&, const PInstr& in) { uniform(in, std::index_sequence_for<A...>{}); }

    template <unsigned... M> static constexpr std::array<Kernel, sizeof...(M)> table(std::integer_sequence<unsigned, M...>) {
        return {&varying_kernel<M>...};
    }
    /// The kernel for these operands (in.varying[0] is the result's uniformity).
    static Kernel select(const PInstr& in) {
        if (!in.varying[0]) return &uniform_kernel;
        static constexpr auto kTable = table(std::make_integer_sequence<unsigned, (1u << K)>{});
        unsigned mask = 0;
        // Written without the member K: GCC 12 miscompiles `i < K` here under -fsanitize=undefined.
        for (unsigned i = 0; i < static_cast<unsigned>(sizeof...(A)); ++i)
            if (in.varying[i + 1]) mask |= 1u << i;
        return kTable[mask];
    }
};

template <auto F, class R, class... A> struct Lanes<F, R (*)(A...) noexcept> : Lanes<F, R (*)(A...)> {};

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
