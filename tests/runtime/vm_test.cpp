// VM tests: masking and control flow, the runaway guard, parameters, what code generation
// leaves uniform or folds away, and the .slo format against truncated and damaged files.
#include <algorithm>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/simd.h"

using namespace mortar;

namespace {

bc::Program compile(const std::string& source, const std::string& name = "t.sl") {
    FrontEnd fe;
    bc::Program prog;
    EXPECT_TRUE(fe.run_text(name, source, {}) && fe.generate(prog)) << fe.report();
    return prog;
}

// Runs `source` on a width x 1 grid and returns the captured float `x` (Ci's first component).
std::vector<float> run_x(const std::string& source, int width, GridOptions opt = {}) {
    bc::Program prog = compile(source);
    opt.width = width;
    opt.height = 1;
    opt.capture = {"Ci"};
    GridResult r;
    std::string err;
    EXPECT_TRUE(run_grid(prog, opt, r, err)) << err;
    std::vector<float> x;
    if (r.values.empty()) return x;
    for (size_t i = 0; i < r.values[0].second.size(); i += 3) x.push_back(r.values[0].second[i]);
    return x;
}

std::string surface(const std::string& body) { return "surface t() {\n" + body + "\n}\n"; }

const std::string kSource = std::string(MORTAR_SOURCE_DIR);

}  // namespace

TEST(Vm, OneValueForAVaryingParameterHoldsAtEveryPoint) {
    // slrun -p vf=0.25 and the renderer give a varying parameter one value: every lane takes it,
    // and Ci = vf + u shows both the value and that the lanes stay apart (u = i / 4 on 5 points).
    GridOptions opt;
    opt.params = {{"vf", {0.25f}}};
    std::vector<float> x = run_x("surface t(varying float vf = 0) { Ci = vf + u; }", 5, opt);
    ASSERT_EQ(x.size(), 5u);
    for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(x[static_cast<size_t>(i)], 0.25f + static_cast<float>(i) / 4) << i;
}

TEST(Vm, MaskedLaneKeepsItsValue) {
    // u is 0, 0.5, 1 on three points: only the last takes the branch.
    EXPECT_EQ(run_x(surface("float x = 5; if (u > 0.5) x = 7; Ci = x;"), 3), (std::vector<float>{5, 5, 7}));
}

TEST(Vm, NestedVaryingIfElse) {
    std::string body = R"(
        float x = 0;
        if (u < 0.3) x = 1;
        else if (u < 0.6) { x = 2; if (u > 0.45) x = 20; }
        else x = 3;
        Ci = x;)";
    // u = 0, 0.25, 0.5, 0.75, 1
    EXPECT_EQ(run_x(surface(body), 5), (std::vector<float>{1, 1, 20, 3, 3}));
}

TEST(Vm, BreakAndContinueInAVaryingLoop) {
    // Lane k (u = k/4, n = 4u = k) adds the even i below 6, stopping after i reaches n + 2.
    std::string body = R"(
        float n = u * 4, i, sum = 0;
        for (i = 0; i < 6; i += 1) {
            if (i > n + 2) break;
            if (mod(i, 2) == 1) continue;
            sum += i;
        }
        Ci = sum;)";
    // n=0: i = 0..2 -> 0+2 = 2; n=1: 0..3 -> 2; n=2: 0..4 -> 6; n=3: 0..5 -> 6; n=4: 0..5 -> 6.
    EXPECT_EQ(run_x(surface(body), 5), (std::vector<float>{2, 2, 6, 6, 6}));
}

TEST(Vm, BreakLeavesTwoLoops) {
    std::string body = R"(
        float i, j, count = 0;
        for (i = 0; i < 3; i += 1) {
            for (j = 0; j < 3; j += 1) {
                if (u > 0.5 && i == 1 && j == 1) break 2;
                count += 1;
            }
        }
        Ci = count;)";
    // The lane with u = 1 stops at i = 1, j = 1 after 3 + 1 iterations; the others count 9.
    EXPECT_EQ(run_x(surface(body), 3), (std::vector<float>{9, 9, 4}));
}

