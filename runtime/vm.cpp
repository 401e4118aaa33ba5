// The VM: prepares a verified program (registers, kernels chosen per operand kind and uniformity)
// and runs it over a grid, dispatching once per instruction with the lane loop inside the kernel.
#include "runtime/vm.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "runtime/builtin_rows.h"
#include "runtime/vm_internal.h"

namespace mortar {

using namespace vmi;
using bc::Op;
using bc::RegKind;

bool ShadingServices::space_to_current(std::string_view, float out[16]) {
    for (int i = 0; i < 16; ++i) out[i] = i % 5 == 0 ? 1.0f : 0.0f;
    return true;
}

const std::vector<LightValues>& ShadingServices::lights() {
    static const std::vector<LightValues> none;
    return none;
}

bool ShadingServices::shadow(std::string_view name, const ShadowOptions&, int n, const ShadowLookup*, float* out,
                             std::string& error) {
    std::fill(out, out + n, 0.0f);
    if (name == "raytrace") return true;
    error = "this host reads no shadow maps";
    return false;
}

void ShadingServices::occlusion(const OcclusionOptions&, int n, const float*, const float*, float* occlusion, float* indirect) {
    std::fill(occlusion, occlusion + n, 0.0f);
    if (indirect) std::fill(indirect, indirect + 3 * n, 0.0f);
}

struct Vm::Impl {
    bc::Program prog;
    ShadingServices default_services;
    ShadingServices* services = nullptr;
    std::vector<float> arena;
    std::vector<size_t> offset;  // per register, into the arena
    std::vector<std::string> strings;  // per register (string registers only)
    std::vector<PInstr> code;
    std::vector<bool> param_set;
    // Looked up by string_view without building a string: the renderer binds globals every grid.
    struct NameHash {
        using is_transparent = void;
        size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
    };
    using NameMap = std::unordered_map<std::string, uint32_t, NameHash, std::equal_to<>>;
    NameMap globals;
    NameMap params;
    float* illum_L = nullptr;   // the L and Cl globals that illuminance sets
    float* illum_Cl = nullptr;
    const float* deriv[4] = {};  // u, v, du, dv: what derivatives are taken against
    uint64_t budget = 50'000'000;
    uint64_t executed = 0;
    // The frames' storage, lent to each run and taken back, so a varying `if` or loop does not
    // allocate a vector per grid.
    std::vector<vmi::Frame> frame_store;
    std::string out;
    std::vector<std::string> warnings;
    std::vector<std::string> warned;  // what has been warned about, so each is said once
    bool check_nonfinite = false;
    bool found_nonfinite = false;
    Vm::NonFinite nonfinite;
    void find_nonfinite(const vmi::Exec& x, uint32_t pc);
    // Profiling (set_profiling): the counts, this run's ticks per pc, and what a call spent in
    // the host's light shaders (left out of its instruction's time and of the run's CPU time).
    bool profiling = false;
    VmProfile prof;
    std::vector<uint64_t> run_ticks;
    uint64_t excluded_ticks = 0;      // during the instruction running now
    int64_t run_excluded_cpu_ns = 0;  // CPU time in the lights during this run
    int run_excluded_reads = 0;       // CPU clock reads inside it that are the VM's
    uint64_t min_read_ticks = UINT64_MAX;  // the cheapest read of the CPU clock seen
    double read_ticks_sum = 0;             // and the reads that held no gap
    uint64_t reads_counted = 0;
    template <bool Profile> bool run_loop(vmi::Exec& x, std::string& error);
    void finish_profiled_run(int64_t start_cpu_ns, uint64_t start_read_ticks);

    // Per entry of prog.globals: written at every running lane on every path before any read.
    std::vector<bool> overwritten;
    void find_overwritten_globals();

    float* reg(uint32_t r) { return arena.data() + offset[r]; }
    bool prepare(std::string& error);
    void reset_constants();
};

namespace vmi {

ShadingServices& services(Exec& x) { return *x.vm->services; }
const float* deriv_global(Exec& x, int which) { return x.vm->deriv[which]; }
const float* global_data(Exec& x, std::string_view name, bool& varying) {
    auto it = x.vm->globals.find(name);
    if (it == x.vm->globals.end()) return nullptr;
    varying = x.vm->prog.regs[it->second].varying;
    return x.vm->reg(it->second);
}
const std::vector<LightValues>& grid_lights(Exec& x) {
    if (!x.lights) {
        Vm::Impl& vm = *x.vm;
        if (!vm.profiling) {
            x.lights = &vm.services->lights();
        } else {
            // The light shaders are the host's work, not this shader's lines: their ticks leave
            // the calling instruction's, their CPU time the run's (read on the CPU clock, so
            // that time descheduled while they ran is not taken twice).
            const uint64_t t0 = profile_ticks();
            const int64_t c0 = thread_cpu_ns();
            x.lights = &vm.services->lights();
            const int64_t c1 = thread_cpu_ns();
            vm.excluded_ticks += profile_ticks() - t0;
            vm.run_excluded_cpu_ns += c1 - c0;
            vm.run_excluded_reads += 1;  // half of each of the two reads is the VM's
        }
    }
    return *x.lights;
}
const bc::Program& program(Exec& x) { return x.vm->prog; }
std::string& string_reg(Exec& x, uint32_t reg) { return x.vm->strings[reg]; }
std::string& output(Exec& x) { return x.vm->out; }
void warn_once(Exec& x, const std::string& key, const std::string& message) {
    auto& seen = x.vm->warned;
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) return;
    seen.push_back(key);
    auto [file, line] = x.vm->prog.line_of(x.pc - 1);
    std::string where = file == UINT32_MAX ? "" : fmt::format(" at {}:{}", x.vm->prog.str(file), line);
    x.vm->warnings.push_back(fmt::format("shader '{}'{}: {}", x.vm->prog.str(x.vm->prog.name), where, message));
}
float* reg_ptr(Exec& x, uint32_t reg) { return x.vm->reg(reg); }
bool reg_varying(Exec& x, uint32_t reg) { return x.vm->prog.regs[reg].varying; }

}  // namespace vmi

