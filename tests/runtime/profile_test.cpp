// The per-line profile: exact instruction and instruction x lane counts for a shader whose control
// flow can be counted by hand, an include's lines under its own file, sorting, shares, and
// profiling changing nothing that the shader computes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/profile.h"
#include "tests/test_util.h"

using namespace mortar;
using mortar::test::TempDir;

namespace {

// Line numbers matter: the expectations below are per line of these two files.
const char* kInclude =
    "// halving, from an include\n"  // 1
    "float halve(float x)\n"          // 2
    "{\n"                             // 3
    "    return x * 0.5;\n"           // 4
    "}\n";                            // 5

const char* kShader =
    "#include \"halve.h\"\n"           // 1
    "surface count(float n = 5)\n"     // 2
    "{\n"                              // 3
    "    float i = 0, acc = 0;\n"      // 4
    "    while (i < n) {\n"            // 5
    "        acc += noise(P * i);\n"   // 6
    "        i += 1;\n"                // 7
    "    }\n"                          // 8
    "    if (u < 0.5)\n"               // 9
    "        acc = acc * 3;\n"         // 10
    "    Ci = halve(acc);\n"           // 11
    "}\n";                             // 12

struct Compiled {
    TempDir dir;
    std::string shader, include;
    bc::Program program;
};

void compile(Compiled& c) {
    c.shader = c.dir.write("count.sl", kShader);
    c.include = c.dir.write("halve.h", kInclude);
    FrontEnd fe;
    ASSERT_TRUE(fe.run_file(c.shader, {}) && fe.generate(c.program)) << fe.report();
}

const LineCost* find_line(const LineProfile& p, const std::string& file, uint32_t line) {
    for (const LineCost& l : p.lines)
        if (l.file == file && l.line == line) return &l;
    return nullptr;
}

// The instructions code generation puts on `line` of `file` (from the program's line table).
int instructions_on(const bc::Program& p, const std::string& file, uint32_t line) {
    int n = 0;
    for (uint32_t pc = 0; pc < p.code.size(); ++pc) {
        auto [f, l] = p.line_of(pc);
        if (f != UINT32_MAX && p.str(f) == file && l == line && p.code[pc].op != bc::Op::END) ++n;
    }
    return n;
}

}  // namespace

TEST(Profile, CountsEachLinesInstructionsAndLanesExactly) {
    Compiled c;
    compile(c);
    if (HasFatalFailure()) return;
    // One run over an 8 x 4 grid: 32 lanes; u = column / 7, so u < 0.5 in columns 0..3, 16 lanes.
    GridOptions opt;
    opt.width = 8;
    opt.height = 4;
    opt.tile_width = 8;
    opt.tile_height = 4;
    opt.profile = true;
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(c.program, opt, r, err)) << err;
    const LineProfile p = profile_by_line(c.program, r.profile);
    const uint64_t n = 5, lanes = 32, half = 16;

    struct Want {
        std::string file;
        uint32_t line;
        uint64_t instructions, lanes;
    };
    // By hand, from the language and the code generation scheme (docs/architecture.md):
    // line 2, the parameter's default: PARAMDEF, MOV once.
    // line 4, two initialisations: MOV i, MOV acc once.
    // line 5, a uniform loop: the test (LT, BRF) runs n + 1 times, the jump back n times.
    // line 6: MULTF, CALL noise, ADD, n times.   line 7: ADD, n times.
    // line 9, a varying if: LT and IFV with every lane, ENDIFV with the 16 that took it.
    // line 10: MUL with the 16 lanes.   halve.h:4, the inlined return: MUL (straight into the
    // result) and the jump to the function's end, once.   line 11: F2T into Ci, once.
    const std::vector<Want> want = {
        {c.shader, 2, 2, 2 * lanes},
        {c.shader, 4, 2, 2 * lanes},
        {c.shader, 5, 2 * (n + 1) + n, (2 * (n + 1) + n) * lanes},
        {c.shader, 6, 3 * n, 3 * n * lanes},
        {c.shader, 7, n, n * lanes},
        {c.shader, 9, 3, 2 * lanes + half},
        {c.shader, 10, 1, half},
        {c.include, 4, 2, 2 * lanes},
        {c.shader, 11, 1, lanes},
    };
    uint64_t instructions = 0, lane_total = 0;
    for (const Want& w : want) {
        const LineCost* l = find_line(p, w.file, w.line);
        ASSERT_NE(l, nullptr) << w.file << ":" << w.line;
        EXPECT_EQ(l->instructions, w.instructions) << w.file << ":" << w.line;
        EXPECT_EQ(l->lanes, w.lanes) << w.file << ":" << w.line;
        instructions += w.instructions;
        lane_total += w.lanes;
    }
    // Nothing else ran (the VM's entry and exit has no instructions), and the totals are the run's.
    EXPECT_EQ(p.instructions, instructions);
    EXPECT_EQ(p.lanes, lane_total);
    EXPECT_EQ(p.instructions, r.instructions);
    EXPECT_EQ(p.runs, 1u);
    for (const LineCost& l : p.lines)
        if (l.file.empty()) {
            EXPECT_EQ(l.instructions, 0u);
        }
    // The counts per line agree with the program's own line table: each straight-line line runs once.
    EXPECT_EQ(static_cast<uint64_t>(instructions_on(c.program, c.shader, 4)), 2u);
    EXPECT_EQ(static_cast<uint64_t>(instructions_on(c.program, c.include, 4)), 2u);
}