TEST(Vm, ReturnFromAFunctionUnderAPartialMask) {
    std::string src = R"(
        float pick(float a) {
            if (a > 0.5) return 10;
            float b = a * 2;
            return b;
        }
        surface t() { Ci = pick(u); })";
    EXPECT_EQ(run_x(src, 3), (std::vector<float>{0, 1, 10}));
}

TEST(Vm, WhileWithAUniformConditionAndAVaryingBreak) {
    std::string body = R"(
        float k = 0;
        while (k < 10) {
            if (k >= u * 4) break;
            k += 1;
        }
        Ci = k;)";
    EXPECT_EQ(run_x(surface(body), 3), (std::vector<float>{0, 2, 4}));
}

TEST(Vm, SameResultsAtGridWidthOneAndFullWidth) {
    std::string body = R"(
        float x = u * 3, y = 0, i;
        for (i = 0; i < 4; i += 1) { if (x > i) y += sin(x * i); else y -= 1; }
        Ci = color(y, floor(x * 2.5), mod(-x, 1.5));)";
    bc::Program prog = compile(surface(body));
    auto run = [&](int tile) {
        GridOptions opt;
        opt.width = opt.height = 8;
        opt.tile_width = opt.tile_height = tile;
        opt.capture = {"Ci"};
        GridResult r;
        std::string err;
        EXPECT_TRUE(run_grid(prog, opt, r, err)) << err;
        return r.values[0].second;
    };
    EXPECT_EQ(run(1), run(8));
    EXPECT_EQ(run(1), run(16));
}

TEST(Vm, VaryingControlFlowGivesTheReferenceLanesOnEveryTarget) {
    // Nested varying if/else, a varying loop with break and continue, on every SIMD target (the
    // mask kernels are built per target), in 4x4 tiles (some wholly inside the first branch, some
    // wholly outside it: the all-on and all-off masks), whole 16x16 ones and ragged ones. The
    // reference is the same logic in C++ on the runner's u and v.
    const std::string body = R"(
        float x = 0;
        if (u < 0.3) x = 1;
        else if (v < 0.5) { x = 2; if (u > 0.6) x = 20; else x = 21; }
        else x = 3;
        float i, acc = 0;
        for (i = 0; i < 8; i += 1) { if (i > u * 8) break; if (mod(i, 2) == 1) continue; acc += i; }
        Ci = color(x, acc, 0);)";
    const bc::Program prog = compile(surface(body));
    const int W = 37, H = 23;
    const float su = 1.0f / static_cast<float>(W - 1), sv = 1.0f / static_cast<float>(H - 1);
    std::vector<float> want;
    for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
            const float u = static_cast<float>(i) * su, v = static_cast<float>(j) * sv;
            const float x = u < 0.3f ? 1.0f : v < 0.5f ? (u > 0.6f ? 20.0f : 21.0f) : 3.0f;
            float acc = 0;
            for (int k = 0; k < 8; ++k) {
                if (static_cast<float>(k) > u * 8.0f) break;
                if (k % 2 == 1) continue;
                acc += static_cast<float>(k);
            }
            want.insert(want.end(), {x, acc, 0.0f});
        }
    for (const std::string& target : simd::available_targets()) {
        std::string err;
        ASSERT_TRUE(simd::use_target(target, err)) << err;
        for (int tile : {4, 16}) {
            GridOptions opt;
            opt.width = W;
            opt.height = H;
            opt.tile_width = opt.tile_height = tile;
            opt.capture = {"Ci"};
            GridResult r;
            ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
            EXPECT_EQ(r.values[0].second, want) << target << ", tiles of " << tile;
        }
    }
    std::string err;
    ASSERT_TRUE(simd::use_target("best", err)) << err;
}