namespace {

// --- scalar functions for the opcodes --------------------------------------------------------------

float add_f(float a, float b) { return a + b; }
float sub_f(float a, float b) { return a - b; }
float mul_f(float a, float b) { return a * b; }
float div_f(float a, float b) { return rsl::safe_div(a, b); }
float neg_f(float a) { return -a; }
Vec3 add_t(Vec3 a, Vec3 b) { return a + b; }
Vec3 sub_t(Vec3 a, Vec3 b) { return a - b; }
Vec3 mul_t(Vec3 a, Vec3 b) { return a * b; }
Vec3 div_t(Vec3 a, Vec3 b) { return rsl::safe_div(a, b); }
Vec3 neg_t(Vec3 a) { return -a; }
Vec3 mul_tf(Vec3 a, float b) { return a * b; }
Vec3 div_tf(Vec3 a, float b) { return rsl::safe_div(a, b); }
Mat4 add_m(Mat4 a, Mat4 b) { return a + b; }
Mat4 sub_m(Mat4 a, Mat4 b) { return a - b; }
Mat4 mul_m(Mat4 a, Mat4 b) { return rsl::mul(a, b); }
Mat4 div_m(Mat4 a, Mat4 b) { return rsl::mul(a, rsl::inverse(b)); }
Mat4 neg_m(Mat4 a) { return -a; }
float dot_t(Vec3 a, Vec3 b) { return rsl::dot(a, b); }
Vec3 cross_t(Vec3 a, Vec3 b) { return rsl::cross(a, b); }
Vec3 f2t(float a) { return Vec3(a); }
Mat4 f2m(float a) { return Mat4(a); }
Vec3 make_t(float x, float y, float z) { return Vec3(x, y, z); }
float comp_t(Vec3 v, float i) { return rsl::comp(v, rsl::clamp_index(i, 2)); }
Vec3 setcomp_t(Vec3 v, float i, float x) {
    rsl::setcomp(v, rsl::clamp_index(i, 2), x);
    return v;
}
float mcomp(Mat4 m, float r, float c) { return rsl::comp(m, rsl::clamp_index(r, 3), rsl::clamp_index(c, 3)); }
Mat4 msetcomp(Mat4 m, float r, float c, float x) {
    rsl::setcomp(m, rsl::clamp_index(r, 3), rsl::clamp_index(c, 3), x);
    return m;
}
float lt_f(float a, float b) { return a < b ? 1.0f : 0.0f; }
float le_f(float a, float b) { return a <= b ? 1.0f : 0.0f; }
float gt_f(float a, float b) { return a > b ? 1.0f : 0.0f; }
float ge_f(float a, float b) { return a >= b ? 1.0f : 0.0f; }
float eq_f(float a, float b) { return a == b ? 1.0f : 0.0f; }
float ne_f(float a, float b) { return a != b ? 1.0f : 0.0f; }
float eq_t(Vec3 a, Vec3 b) { return a == b ? 1.0f : 0.0f; }
float ne_t(Vec3 a, Vec3 b) { return a != b ? 1.0f : 0.0f; }
float eq_m(Mat4 a, Mat4 b) { return a == b ? 1.0f : 0.0f; }
float ne_m(Mat4 a, Mat4 b) { return a != b ? 1.0f : 0.0f; }
float and_f(float a, float b) { return a != 0.0f && b != 0.0f ? 1.0f : 0.0f; }
float or_f(float a, float b) { return a != 0.0f || b != 0.0f ? 1.0f : 0.0f; }
float not_f(float a) { return a == 0.0f ? 1.0f : 0.0f; }
float sel_f(float c, float a, float b) { return c != 0.0f ? a : b; }
Vec3 sel_t(float c, Vec3 a, Vec3 b) { return c != 0.0f ? a : b; }
Mat4 sel_m(float c, Mat4 a, Mat4 b) { return c != 0.0f ? a : b; }

// --- kernels that the lane template does not cover -----------------------------------------------

// MOV of any kind and length, uniform or varying; a uniform source broadcasts.
void k_mov(Exec& x, const PInstr& in) {
    const bc::Register& r = x.vm->prog.regs[in.regs[0]];
    if (r.kind == RegKind::String) {
        for (uint32_t e = 0; e < r.length; ++e) x.vm->strings[in.regs[0] + e] = x.vm->strings[in.regs[1] + e];
        return;
    }
    int blocks = bc::components(r.kind) * static_cast<int>(r.length);
    float* d = in.p[0];
    const float* s = in.p[1];
    if (!in.varying[0]) {
        std::copy(s, s + blocks, d);
        return;
    }
    for (int b = 0; b < blocks; ++b) {
        float* db = d + b * N;
        if (in.varying[1]) {
            const float* sb = s + b * N;
            if (x.full)
                std::copy(sb, sb + x.n, db);
            else
                for (int i = 0; i < x.n; ++i) db[i] = x.mask[i] ? sb[i] : db[i];
        } else {
            float v = s[b];
            if (x.full)
                std::fill(db, db + x.n, v);
            else
                for (int i = 0; i < x.n; ++i) db[i] = x.mask[i] ? v : db[i];
        }
    }
}

void k_makem(Exec& x, const PInstr& in) {
    const auto& args = x.vm->prog.args;
    float* d = in.p[0];
    for (int k = 0; k < 16; ++k) {
        uint32_t r = args[in.raw[1] + static_cast<uint32_t>(k)];
        const float* s = x.vm->reg(r);
        bool sv = x.vm->prog.regs[r].varying;
        if (!in.varying[0]) {
            d[k] = s[0];
            continue;
        }
        for_active(x, [&](int i) { d[i + k * N] = sv ? s[i] : s[0]; });
    }
}

int array_index(float f, uint32_t length) {
    int i = rsl::clamp_index(f, static_cast<int>(length) - 1);
    return i;
}

void k_aget(Exec& x, const PInstr& in) {
    const bc::Register& arr = x.vm->prog.regs[in.regs[1]];
    int comps = bc::components(arr.kind);
    if (arr.kind == RegKind::String) {
        int i = array_index(in.p[2][0], arr.length);
        x.vm->strings[in.regs[0]] = x.vm->strings[in.regs[1] + static_cast<uint32_t>(i)];
        return;
    }
    const float* a = in.p[1];
    const float* idx = in.p[2];
    float* d = in.p[0];
    if (!in.varying[0]) {
        int e = array_index(idx[0], arr.length);
        for (int c = 0; c < comps; ++c) d[c] = a[e * comps + c];
        return;
    }
    size_t estride = static_cast<size_t>(comps) * (arr.varying ? N : 1);
    for_active(x, [&](int i) {
        int e = array_index(in.varying[2] ? idx[i] : idx[0], arr.length);
        const float* src = a + e * estride;
        for (int c = 0; c < comps; ++c) d[i + c * N] = arr.varying ? src[i + c * N] : src[c];
    });
}

void k_aset(Exec& x, const PInstr& in) {
    const bc::Register& arr = x.vm->prog.regs[in.regs[0]];
    int comps = bc::components(arr.kind);
    if (arr.kind == RegKind::String) {
        int i = array_index(in.p[1][0], arr.length);
        x.vm->strings[in.regs[0] + static_cast<uint32_t>(i)] = x.vm->strings[in.regs[2]];
        return;
    }
    float* a = in.p[0];
    const float* idx = in.p[1];
    const float* v = in.p[2];
    if (!arr.varying) {
        int e = array_index(idx[0], arr.length);
        for (int c = 0; c < comps; ++c) a[e * comps + c] = v[c];
        return;
    }
    size_t estride = static_cast<size_t>(comps) * N;
    for_active(x, [&](int i) {
        int e = array_index(in.varying[1] ? idx[i] : idx[0], arr.length);
        float* dst = a + e * estride;
        for (int c = 0; c < comps; ++c) dst[i + c * N] = in.varying[2] ? v[i + c * N] : v[c];
    });
}

void k_string_cmp(Exec& x, const PInstr& in) {
    bool eq = x.vm->strings[in.regs[1]] == x.vm->strings[in.regs[2]];
    float v = (in.op == Op::EQ) == eq ? 1.0f : 0.0f;
    float* d = in.p[0];
    if (!in.varying[0]) {
        d[0] = v;
        return;
    }
    for_active(x, [&](int i) { d[i] = v; });
}

void k_string_select(Exec& x, const PInstr& in) {
    x.vm->strings[in.regs[0]] = in.p[1][0] != 0.0f ? x.vm->strings[in.regs[2]] : x.vm->strings[in.regs[3]];
}

// --- control flow ----------------------------------------------------------------------------------

constexpr size_t kMaxFrames = 4096;

bool push_frame(Exec& x, FrameKind kind) {
    if (x.frames.size() >= kMaxFrames) {
        x.error = "control statements nested too deeply at run time";
        return false;
    }
    Frame& f = x.frames.emplace_back();
    f.kind = kind;
    std::memcpy(f.saved.data(), x.mask, N);
    f.saved_count = x.count;
    f.counted = true;
    if (kind != FrameKind::If) {  // an If's `extra` is IFV's to write, and no If reads `broken`
        std::memset(f.extra.data(), 0, N);
        std::memset(f.broken.data(), 0, N);
    }
    return true;
}

Frame* top(Exec& x, FrameKind kind) {
    if (x.frames.empty() || x.frames.back().kind != kind) {
        x.error = "corrupt control flow (a mask operation without its opening)";
        return nullptr;
    }
    return &x.frames.back();
}


void k_jmp(Exec& x, const PInstr& in) { x.pc = in.raw[0]; }
void k_brf(Exec& x, const PInstr& in) {
    if (in.p[0][0] == 0.0f) x.pc = in.raw[1];
}
// The mask kernels, built once per SIMD target (runtime/mask_loops.inc).
#define MORTAR_PER_TARGET_FILE "runtime/mask_loops.inc"
#define MORTAR_PER_TARGET_PREFIX masks
#include "runtime/per_target.h"

/// The build of mask kernel `fn` for the SIMD target in use.
#ifdef MORTAR_LANES_X86
#define MORTAR_MASK_KERNEL(fn) mask_kernel({&masks_scalar::fn, &masks_sse4::fn, &masks_avx2::fn, &masks_avx512::fn})
#else
#define MORTAR_MASK_KERNEL(fn) mask_kernel({&masks_scalar::fn, &masks_scalar::fn, &masks_scalar::fn, &masks_scalar::fn})
#endif
Kernel mask_kernel(std::array<Kernel, simd::kTargets> builds) { return builds[static_cast<size_t>(simd::target_index())]; }

void k_loopv(Exec& x, const PInstr&) { push_frame(x, FrameKind::Loop); }
// The running lanes leave (break) or skip to the next iteration of (continue) the n-th innermost
// loop: every frame inside it forgets them, so they reappear only where that loop says.
void leave(Exec& x, uint32_t n, bool is_continue, FrameKind until) {
    uint32_t loops = 0;
    for (size_t k = x.frames.size(); k-- > 0;) {
        Frame& f = x.frames[k];
        if (f.kind == FrameKind::Func && until != FrameKind::Func) break;
        bool target = until == FrameKind::Func ? f.kind == FrameKind::Func : f.kind == FrameKind::Loop && ++loops == n;
        if (target) {
            for (int i = 0; i < x.n; ++i) {
                if (is_continue)
                    f.extra[static_cast<size_t>(i)] |= x.mask[i];
                else if (until != FrameKind::Func)
                    f.broken[static_cast<size_t>(i)] |= x.mask[i];
            }
            std::memset(x.mask, 0, N);
            x.recount();
            return;
        }
        f.counted = false;
        for (int i = 0; i < x.n; ++i) {
            if (!x.mask[i]) continue;
            f.saved[static_cast<size_t>(i)] = 0;
            f.extra[static_cast<size_t>(i)] = f.kind == FrameKind::If ? f.extra[static_cast<size_t>(i)] : 0;
        }
    }
    x.error = "corrupt control flow (break, continue or return outside its construct)";
}
void k_breakv(Exec& x, const PInstr& in) { leave(x, in.raw[0], false, FrameKind::Loop); }
void k_contv(Exec& x, const PInstr& in) { leave(x, in.raw[0], true, FrameKind::Loop); }
void k_funcv(Exec& x, const PInstr&) { push_frame(x, FrameKind::Func); }
void k_retv(Exec& x, const PInstr&) { leave(x, 1, false, FrameKind::Func); }
// illuminance: selects light `from` or the next one with running lanes in the cone; sets L and Cl
// for it and narrows the mask. False when no light is left.
bool select_light(Exec& x, const PInstr& in, Frame& f, int from) {
    const auto& lights = grid_lights(x);
    float* L = x.vm->illum_L;
    float* Cl = x.vm->illum_Cl;
    const float* axis = in.p[0];
    const float* angle = in.p[1];
    for (int k = from; k < static_cast<int>(lights.size()); ++k) {
        const LightValues& l = lights[static_cast<size_t>(k)];
        if (!l.L) continue;  // an ambient light (no direction) is not gathered
        if (!light_in_category(l.category, string_reg(x, in.regs[2]))) continue;
        int count = 0;
        for (int i = 0; i < x.n; ++i) {
            uint8_t on = f.saved[static_cast<size_t>(i)] && !f.broken[static_cast<size_t>(i)];
            Vec3 lv = Lane<Vec3>::load<true>(l.L, i);
            if (on && lv == Vec3(0.0f)) on = 0;  // an ambient light is not gathered
            if (on) {
                Vec3 a = in.varying[0] ? Lane<Vec3>::load<true>(axis, i) : Lane<Vec3>::load<false>(axis, 0);
                float ang = in.varying[1] ? angle[i] : angle[0];
                if (a != Vec3(0.0f) && rsl::dot(rsl::normalize(lv), rsl::normalize(a)) < rsl::cos(ang)) on = 0;
            }
            x.mask[i] = on;
            count += on;
        }
        if (count == 0) continue;
        f.light = k;
        for (int i = 0; i < x.n; ++i) {
            if (!x.mask[i]) continue;
            if (L) Lane<Vec3>::store(L, i, Lane<Vec3>::load<true>(l.L, i));
            if (Cl) Lane<Vec3>::store(Cl, i, l.Cl ? Lane<Vec3>::load<true>(l.Cl, i) : Vec3(0.0f));
        }
        x.recount();
        return true;
    }
    std::memset(x.mask, 0, N);
    x.recount();
    return false;
}
void k_illumv(Exec& x, const PInstr& in) {
    if (!push_frame(x, FrameKind::Loop)) return;
    if (!select_light(x, in, x.frames.back(), 0)) x.pc = in.raw[2];
}
void k_illumnext(Exec& x, const PInstr& in) {
    Frame* f = top(x, FrameKind::Loop);
    if (!f) return;
    const PInstr& head = x.vm->code[in.raw[0] - 1];  // the ILLUMV just before the body
    if (head.op != Op::ILLUMV) {
        x.error = "corrupt control flow (ILLUMNEXT without its ILLUMV)";
        return;
    }
    if (select_light(x, head, *f, f->light + 1)) x.pc = in.raw[0];
}
void k_paramdef(Exec& x, const PInstr& in) {
    if (x.vm->param_set[in.raw[0]]) x.pc = in.raw[1];
}
void k_end(Exec&, const PInstr&) {}

// --- kernel selection --------------------------------------------------------------------------


#define MORTAR_PREPARE(name) Kernel prepare_##name(const PInstr& in, RegKind k)
MORTAR_PREPARE(MOV) { (void)in; (void)k; return &k_mov; }
// A single float or triple moves through the lane loop of the identity, built per SIMD target, so
// a uniform spread over a varying register (`Oi = 1`) and a varying copy run on whole registers;
// arrays, matrices and strings keep k_mov.
float copy_f(float a) { return a; }
Vec3 copy_t(Vec3 a) { return a; }
Kernel prepare_single_mov(const PInstr& in, const bc::Register& r) {
    if (r.length == 1 && r.kind == RegKind::Float) return lanes<&copy_f>(in);
    if (r.length == 1 && r.kind == RegKind::Triple) return lanes<&copy_t>(in);
    return &k_mov;
}
MORTAR_PREPARE(F2T) { (void)k; return lanes<&f2t>(in); }
MORTAR_PREPARE(F2M) { (void)k; return lanes<&f2m>(in); }
MORTAR_PREPARE(MAKET) { (void)k; return lanes<&make_t>(in); }
MORTAR_PREPARE(MAKEM) { (void)in; (void)k; return &k_makem; }
// A component chosen by a uniform index (xcomp, ycomp, zcomp, comp(v, 1)): one block of the
// triple, copied; a per-lane index needs the lane loop's select.
void k_comp_uniform_index(Exec& x, const PInstr& in) {
    const int c = rsl::clamp_index(in.p[2][0], 2);
    float* d = in.p[0];
    const float* s = in.p[1] + c * N;
    if (x.full) {
        std::copy(s, s + x.n, d);
    } else {
        for (int i = 0; i < x.n; ++i) d[i] = x.mask[i] ? s[i] : d[i];
    }
}
MORTAR_PREPARE(COMP) {
    (void)k;
    if (in.varying[0] && in.varying[1] && !in.varying[2]) return &k_comp_uniform_index;
    return lanes<&comp_t>(in);
}
MORTAR_PREPARE(SETCOMP) { (void)k; return lanes<&setcomp_t>(in); }
MORTAR_PREPARE(MCOMP) { (void)k; return lanes<&mcomp>(in); }
MORTAR_PREPARE(MSETCOMP) { (void)k; return lanes<&msetcomp>(in); }
MORTAR_PREPARE(AGET) { (void)in; (void)k; return &k_aget; }
MORTAR_PREPARE(ASET) { (void)in; (void)k; return &k_aset; }
MORTAR_PREPARE(ADD) { return k == RegKind::Float ? lanes<&add_f>(in) : lanes<&add_t>(in); }
MORTAR_PREPARE(SUB) { return k == RegKind::Float ? lanes<&sub_f>(in) : lanes<&sub_t>(in); }
MORTAR_PREPARE(MUL) { return k == RegKind::Float ? lanes<&mul_f>(in) : lanes<&mul_t>(in); }
MORTAR_PREPARE(DIV) { return k == RegKind::Float ? lanes<&div_f>(in) : lanes<&div_t>(in); }
MORTAR_PREPARE(NEG) { return k == RegKind::Float ? lanes<&neg_f>(in) : lanes<&neg_t>(in); }
MORTAR_PREPARE(MULTF) { (void)k; return lanes<&mul_tf>(in); }
MORTAR_PREPARE(DIVTF) { (void)k; return lanes<&div_tf>(in); }
MORTAR_PREPARE(MADD) { (void)k; return lanes<&add_m>(in); }
MORTAR_PREPARE(MSUB) { (void)k; return lanes<&sub_m>(in); }
MORTAR_PREPARE(MMUL) { (void)k; return lanes<&mul_m>(in); }
MORTAR_PREPARE(MDIV) { (void)k; return lanes<&div_m>(in); }
MORTAR_PREPARE(MNEG) { (void)k; return lanes<&neg_m>(in); }
MORTAR_PREPARE(DOT) { (void)k; return lanes<&dot_t>(in); }
MORTAR_PREPARE(CROSS) { (void)k; return lanes<&cross_t>(in); }
MORTAR_PREPARE(LT) { (void)k; return lanes<&lt_f>(in); }
MORTAR_PREPARE(LE) { (void)k; return lanes<&le_f>(in); }
MORTAR_PREPARE(GT) { (void)k; return lanes<&gt_f>(in); }
MORTAR_PREPARE(GE) { (void)k; return lanes<&ge_f>(in); }
MORTAR_PREPARE(EQ) {
    switch (k) {
    case RegKind::Float: return lanes<&eq_f>(in);
    case RegKind::Triple: return lanes<&eq_t>(in);
    case RegKind::Matrix: return lanes<&eq_m>(in);
    default: return &k_string_cmp;
    }
}
MORTAR_PREPARE(NE) {
    switch (k) {
    case RegKind::Float: return lanes<&ne_f>(in);
    case RegKind::Triple: return lanes<&ne_t>(in);
    case RegKind::Matrix: return lanes<&ne_m>(in);
    default: return &k_string_cmp;
    }
}
MORTAR_PREPARE(AND) { (void)k; return lanes<&and_f>(in); }
MORTAR_PREPARE(OR) { (void)k; return lanes<&or_f>(in); }
MORTAR_PREPARE(NOT) { (void)k; return lanes<&not_f>(in); }
MORTAR_PREPARE(SELECT) {
    switch (k) {
    case RegKind::Float: return lanes<&sel_f>(in);
    case RegKind::Triple: return lanes<&sel_t>(in);
    case RegKind::Matrix: return lanes<&sel_m>(in);
    default: return &k_string_select;
    }
}
MORTAR_PREPARE(CALL) { (void)in; (void)k; return nullptr; }  // chosen by select_builtin
MORTAR_PREPARE(JMP) { (void)in; (void)k; return &k_jmp; }
MORTAR_PREPARE(BRF) { (void)in; (void)k; return &k_brf; }
MORTAR_PREPARE(IFV) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_ifv); }
MORTAR_PREPARE(ELSEV) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_elsev); }
MORTAR_PREPARE(ENDIFV) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_endifv); }
MORTAR_PREPARE(LOOPV) { (void)in; (void)k; return &k_loopv; }
MORTAR_PREPARE(LOOPTEST) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_looptest); }
MORTAR_PREPARE(BREAKV) { (void)in; (void)k; return &k_breakv; }
MORTAR_PREPARE(CONTV) { (void)in; (void)k; return &k_contv; }
MORTAR_PREPARE(CONTPOINT) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_contpoint); }
MORTAR_PREPARE(ENDLOOPV) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_endloopv); }
MORTAR_PREPARE(FUNCV) { (void)in; (void)k; return &k_funcv; }
MORTAR_PREPARE(RETV) { (void)in; (void)k; return &k_retv; }
MORTAR_PREPARE(ENDFUNCV) { (void)in; (void)k; return MORTAR_MASK_KERNEL(k_endfuncv); }
MORTAR_PREPARE(ILLUMV) { (void)in; (void)k; return &k_illumv; }
MORTAR_PREPARE(ILLUMNEXT) { (void)in; (void)k; return &k_illumnext; }
MORTAR_PREPARE(PARAMDEF) { (void)in; (void)k; return &k_paramdef; }
MORTAR_PREPARE(END) { (void)in; (void)k; return &k_end; }
#undef MORTAR_PREPARE