TEST(Profile, NamesTheBuiltinsOfALineAndSortsByCost) {
    Compiled c;
    compile(c);
    if (HasFatalFailure()) return;
    GridOptions opt;
    opt.width = 16;
    opt.height = 16;
    opt.profile = true;
    GridResult r;
    std::string err;
    ASSERT_TRUE(run_grid(c.program, opt, r, err)) << err;
    const LineProfile p = profile_by_line(c.program, r.profile);
    const LineCost* noise_line = find_line(p, c.shader, 6);
    ASSERT_NE(noise_line, nullptr);
    ASSERT_EQ(noise_line->builtins.size(), 1u);
    EXPECT_EQ(noise_line->builtins[0].name, "noise");
    EXPECT_LE(noise_line->builtins[0].seconds, noise_line->seconds);
    EXPECT_EQ(noise_line->builtins[0].lanes, 5u * 256u);  // 5 calls over 256 lanes
    double shares = 0, seconds = 0;
    for (size_t i = 0; i < p.lines.size(); ++i) {
        if (i > 0) {
            EXPECT_GE(p.lines[i - 1].seconds, p.lines[i].seconds) << i;
        }
        EXPECT_GE(p.lines[i].seconds, 0.0);
        shares += p.lines[i].share;
        seconds += p.lines[i].seconds;
    }
    EXPECT_NEAR(shares, 1.0, 1e-9);
    EXPECT_NEAR(seconds, p.seconds, 1e-12);
    EXPECT_GT(p.seconds, 0.0);
    // The table lists every line, the include under its own name, most expensive first.
    std::string table = format_profile(p);
    EXPECT_NE(table.find(c.include + ":4"), std::string::npos) << table;
    EXPECT_NE(table.find("  noise "), std::string::npos) << table;
    size_t first = table.find(p.lines[0].file.empty() ? "(VM entry and exit)"
                                                        : p.lines[0].file + ":" + std::to_string(p.lines[0].line));
    size_t last = table.find(p.lines.back().file.empty() ? "(VM entry and exit)"
                                                           : p.lines.back().file + ":" + std::to_string(p.lines.back().line));
    EXPECT_LT(first, last) << table;
}

TEST(Profile, ChangesNothingTheShaderComputes) {
    Compiled c;
    compile(c);
    if (HasFatalFailure()) return;
    GridOptions opt;
    opt.width = 20;
    opt.height = 15;
    opt.capture = {"Ci"};
    GridResult plain, profiled;
    std::string err;
    ASSERT_TRUE(run_grid(c.program, opt, plain, err)) << err;
    opt.profile = true;
    ASSERT_TRUE(run_grid(c.program, opt, profiled, err)) << err;
    EXPECT_EQ(plain.values, profiled.values);
    EXPECT_EQ(plain.instructions, profiled.instructions);
    EXPECT_TRUE(plain.profile.code.empty());
    EXPECT_EQ(profiled.profile.dispatches(), profiled.instructions);
    EXPECT_EQ(profiled.profile.runs, static_cast<uint64_t>(profiled.tiles));
}

TEST(Profile, MergingAddsTheCountsOfEachInstruction) {
    VmProfile a, b;
    a.code = {{1, 2, 0.5}, {3, 4, 0.25}};
    a.runs = 1;
    a.overhead_seconds = 0.125;
    b.code = {{10, 20, 1.0}, {30, 40, 2.0}};
    b.runs = 2;
    a.merge(b);
    ASSERT_EQ(a.code.size(), 2u);
    EXPECT_EQ(a.code[0].dispatches, 11u);
    EXPECT_EQ(a.code[1].lanes, 44u);
    EXPECT_DOUBLE_EQ(a.code[1].seconds, 2.25);
    EXPECT_EQ(a.runs, 3u);
    EXPECT_DOUBLE_EQ(a.seconds(), 0.125 + 1.5 + 2.25);
}