TEST(Vm, ItKnowsWhichGlobalsEveryPathWritesBeforeReadingThem) {
    auto overwritten = [](const std::string& source, const char* name) {
        std::string err;
        auto vm = Vm::create(compile(source), err);
        EXPECT_TRUE(vm) << err;
        return vm && vm->global_overwritten(name);
    };
    const std::string flat = surface("Ci = color(u, v, 0.5); Oi = 1;");
    EXPECT_TRUE(overwritten(flat, "Ci"));
    EXPECT_TRUE(overwritten(flat, "Oi"));
    EXPECT_FALSE(overwritten(flat, "u"));           // only read
    EXPECT_FALSE(overwritten(surface("Ci = Ci + u;"), "Ci"));  // read first
    EXPECT_FALSE(overwritten(surface("Oi = Ci; Ci = 1;"), "Ci"));
    EXPECT_TRUE(overwritten(surface("Oi = Ci; Ci = 1;"), "Oi"));
    // A varying if writes some lanes only; the others keep what the host put there.
    EXPECT_FALSE(overwritten(surface("if (u > 0.5) Ci = 1;"), "Ci"));
    // A uniform if: both branches write, or one path does not.
    EXPECT_TRUE(overwritten("surface t(float k = 1) { if (k > 0) Ci = 1; else Ci = 2; Oi = Ci; }", "Ci"));
    EXPECT_FALSE(overwritten("surface t(float k = 1) { if (k > 0) Ci = 1; Oi = 1; }", "Ci"));
    EXPECT_TRUE(overwritten("surface t(float k = 1) { if (k > 0) Ci = 1; Oi = 1; }", "Oi"));
    // A uniform loop may run no times.
    EXPECT_FALSE(overwritten("surface t(float k = 3) { float i; for (i = 0; i < k; i += 1) Ci = i; }", "Ci"));
    // The shipped brick writes Ci through a builtin's result (mix) after a varying if has ended.
    const std::string brick = surface(R"(
        float ss = u * 4;
        if (mod(v * 4, 2) > 1) ss += 0.5;
        Ci = mix(color(1, 0, 0), color(0, 0, 1), ss - floor(ss));
        Oi = 1;)");
    EXPECT_TRUE(overwritten(brick, "Ci"));
    EXPECT_TRUE(overwritten(brick, "Oi"));
}