bool is_control(Op op) {
    switch (op) {
    case Op::JMP: case Op::BRF: case Op::IFV: case Op::ELSEV: case Op::ENDIFV: case Op::LOOPV:
    case Op::LOOPTEST: case Op::BREAKV: case Op::CONTV: case Op::CONTPOINT: case Op::ENDLOOPV:
    case Op::FUNCV: case Op::RETV: case Op::ENDFUNCV: case Op::PARAMDEF: case Op::END:
    case Op::ILLUMV: case Op::ILLUMNEXT:
        return true;
    default: return false;
    }
}

}  // namespace

bool Vm::Impl::prepare(std::string& error) {
    services = services ? services : &default_services;
    size_t total = 0;
    offset.resize(prog.regs.size());
    for (size_t r = 0; r < prog.regs.size(); ++r) {
        const bc::Register& reg = prog.regs[r];
        offset[r] = total;
        size_t floats = static_cast<size_t>(bc::components(reg.kind)) * reg.length * (reg.varying ? N : 1);
        total += (floats + 15) & ~size_t{15};  // keep every register 64-byte aligned
    }
    arena.assign(total + 16, 0.0f);
    strings.assign(prog.regs.size(), std::string());
    reset_constants();
    for (const auto& g : prog.globals) globals[prog.str(g.name)] = g.reg;
    if (globals.count("L")) illum_L = reg(globals["L"]);
    if (globals.count("Cl")) illum_Cl = reg(globals["Cl"]);
    const char* deriv_names[4] = {"u", "v", "du", "dv"};
    for (int k = 0; k < 4; ++k)
        if (globals.count(deriv_names[k]) && prog.regs[globals[deriv_names[k]]].varying) deriv[k] = reg(globals[deriv_names[k]]);
    for (size_t i = 0; i < prog.params.size(); ++i) params[prog.str(prog.params[i].name)] = static_cast<uint32_t>(i);
    param_set.assign(prog.params.size(), false);

    code.resize(prog.code.size());
    for (size_t pc = 0; pc < prog.code.size(); ++pc) {
        const bc::Instr& in = prog.code[pc];
        PInstr& p = code[pc];
        p.op = in.op;
        p.control = is_control(in.op);
        p.raw[0] = in.a;
        p.raw[1] = in.b;
        p.raw[2] = in.c;
        p.raw[3] = in.d;
        const char* sig = bc::op_info(in.op).signature;
        RegKind kind = RegKind::Float;
        uint32_t k = 0;
        for (int i = 0; sig[i]; ++i) {
            char c = static_cast<char>(sig[i] | 0x20);
            if (c == 'j' || c == 'i' || c == 'b' || c == 'l') continue;
            uint32_t r = p.raw[i];
            if (k == 0 || c == 'x' || c == 'g') kind = prog.regs[r].kind;
            p.regs[k] = r;
            p.p[k] = reg(r);
            p.varying[k] = prog.regs[r].varying;
            ++k;
        }
        p.nargs = k;
        // Partial writes read their destination too: present it as the first argument as well.
        if (in.op == Op::SETCOMP || in.op == Op::MSETCOMP) {
            for (uint32_t j = p.nargs; j > 0; --j) {
                p.regs[j] = p.regs[j - 1];
                p.p[j] = p.p[j - 1];
                p.varying[j] = p.varying[j - 1];
            }
            ++p.nargs;
        }
        if (in.op == Op::EQ || in.op == Op::NE) kind = prog.regs[p.regs[1]].kind;
        if (in.op == Op::SELECT) kind = prog.regs[p.regs[0]].kind;
        if (in.op == Op::CALL) {
            p.first_arg = in.b;
            p.nargs = in.c;
            for (uint32_t j = 0; j < in.c && j < 8; ++j) {
                uint32_t r = prog.args[in.b + j];
                p.regs[j] = r;
                p.p[j] = reg(r);
                p.varying[j] = prog.regs[r].varying;
            }
            p.fn = select_builtin(in.a, p, SelectContext{prog, services->noise_variant()});
            if (!p.fn) {
                const auto& row = kBuiltinRows[in.a];
                error = fmt::format("builtin '{}' ({}) is not implemented by this runtime", row.name, row.signature);
                return false;
            }
            continue;
        }
        switch (in.op) {
#define MORTAR_OP(name, s, m) \
    case Op::name: p.fn = prepare_##name(p, kind); break;
#include "runtime/opcodes.def"
#undef MORTAR_OP
        default: break;
        }
        if (in.op == Op::MOV) p.fn = prepare_single_mov(p, prog.regs[p.regs[0]]);
        if (in.op == Op::BRF && prog.regs[in.a].varying) {
            error = fmt::format("instruction {} (BRF) branches on a varying register", pc);
            return false;
        }
    }
    find_overwritten_globals();
    return true;
}

// Which globals every path writes, over every running lane, before anything reads them: a forward
// "must" analysis over the control flow, revisiting an instruction whenever what reaches it shrinks. The state
// at an instruction is the set of globals already written and the depth of mask frames (a write
// covers every running lane only at depth 0, outside every varying if, loop and inlined
// function, where the mask is the run's own). What an instruction reads is its lower-case
// operands, a partial write's destination (SETCOMP, MSETCOMP, ASET) and every argument of a CALL;
// a CALL also reads the globals builtins take by name (u, v, du and dv for derivatives, L and Ps
// for lighting), and only its result counts as written. A global read while not yet written on
// some path, or missing at some END, is not overwritten. Anything the analysis does not expect
// (frames that do not nest, a jump out of range) leaves every global not overwritten.
void Vm::Impl::find_overwritten_globals() {
    const size_t ng = prog.globals.size();
    overwritten.assign(ng, false);
    if (ng == 0 || ng > 64 || prog.code.empty()) return;
    std::vector<int> global_of(prog.regs.size(), -1);
    for (size_t g = 0; g < ng; ++g) global_of[prog.globals[g].reg] = static_cast<int>(g);
    uint64_t implicit = 0;  // read by name inside builtins
    for (size_t g = 0; g < ng; ++g) {
        const std::string_view name = prog.str(prog.globals[g].name);
        if (name == "u" || name == "v" || name == "du" || name == "dv" || name == "L" || name == "Ps") implicit |= uint64_t{1} << g;
    }
    const size_t n = prog.code.size();
    struct State {
        bool seen = false;
        int depth = 0;
        uint64_t written = 0;
    };
    std::vector<State> at(n);
    std::vector<uint32_t> work{0};
    at[0].seen = true;
    uint64_t read_first = 0, at_end = ~uint64_t{0};
    bool reached_end = false;
    auto bit = [&](uint32_t r) { return r < global_of.size() && global_of[r] >= 0 ? uint64_t{1} << global_of[r] : 0; };
    auto flow = [&](uint32_t to, int depth, uint64_t written) {
        if (to >= n || depth < 0) return false;
        State& s = at[to];
        if (!s.seen) {
            s = State{true, depth, written};
        } else {
            if (s.depth != depth) return false;
            if ((s.written & written) == s.written) return true;
            s.written &= written;
        }
        work.push_back(to);
        return true;
    };
    while (!work.empty()) {
        const uint32_t pc = work.back();
        work.pop_back();
        const bc::Instr& in = prog.code[pc];
        const State s = at[pc];
        uint64_t reads = 0, writes = 0;
        if (in.op == Op::CALL) {
            const ParsedSignature sig = parse_builtin_signature(kBuiltinRows[in.a]);
            const uint32_t result = sig.ret.code != 'x' ? 1 : 0;
            for (uint32_t j = 0; j < in.c; ++j) (j < result ? writes : reads) |= bit(prog.args[in.b + j]);
            reads |= implicit;
        } else {
            const char* sig = bc::op_info(in.op).signature;
            const uint32_t ops[4] = {in.a, in.b, in.c, in.d};
            const bool partial = in.op == Op::SETCOMP || in.op == Op::MSETCOMP || in.op == Op::ASET;
            for (int i = 0; sig[i] && i < 4; ++i) {
                const char c = static_cast<char>(sig[i] | 0x20);
                if (c == 'j' || c == 'i' || c == 'b' || c == 'l') continue;
                const bool upper = sig[i] >= 'A' && sig[i] <= 'Z';
                if (!upper || partial) reads |= bit(ops[i]);
                if (upper && !partial) writes |= bit(ops[i]);
            }
            if (in.op == Op::MAKEM)
                for (uint32_t j = 0; j < in.c; ++j) reads |= bit(prog.args[in.b + j]);
        }
        read_first |= reads & ~s.written;
        const uint64_t written = s.written | (s.depth == 0 ? writes : 0);
        bool ok = true;
        switch (in.op) {
        case Op::END:
            reached_end = true;
            at_end &= written;
            break;
        case Op::JMP: ok = flow(in.a, s.depth, written); break;
        case Op::BRF:
        case Op::PARAMDEF: ok = flow(pc + 1, s.depth, written) && flow(in.b, s.depth, written); break;
        case Op::IFV: ok = flow(pc + 1, s.depth + 1, written) && flow(in.b, s.depth + 1, written); break;
        case Op::ELSEV: ok = flow(pc + 1, s.depth, written) && flow(in.a, s.depth, written); break;
        case Op::LOOPTEST: ok = flow(pc + 1, s.depth, written) && flow(in.b, s.depth, written); break;
        case Op::ILLUMV: ok = flow(pc + 1, s.depth + 1, written) && flow(in.c, s.depth + 1, written); break;
        case Op::ILLUMNEXT: ok = flow(pc + 1, s.depth, written) && flow(in.a, s.depth, written); break;
        case Op::LOOPV:
        case Op::FUNCV: ok = flow(pc + 1, s.depth + 1, written); break;
        case Op::ENDIFV:
        case Op::ENDLOOPV:
        case Op::ENDFUNCV: ok = flow(pc + 1, s.depth - 1, written); break;
        default: ok = flow(pc + 1, s.depth, written); break;
        }
        if (!ok) return;
    }
    if (!reached_end) return;
    for (size_t g = 0; g < ng; ++g) overwritten[g] = ((at_end & ~read_first) >> g) & 1;
}