TEST(Vm, TheRunnerStillFillsWhatAShaderMayNotWrite) {
    // Tiles of one point, u = 0, 0.5, 1: the first writes Ci = 1, the next two must see the
    // runner's 0 rather than the first tile's 1; Oi, written everywhere, is 1 everywhere.
    GridOptions opt;
    opt.tile_width = opt.tile_height = 1;
    opt.capture = {"Ci", "Oi"};
    opt.width = 3;
    bc::Program prog = compile(surface("if (u < 0.25) Ci = 1; Oi = 1;"));
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    EXPECT_EQ(r.values[0].second, (std::vector<float>{1, 1, 1, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(r.values[1].second, (std::vector<float>(9, 1.0f)));
}

TEST(Vm, RunawayShadersStopAtTheBudget) {
    bc::Program prog = compile("surface spin() {\n  float x = 0;\n  while (x >= 0) { x += 1; }\n  Ci = x;\n}\n", "spin.sl");
    GridOptions opt;
    opt.instruction_budget = 1000;
    GridResult r;
    std::string err;
    EXPECT_FALSE(run_grid(prog, opt, r, err));
    EXPECT_NE(err.find("shader 'spin' exceeded its instruction budget of 1000 at spin.sl:3"), std::string::npos) << err;
}

TEST(Vm, ParameterDefaultsAreCodeAndCanBeOverridden) {
    std::string src = "surface t(float a = radians(180); float b = a * 2;) { Ci = color(a, b, 0); }";
    bc::Program prog = compile(src);
    GridOptions opt;
    opt.capture = {"Ci"};
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    EXPECT_FLOAT_EQ(r.values[0].second[0], 3.14159265f);
    EXPECT_FLOAT_EQ(r.values[0].second[1], 6.2831853f);
    opt.params = {{"a", {1.5f}}};
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    // b's default is computed from the a that was set.
    EXPECT_FLOAT_EQ(r.values[0].second[0], 1.5f);
    EXPECT_FLOAT_EQ(r.values[0].second[1], 3.0f);
}

TEST(Vm, OutputParametersAreReadBack) {
    std::string src = "surface t(output varying float coverage = 0;) { coverage = u * 2; }";
    bc::Program prog = compile(src);
    GridOptions opt;
    opt.width = 3;
    opt.capture = {"coverage"};
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    EXPECT_EQ(r.values[0].second, (std::vector<float>{0, 1, 2}));
}

TEST(Codegen, TheLecturesMacrosFoldToConstants) {
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_file(kSource + "/shaders/brick.sl", {}) && fe.generate(prog)) << fe.report();
    std::vector<bool> constant(prog.regs.size(), false);
    for (const auto& n : prog.numbers) constant[n.reg] = true;
    bool found_mwf = false, found_one_minus_mwf = false;
    for (const auto& n : prog.numbers) {
        // MWF = 0.01 * 0.5 / 0.26 and 1 - MWF, evaluated in float as the compiler does.
        float mwf = 0.005f / (0.25f + 0.01f);
        found_mwf |= n.values.size() == 1 && n.values[0] == mwf;
        found_one_minus_mwf |= n.values.size() == 1 && n.values[0] == 1.0f - mwf;
    }
    EXPECT_TRUE(found_mwf);
    EXPECT_TRUE(found_one_minus_mwf);
    for (const auto& in : prog.code) {
        if (in.op != bc::Op::ADD && in.op != bc::Op::SUB && in.op != bc::Op::MUL && in.op != bc::Op::DIV) continue;
        EXPECT_FALSE(constant[in.b] && constant[in.c]) << bc::op_info(in.op).name << " of two constants is left";
    }
}

TEST(Codegen, ParameterArithmeticAndUniformLoopsStayUniform) {
    std::string src = R"(
        surface t(float Ka = 1;) {
            float a = Ka * 2, i, acc = 0;
            for (i = 0; i < 4; i += 1) acc += a;
            float b = acc * s;
            Ci = b;
        })";
    bc::Program prog = compile(src);
    auto reg_named = [&](const std::string& n) -> const bc::Register* {
        for (const auto& r : prog.regs)
            if (r.name != UINT32_MAX && prog.str(r.name) == n) return &r;
        return nullptr;
    };
    ASSERT_TRUE(reg_named("a") && reg_named("i") && reg_named("acc") && reg_named("b"));
    EXPECT_FALSE(reg_named("a")->varying);
    EXPECT_FALSE(reg_named("i")->varying);
    EXPECT_FALSE(reg_named("acc")->varying);
    EXPECT_TRUE(reg_named("b")->varying);
    // A uniform loop branches; it pushes no mask.
    for (const auto& in : prog.code) EXPECT_NE(in.op, bc::Op::LOOPV);
}

TEST(Codegen, AVaryingBreakMakesTheLoopVarying) {
    bc::Program prog = compile(surface("float i, n = 0; for (i = 0; i < 4; i += 1) { if (s > 0.5) break; n += 1; } Ci = n;"));
    bool loopv = false, breakv = false;
    for (const auto& in : prog.code) {
        loopv |= in.op == bc::Op::LOOPV;
        breakv |= in.op == bc::Op::BREAKV;
    }
    EXPECT_TRUE(loopv);
    EXPECT_TRUE(breakv);
}

TEST(Codegen, UnusedComputationsAreRemoved) {
    bc::Program prog = compile(surface("float unused = sin(u) * 3; Ci = Cs;"));
    for (const auto& in : prog.code) {
        EXPECT_NE(in.op, bc::Op::CALL);
        EXPECT_NE(in.op, bc::Op::MUL);
    }
}

TEST(Codegen, DisassemblyShowsSourceLinesAndUniformity) {
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_text("d.sl", "surface d(float k = 2;) {\n  Ci = s * k;\n}\n", {}) && fe.generate(prog));
    std::string text = bc::disassemble(prog, [&](const std::string&, uint32_t line) {
        return std::string(fe.sources.line_text(1, line));
    });
    EXPECT_NE(text.find("d.sl:2:   Ci = s * k;\n"), std::string::npos) << text;
    // Ci (varying, written) := s (varying) * k (a uniform parameter), promoted to a color.
    EXPECT_NE(text.find("MUL       v"), std::string::npos) << text;
    EXPECT_NE(text.find("u0:k"), std::string::npos) << text;
}