void Vm::Impl::reset_constants() {
    for (const auto& n : prog.numbers) std::copy(n.values.begin(), n.values.end(), reg(n.reg));
    for (const auto& s : prog.string_inits)
        for (size_t e = 0; e < s.strings.size(); ++e) strings[s.reg + e] = prog.str(s.strings[e]);
}

std::unique_ptr<Vm> Vm::create(const bc::Program& program, std::string& error, ShadingServices* services) {
    auto impl = std::make_unique<Impl>();
    impl->prog = program;
    impl->services = services;
    if (!bc::verify(impl->prog, error)) return nullptr;
    if (!impl->prepare(error)) return nullptr;
    return std::unique_ptr<Vm>(new Vm(std::move(impl)));
}

Vm::Vm(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Vm::~Vm() = default;

const bc::Program& Vm::program() const { return m_impl->prog; }

float* Vm::global(std::string_view name) {
    auto it = m_impl->globals.find(name);
    return it == m_impl->globals.end() ? nullptr : m_impl->reg(it->second);
}

bool Vm::global_overwritten(std::string_view name) const {
    const bc::Program& prog = m_impl->prog;
    for (size_t g = 0; g < prog.globals.size() && g < m_impl->overwritten.size(); ++g)
        if (prog.str(prog.globals[g].name) == name) return m_impl->overwritten[g];
    return false;
}

bool Vm::global_is_varying(std::string_view name) const {
    auto it = m_impl->globals.find(name);
    return it != m_impl->globals.end() && m_impl->prog.regs[it->second].varying;
}

bool Vm::set_param(std::string_view name, const float* values, size_t count) {
    auto it = m_impl->params.find(name);
    if (it == m_impl->params.end()) return false;
    const bc::Param& p = m_impl->prog.params[it->second];
    const bc::Register& r = m_impl->prog.regs[p.reg];
    if (r.kind == RegKind::String) return false;
    const size_t once = static_cast<size_t>(bc::components(r.kind)) * r.length;
    float* d = m_impl->reg(p.reg);
    if (r.varying && count == once) {
        // One value for a varying parameter: the same at every lane (component-major storage).
        for (size_t k = 0; k < once; ++k) std::fill(d + k * N, d + (k + 1) * N, values[k]);
    } else if (count == once * (r.varying ? N : 1)) {
        std::copy(values, values + count, d);
    } else {
        return false;
    }
    m_impl->param_set[it->second] = true;
    return true;
}

bool Vm::set_param_string(std::string_view name, const std::string& value) {
    auto it = m_impl->params.find(name);
    if (it == m_impl->params.end()) return false;
    const bc::Param& p = m_impl->prog.params[it->second];
    if (m_impl->prog.regs[p.reg].kind != RegKind::String) return false;
    m_impl->strings[p.reg] = value;
    m_impl->param_set[it->second] = true;
    return true;
}

void Vm::clear_params() { std::fill(m_impl->param_set.begin(), m_impl->param_set.end(), false); }

const float* Vm::param(std::string_view name) const {
    auto it = m_impl->params.find(name);
    if (it == m_impl->params.end()) return nullptr;
    return m_impl->reg(m_impl->prog.params[it->second].reg);
}

const std::string* Vm::param_string(std::string_view name) const {
    NamedValue v;
    return param_value(name, v) ? v.text : nullptr;
}

bool Vm::param_value(std::string_view name, NamedValue& out) const {
    auto it = m_impl->params.find(name);
    if (it == m_impl->params.end()) return false;
    uint32_t reg = m_impl->prog.params[it->second].reg;
    const bc::Register& r = m_impl->prog.regs[reg];
    out.kind = r.kind;
    out.length = r.length;
    out.varying = r.varying;
    out.data = r.kind == RegKind::String ? nullptr : m_impl->reg(reg);
    out.text = r.kind == RegKind::String ? &m_impl->strings[reg] : nullptr;
    return true;
}

bool light_in_category(std::string_view light_category, std::string_view wanted) {
    if (wanted.empty()) return true;
    bool negate = wanted.front() == '-';
    if (negate) wanted.remove_prefix(1);
    bool found = false;
    while (!light_category.empty() && !found) {
        size_t comma = light_category.find(',');
        std::string_view name = light_category.substr(0, comma);
        while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
        while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
        found = name == wanted;
        light_category = comma == std::string_view::npos ? std::string_view() : light_category.substr(comma + 1);
    }
    return found != negate;
}

void Vm::set_instruction_budget(uint64_t budget) { m_impl->budget = budget; }
uint64_t Vm::executed() const { return m_impl->executed; }

std::vector<std::string> Vm::take_warnings() { return std::exchange(m_impl->warnings, {}); }

std::string Vm::take_output() { return std::exchange(m_impl->out, std::string()); }
bool Vm::has_output() const { return !m_impl->out.empty(); }
bool Vm::has_warnings() const { return !m_impl->warnings.empty(); }

float* Vm::reg_data(uint32_t id) { return id < m_impl->prog.regs.size() ? m_impl->reg(id) : nullptr; }

std::string Vm::reg_string(uint32_t id) const { return id < m_impl->strings.size() ? m_impl->strings[id] : std::string(); }

// After instruction `pc`: does a register it wrote hold a NaN or an infinity in a running lane?
// The written operands: upper-case letters of the opcode's signature; for a CALL, the result and
// the builtin's output (&) arguments.
void Vm::Impl::find_nonfinite(const vmi::Exec& x, uint32_t pc) {
    const PInstr& in = code[pc];
    const bc::Instr& raw = prog.code[pc];
    std::vector<bool> written(in.nargs, false);
    std::string opname = bc::op_info(in.op).name;
    if (in.op == Op::CALL) {
        const BuiltinRow& row = kBuiltinRows[raw.a];
        ParsedSignature sig = parse_builtin_signature(row);
        opname = fmt::format("CALL {} {}", row.name, row.signature);
        size_t k = 0;
        if (sig.ret.code != 'x' && k < written.size()) written[k++] = true;
        for (size_t a = 0; a < sig.args.size() && k < written.size(); ++a, ++k) written[k] = sig.args[a].output;
    } else {
        const char* sig = bc::op_info(in.op).signature;
        uint32_t k = 0;
        for (int i = 0; sig[i] && k < in.nargs; ++i) {
            char c = static_cast<char>(sig[i] | 0x20);
            if (c == 'j' || c == 'i' || c == 'b' || c == 'l') continue;
            written[k++] = sig[i] >= 'A' && sig[i] <= 'Z';
        }
    }
    auto value_at = [&](uint32_t r, int lane, int comp) {
        const bc::Register& reg = prog.regs[r];
        return reg.varying ? arena[offset[r] + static_cast<size_t>(comp) * N + static_cast<size_t>(lane)] : arena[offset[r] + static_cast<size_t>(comp)];
    };
    for (uint32_t k = 0; k < in.nargs && k < 8; ++k) {
        if (!written[k]) continue;
        const uint32_t r = in.regs[k];
        const bc::Register& reg = prog.regs[r];
        if (reg.kind == RegKind::String) continue;
        const int floats = bc::components(reg.kind) * static_cast<int>(reg.length);
        for (int lane = 0; lane < (reg.varying ? x.n : 1); ++lane) {
            if (reg.varying && !x.mask[lane]) continue;
            bool bad = false;
            for (int c = 0; c < floats && !bad; ++c) bad = !std::isfinite(value_at(r, lane, c));
            if (!bad) continue;
            found_nonfinite = true;
            nonfinite.pc = pc;
            nonfinite.lane = lane;
            auto [file, line] = prog.line_of(pc);
            nonfinite.where = file == UINT32_MAX ? std::string() : fmt::format("{}:{}", prog.str(file), line);
            nonfinite.instruction = opname;
            nonfinite.values.clear();
            for (uint32_t j = 0; j < in.nargs && j < 8; ++j) {
                const bc::Register& o = prog.regs[in.regs[j]];
                std::string name = o.name == UINT32_MAX ? fmt::format("r{}", in.regs[j]) : prog.str(o.name);
                if (o.kind == RegKind::String) {
                    nonfinite.values += fmt::format("{}{} = \"{}\"", j ? ", " : "", name, strings[in.regs[j]]);
                    continue;
                }
                std::string v;
                const int n = std::min(bc::components(o.kind) * static_cast<int>(o.length), 16);
                for (int c = 0; c < n; ++c) v += fmt::format("{}{}", c ? " " : "", value_at(in.regs[j], o.varying ? lane : 0, c));
                nonfinite.values += fmt::format("{}{}{} = {}", j ? ", " : "", written[j] ? "=> " : "", name, n > 1 ? "(" + v + ")" : v);
            }
            return;
        }
    }
}

void Vm::set_check_nonfinite(bool on) { m_impl->check_nonfinite = on; }
const Vm::NonFinite* Vm::first_nonfinite() const { return m_impl->found_nonfinite ? &m_impl->nonfinite : nullptr; }
void Vm::clear_nonfinite() { m_impl->found_nonfinite = false; }

void Vm::set_profiling(bool on) {
    Impl& vm = *m_impl;
    vm.profiling = on;
    if (!on) return;
    vm.prof = VmProfile{};
    vm.prof.code.assign(vm.code.size(), InstrCost{});
    vm.run_ticks.assign(vm.code.size(), 0);
    profile_ns_per_tick();  // calibrated now, not inside the first run
}
bool Vm::profiling() const { return m_impl->profiling; }
const VmProfile& Vm::profile() const { return m_impl->prof; }

// The dispatch loop, compiled twice: without profiling it is the plain loop; with it, each
// instruction that runs ends with one read of the time-stamp counter, and its time since the
// previous read (less any light shaders it ran) goes to its pc.
template <bool Profile> bool Vm::Impl::run_loop(Exec& x, std::string& error) {
    const PInstr* pcode = code.data();
    uint64_t done = 0;
    const uint64_t limit = budget;
    InstrCost* cost = Profile ? prof.code.data() : nullptr;
    uint64_t* ticks = Profile ? run_ticks.data() : nullptr;
    uint64_t last = Profile ? profile_ticks() : 0;
    while (true) {
        const PInstr& in = pcode[x.pc];
        if (in.op == Op::END) break;
        const uint32_t pc = x.pc++;  // a jump moves x.pc
        if (++done > limit) {
            auto [file, line] = prog.line_of(pc);
            std::string where = file == UINT32_MAX ? "" : fmt::format(" at {}:{}", prog.str(file), line);
            error = fmt::format("shader '{}' exceeded its instruction budget of {}{}", prog.str(prog.name), limit, where);
            executed = done;
            return false;
        }
        if constexpr (Profile) {
            ++cost[pc].dispatches;
            cost[pc].lanes += static_cast<uint64_t>(x.count);
        }
        if (x.count == 0 && !in.control) continue;
        in.fn(x, in);
        if constexpr (Profile) {
            const uint64_t now = profile_ticks();
            // Signed: a counter read on another core may lag the previous read by a little.
            const int64_t spent = static_cast<int64_t>(now - last - excluded_ticks);
            ticks[pc] += spent > 0 ? static_cast<uint64_t>(spent) : 0;
            excluded_ticks = 0;
            last = now;
        }
        if (check_nonfinite && !found_nonfinite && !in.control) find_nonfinite(x, pc);
        if (!x.error.empty()) {
            auto [file, line] = prog.line_of(x.pc - 1);
            std::string where = file == UINT32_MAX ? "" : fmt::format(" at {}:{}", prog.str(file), line);
            error = fmt::format("shader '{}'{}: {}", prog.str(prog.name), where, x.error);
            executed = done;
            return false;
        }
    }
    executed = done;
    return true;
}

// Turns this run's ticks into CPU seconds per instruction. The counter runs in wall time, the
// profile wants CPU time: where the run's ticks exceed its CPU time (less the lights') by more
// than a little, the thread was descheduled. One gap lands inside one instruction's ticks, so it
// is taken from the longest one if that can hold it; time lost more evenly (a hypervisor's steal)
// scales the whole run. What the run's CPU time holds beyond its instructions is the entry and
// exit, which also carries the two reads of the CPU clock (each a system call; half of each falls
// outside the interval they measure, so one read's cost is added).
void Vm::Impl::finish_profiled_run(int64_t start_cpu_ns, uint64_t start_read_ticks) {
    const uint64_t t0 = profile_ticks();
    const int64_t end_cpu_ns = thread_cpu_ns();
    const uint64_t end_read_ticks = profile_ticks() - t0;
    const double ns_per_tick = profile_ns_per_tick();
    // A system call is where a descheduled thread resumes, so a read's ticks may hold a gap: the
    // cost of a read is the mean of those under four times the cheapest seen.
    for (uint64_t r : {start_read_ticks, end_read_ticks}) {
        min_read_ticks = std::min(min_read_ticks, r);
        if (r > 4 * min_read_ticks) continue;
        read_ticks_sum += static_cast<double>(r);
        ++reads_counted;
    }
    const double read_ns = reads_counted ? read_ticks_sum / static_cast<double>(reads_counted) * ns_per_tick : 0.0;
    const double cpu_ns = static_cast<double>(end_cpu_ns - start_cpu_ns - run_excluded_cpu_ns) +
                          read_ns * run_excluded_reads;
    uint64_t sum = 0, longest = 0;
    size_t longest_pc = 0;
    for (size_t pc = 0; pc < run_ticks.size(); ++pc) {
        sum += run_ticks[pc];
        if (run_ticks[pc] > longest) {
            longest = run_ticks[pc];
            longest_pc = pc;
        }
    }
    const double wall_ns = static_cast<double>(sum) * ns_per_tick;
    const double excess = wall_ns - cpu_ns;
    double scale = ns_per_tick * 1e-9, cut = 0;
    if (excess > 2000.0 + 0.02 * cpu_ns) {
        if (static_cast<double>(longest) * ns_per_tick >= excess)
            cut = excess * 1e-9;
        else
            scale *= cpu_ns > 0 ? cpu_ns / wall_ns : 0.0;
    }
    double total = 0;
    for (size_t pc = 0; pc < run_ticks.size(); ++pc) {
        if (run_ticks[pc] == 0) continue;
        double s = static_cast<double>(run_ticks[pc]) * scale - (pc == longest_pc ? cut : 0.0);
        s = std::max(s, 0.0);
        prof.code[pc].seconds += s;
        total += s;
        run_ticks[pc] = 0;
    }
    // Half of each of the run's own two reads falls outside the interval they measure.
    prof.overhead_seconds += std::max(cpu_ns * 1e-9 - total, 0.0) + read_ns * 1e-9;
    ++prof.runs;
    run_excluded_cpu_ns = 0;
    run_excluded_reads = 0;
    excluded_ticks = 0;
}

bool Vm::run(int width, int height, std::string& error, const uint8_t* active, uint32_t seed) {
    Impl& vm = *m_impl;
    const bool profiling = vm.profiling;
    const uint64_t before_read = profiling ? profile_ticks() : 0;
    const int64_t start_cpu = profiling ? thread_cpu_ns() : 0;
    const uint64_t start_read = profiling ? profile_ticks() - before_read : 0;
    if (width < 1 || height < 1 || width * height > N) {
        error = fmt::format("a grid of {}x{} points does not fit the VM's {} lanes", width, height, N);
        return false;
    }
    Exec x;
    x.vm = &vm;
    x.n = width * height;
    x.width = width;
    x.height = height;
    x.seed = seed;
    if (active) {
        for (int i = 0; i < x.n; ++i) x.mask[i] = active[i] ? 1 : 0;
        x.recount();
    } else {
        // The usual case, a whole grid: no per-lane test, no count.
        std::memset(x.mask, 1, static_cast<size_t>(x.n));
        x.count = x.n;
        x.full = true;
    }
    if (x.n < N) std::memset(x.mask + x.n, 0, static_cast<size_t>(N - x.n));
    x.frames = std::move(vm.frame_store);
    x.frames.clear();
    const bool ok = profiling ? vm.run_loop<true>(x, error) : vm.run_loop<false>(x, error);
    vm.frame_store = std::move(x.frames);
    if (profiling) vm.finish_profiled_run(start_cpu, start_read);
    return ok;
}

}  // namespace mortar