TEST(Slo, RoundTripsExactly) {
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_file(kSource + "/shaders/spotlight.sl", {}) && fe.generate(prog));
    std::vector<uint8_t> bytes = bc::serialize(prog);
    bc::Program back;
    std::string err;
    ASSERT_TRUE(bc::deserialize(bytes.data(), bytes.size(), back, err)) << err;
    EXPECT_EQ(bc::serialize(back), bytes);
    EXPECT_EQ(bc::disassemble(back), bc::disassemble(prog));
}

TEST(Slo, EveryTruncationIsRejectedWithAMessage) {
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_file(kSource + "/shaders/brick.sl", {}) && fe.generate(prog));
    std::vector<uint8_t> bytes = bc::serialize(prog);
    for (size_t len = 0; len < bytes.size(); ++len) {
        bc::Program out;
        std::string err;
        EXPECT_FALSE(bc::deserialize(bytes.data(), len, out, err)) << "accepted a file cut to " << len << " bytes";
        EXPECT_FALSE(err.empty());
    }
}

TEST(Slo, DamagedFilesAreRejectedOrRunSafely) {
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_file(kSource + "/shaders/brick.sl", {}) && fe.generate(prog));
    const std::vector<uint8_t> bytes = bc::serialize(prog);
    std::mt19937 rng(2024);
    int accepted = 0, rejected = 0;
    for (int trial = 0; trial < 1000; ++trial) {
        std::vector<uint8_t> bad = bytes;
        int flips = 1 + static_cast<int>(rng() % 3);
        for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
        bc::Program out;
        std::string err;
        if (!bc::deserialize(bad.data(), bad.size(), out, err)) {
            EXPECT_FALSE(err.empty());
            ++rejected;
            continue;
        }
        // A damaged file that still verifies must run without undefined behaviour (the
        // sanitizer build checks that), stopping at the budget if it loops.
        ++accepted;
        GridOptions opt;
        opt.width = opt.height = 4;
        opt.instruction_budget = 20000;
        GridResult r;
        run_grid(out, opt, r, err);
    }
    // Most damage breaks a check; some (a changed constant, say) leaves a valid program.
    EXPECT_GT(rejected, 500);
    EXPECT_GT(accepted, 0);
}

TEST(Slo, TheVerifierRejectsAVaryingValueInAUniformRegister) {
    bc::Program p = compile(surface("uniform float k = 1; Ci = k;"));
    // Make k's register receive the varying global s.
    bc::Program bad = p;
    bc::Register vs;
    vs.kind = bc::RegKind::Float;
    vs.varying = true;
    bad.regs.push_back(vs);
    bc::Instr mov;
    mov.op = bc::Op::MOV;
    mov.b = static_cast<uint32_t>(bad.regs.size() - 1);
    for (uint32_t r = 0; r < bad.regs.size(); ++r)
        if (!bad.regs[r].varying && bad.regs[r].kind == bc::RegKind::Float) mov.a = r;
    bad.code.insert(bad.code.begin(), mov);
    std::string err;
    EXPECT_FALSE(bc::verify(bad, err));
    EXPECT_NE(err.find("varying value into uniform register"), std::string::npos) << err;
}

TEST(Slo, TheVerifierChecksJumpsAndRegisters) {
    bc::Program p = compile(surface("if (u > 0.5) Ci = 1;"));
    std::string err;
    for (auto& in : p.code) {
        if (in.op != bc::Op::IFV) continue;
        bc::Program bad = p;
        bad.code[static_cast<size_t>(&in - p.code.data())].b = 100000;
        EXPECT_FALSE(bc::verify(bad, err));
        EXPECT_NE(err.find("jump target 100000 is outside the code"), std::string::npos) << err;
        bad = p;
        bad.code[static_cast<size_t>(&in - p.code.data())].a = 99999;
        EXPECT_FALSE(bc::verify(bad, err));
        EXPECT_NE(err.find("register 99999 does not exist"), std::string::npos) << err;
    }
}

// The host writes a grid's globals straight into their registers, so a .slo that binds P to a
// float, du to a matrix or an unknown name must be refused before anything runs.
TEST(Slo, TheVerifierChecksEachGlobalAgainstItsDeclaredTypeAndDetail) {
    bc::Program p = compile(surface("Ci = color(du, dv, 0) + color(P) + xcomp(E);"));
    auto index_of = [&](const char* name) {
        for (size_t i = 0; i < p.globals.size(); ++i)
            if (p.str(p.globals[i].name) == name) return i;
        ADD_FAILURE() << name << " is not bound";
        return size_t{0};
    };
    auto register_where = [&](bc::RegKind kind, bool varying, uint32_t length) {
        for (uint32_t r = 0; r < p.regs.size(); ++r)
            if (p.regs[r].kind == kind && p.regs[r].varying == varying && p.regs[r].length == length) return r;
        p.regs.push_back(bc::Register{kind, varying, length});
        return static_cast<uint32_t>(p.regs.size() - 1);
    };
    std::string err;
    ASSERT_TRUE(bc::verify(p, err)) << err;
    struct Case {
        const char* global;
        bc::RegKind kind;
        bool varying;
        uint32_t length;
        const char* message;
    } cases[] = {
        {"P", bc::RegKind::Float, true, 1, "'P' is in a float register, not a triple"},
        {"du", bc::RegKind::Matrix, true, 1, "'du' is in a matrix register, not a float"},
        {"P", bc::RegKind::Triple, true, 4, "'P' is in a triple register array, not a triple"},
        {"P", bc::RegKind::Triple, false, 1, "'P' is varying but its register is uniform"},
        {"E", bc::RegKind::Triple, true, 1, "'E' is uniform but its register is varying"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.message);
        bc::Program saved = p;
        uint32_t r = register_where(c.kind, c.varying, c.length);
        p.globals[index_of(c.global)].reg = r;
        EXPECT_FALSE(bc::verify(p, err));
        EXPECT_NE(err.find(c.message), std::string::npos) << err;
        p = saved;
    }
    bc::Program bad = p;
    bad.strings.push_back("Pw");
    bad.globals[index_of("P")].name = static_cast<uint32_t>(bad.strings.size() - 1);
    EXPECT_FALSE(bc::verify(bad, err));
    EXPECT_NE(err.find("'Pw' is not a predefined variable"), std::string::npos) << err;
    bad = p;
    bad.globals.push_back(bad.globals[index_of("du")]);
    EXPECT_FALSE(bc::verify(bad, err));
    EXPECT_NE(err.find("'du' is listed twice"), std::string::npos) << err;
}

// One VM's registers are bounded in total, varying ones counted for every point of a grid.
TEST(Slo, TheVerifierBoundsTheRegisterMemoryOfOneVm) {
    bc::Program p = compile(surface("Ci = u;"));
    std::string err;
    // 2^16 varying floats per point are 2^16 * 256 lanes * 4 bytes = 64 MiB: allowed.
    p.regs.push_back(bc::Register{bc::RegKind::Float, true, 1u << 16});
    EXPECT_TRUE(bc::verify(p, err)) << err;
    // Four more such arrays make 320 MiB, over the 256 MiB bound, though each is within the
    // per-point float limit.
    for (int i = 0; i < 4; ++i) p.regs.push_back(bc::Register{bc::RegKind::Float, true, 1u << 16});
    EXPECT_FALSE(bc::verify(p, err));
    EXPECT_NE(err.find("more than 256 MiB"), std::string::npos) << err;
}

TEST(Vm, EveryShippedShaderCompilesVerifiesAndRuns) {
    size_t count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(kSource + "/shaders")) {
        if (entry.path().extension() != ".sl") continue;
        SCOPED_TRACE(entry.path().string());
        FrontEnd fe;
        bc::Program prog;
        ASSERT_TRUE(fe.run_file(entry.path().string(), {}) && fe.generate(prog)) << fe.report();
        std::string err;
        EXPECT_TRUE(bc::verify(prog, err)) << err;
        GridOptions opt;
        opt.width = opt.height = 4;
        GridResult r;
        EXPECT_TRUE(run_grid(prog, opt, r, err)) << err;
        ++count;
    }
    EXPECT_GE(count, 10u);
}

TEST(Vm, ALightShaderSetsLAndNarrowsToItsCone) {
    // A spotlight at the origin aimed down +z; Ps = (u, v, 0) on the grid lies in the z = 0 plane,
    // at 90 degrees from the axis: outside the 30-degree cone, so Cl stays 0, and L = Ps - from.
    FrontEnd fe;
    bc::Program prog;
    ASSERT_TRUE(fe.run_file(kSource + "/shaders/spotlight.sl", {}) && fe.generate(prog)) << fe.report();
    GridOptions opt;
    opt.width = 3;
    opt.capture = {"L", "Cl"};
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    EXPECT_EQ(r.values[0].second, (std::vector<float>{0, 0, 0, 0.5f, 0, 0, 1, 0, 0}));
    EXPECT_EQ(r.values[1].second, std::vector<float>(9, 0.0f));
    // From (0.5, 0, -1) the point (0.5, 0, 0) lies on the axis: lit with intensity / distance^2 = 1.
    opt.params = {{"from", {0.5f, 0, -1}}, {"to", {0.5f, 0, 0}}};
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    EXPECT_FLOAT_EQ(r.values[1].second[3], 1.0f);
    // (0, 0, 0) is 26.57 degrees off the axis, inside the 25..30 degree soft edge:
    // cos = 1/sqrt(1.25) = 0.894427; atten = cos^2 / |L|^2 = 0.8 / 1.25 = 0.64; the edge is
    // smoothstep(cos 30, cos 25, 0.894427) = t^2 (3 - 2t) with t = 0.705067, 0.790354; Cl = 0.505826.
    EXPECT_NEAR(r.values[1].second[0], 0.505826f, 1e-5f);
    EXPECT_NEAR(r.values[1].second[6], 0.505826f, 1e-5f);
}

TEST(Vm, DerivativesAreDifferencesAcrossTheGrid) {
    // On the grid runner u = i/4 on 5 columns and v = j on 2 rows, P = (u, v, 0), du = 0.25, dv = 1.
    bc::Program prog = compile(surface(R"(
        Ci = color(Du(u * u), Dv(v * 3), Deriv(u * u * u, u));
        Oi = color(area(P), zcomp(calculatenormal(P)), filterstep(0.5, u - 0.1, u + 0.1));)"));
    GridOptions opt;
    opt.width = 5;
    opt.height = 2;
    opt.capture = {"Ci", "Oi"};
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(prog, opt, r, err)) << err;
    const auto& ci = r.values[0].second;
    const auto& oi = r.values[1].second;
    for (int i = 0; i < 5; ++i) {
        SCOPED_TRACE(i);
        float u = static_cast<float>(i) / 4;
        // Central differences inside the grid are exact for a quadratic: Du(u^2) = 2u; at the
        // edges they are one-sided: 2u + du at the left, 2u - du at the right.
        float want_du = i == 0 ? 2 * u + 0.25f : i == 4 ? 2 * u - 0.25f : 2 * u;
        EXPECT_FLOAT_EQ(ci[static_cast<size_t>(i * 3)], want_du);
        EXPECT_FLOAT_EQ(ci[static_cast<size_t>(i * 3 + 1)], 3.0f);
        // d(u^3)/du centrally: ((u+h)^3 - (u-h)^3) / 2h = 3u^2 + h^2 with h = 0.25.
        if (i > 0 && i < 4) {
            EXPECT_NEAR(ci[static_cast<size_t>(i * 3 + 2)], 3 * u * u + 0.0625f, 1e-5f);
        }
        // area = |Du(P) du ^ Dv(P) dv| = |(0.25, 0, 0) ^ (0, 1, 0)| = 0.25; Du(P) ^ Dv(P) = (0, 0, 1).
        EXPECT_FLOAT_EQ(oi[static_cast<size_t>(i * 3)], 0.25f);
        EXPECT_FLOAT_EQ(oi[static_cast<size_t>(i * 3 + 1)], 1.0f);
        // A step at 0.5 box-filtered over [u - 0.1, u + 0.1]: the fraction of the box above 0.5.
        float want_fs = std::clamp((u + 0.1f - 0.5f) / 0.2f, 0.0f, 1.0f);
        EXPECT_NEAR(oi[static_cast<size_t>(i * 3 + 2)], want_fs, 1e-6f);
    }
}
