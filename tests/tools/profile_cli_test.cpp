// slrun --profile and slrender --profile: the per-line table as the programs print it, against
// counts made by hand and against --stats from the same run.
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

using mortar::test::run;
using mortar::test::TempDir;

namespace {

const std::string kBin = MORTAR_BIN_DIR;

struct Row {
    double share = 0, ms = 0;
    unsigned long long instructions = 0, lanes = 0;
    std::string where, rest;
};

// The table's rows, in the order printed.
std::vector<Row> rows(const std::string& out) {
    std::vector<Row> r;
    static const std::regex kRow(R"(^ +([\d.]+)% +([\d.]+) +(\d+) +(\d+) +(\S+(?: and exit\))?)(.*)$)");
    size_t start = 0;
    while (start < out.size()) {
        size_t end = out.find('\n', start);
        std::string line = out.substr(start, end == std::string::npos ? std::string::npos : end - start);
        start = end == std::string::npos ? out.size() : end + 1;
        std::smatch m;
        if (!std::regex_match(line, m, kRow)) continue;
        r.push_back({std::stod(m[1]), std::stod(m[2]), std::stoull(m[3]), std::stoull(m[4]), m[5], m[6]});
    }
    return r;
}

const Row* find(const std::vector<Row>& rs, const std::string& where) {
    for (const Row& r : rs)
        if (r.where == where) return &r;
    return nullptr;
}

double number_after(const std::string& text, const std::string& pattern) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(pattern))) return NAN;
    return std::stod(m[1]);
}

}  // namespace

TEST(ProfileCli, SlrunPrintsEachLineOfTheShaderAndItsIncludeByHand) {
    TempDir dir;
    dir.write("halve.h", "// halving, from an include\nfloat halve(float x)\n{\n    return x * 0.5;\n}\n");
    std::string sl = dir.write("count.sl",
                               "#include \"halve.h\"\n"
                               "surface count(float n = 5)\n"
                               "{\n"
                               "    float i = 0, acc = 0;\n"
                               "    while (i < n) {\n"
                               "        acc += noise(P * i);\n"
                               "        i += 1;\n"
                               "    }\n"
                               "    if (u < 0.5)\n"
                               "        acc = acc * 3;\n"
                               "    Ci = halve(acc);\n"
                               "}\n");
    std::string out, err;
    // Two runs of 4 x 4: u = column / 7 is below 0.5 in the left run's 16 lanes, in none of the right's.
    ASSERT_EQ(run(kBin + "/slrun " + sl + " --grid 8 4 --tile 4 4 --profile --stats", &out, &err), 0) << err;
    std::vector<Row> r = rows(out);
    const std::string f = dir.file("count.sl"), h = dir.file("halve.h");
    struct Want {
        std::string where;
        unsigned long long instructions, lanes;
    };
    // Per run (16 lanes), by hand: the loop body (MULTF, CALL noise, ADD) 5 times; the loop's
    // test (LT, BRF) 6 times and its jump back 5; the if's LT and IFV with all lanes and its
    // ENDIFV with those that took it (16 in the left run, none in the right, whose IFV jumps
    // straight to it, so the MUL of line 10 runs only in the left run); the inlined return
    // (MUL, JMP) and the F2T into Ci once.
    const std::vector<Want> want = {
        {f + ":6", 2 * 15, 2 * 15 * 16},       {f + ":5", 2 * 17, 2 * 17 * 16},
        {f + ":7", 2 * 5, 2 * 5 * 16},         {f + ":9", 2 * 3, 16 + 16 + 16 + 16 + 16 + 0},
        {f + ":10", 1, 16},                    {f + ":2", 2 * 2, 2 * 2 * 16},
        {f + ":4", 2 * 2, 2 * 2 * 16},         {h + ":4", 2 * 2, 2 * 2 * 16},
        {f + ":11", 2 * 1, 2 * 1 * 16},
    };
    unsigned long long total = 0;
    for (const Want& w : want) {
        const Row* row = find(r, w.where);
        ASSERT_NE(row, nullptr) << w.where << " in\n" << out;
        EXPECT_EQ(row->instructions, w.instructions) << w.where;
        EXPECT_EQ(row->lanes, w.lanes) << w.where;
        total += w.instructions;
    }
    EXPECT_NE(find(r, f + ":6")->rest.find("noise "), std::string::npos) << out;
    EXPECT_NE(find(r, f + ":6")->rest.find("acc += noise(P * i);"), std::string::npos) << out;
    // The totals are --stats': the same instruction count, and the runs.
    EXPECT_EQ(number_after(out, R"(over 2 grids, (\d+) instructions\n)"), static_cast<double>(total)) << out;
    EXPECT_EQ(number_after(out, R"(profile of shader 'count': [\d.]+ s of CPU time in the VM over 2 grids, (\d+) instructions)"),
              static_cast<double>(total)) << out;
    // Most expensive first, and the shares make 100% (each printed to 0.1%).
    double sum = 0;
    for (size_t i = 0; i < r.size(); ++i) {
        if (i > 0) {
            EXPECT_GE(r[i - 1].ms, r[i].ms) << out;
        }
        sum += r[i].share;
    }
    EXPECT_NEAR(sum, 100.0, 0.05 * static_cast<double>(r.size()) + 1e-9) << out;
}

TEST(ProfileCli, TheMarblesProfileMatchesItsStats) {
    TempDir dir;
    std::string out, err;
    ASSERT_EQ(run(kBin + "/slrender marble --res 128 128 --threads 2 --stats --profile -o " + dir.file("m.png"), &out, &err), 0)
        << err;
    // Every line of the marble's body ran; the two noise lines name noise.
    std::vector<Row> r = rows(out);
    ASSERT_GE(r.size(), 15u) << out;
    const Row* octaves = find(r, "marble.sl:14");
    ASSERT_NE(octaves, nullptr) << out;
    EXPECT_NE(octaves->rest.find("noise "), std::string::npos) << out;
    EXPECT_NE(octaves->rest.find("turb += abs(snoise(p * f)) / f;"), std::string::npos) << out;
    // The instructions are --stats' exactly (two threads' profiles merged), the grids too.
    const double stats_instr = number_after(out, R"(surface shader: [\d.]+ s of CPU time in the VM over \d+ grids, (\d+) instructions)");
    const double prof_instr = number_after(out, R"(profile of shader 'marble': [\d.]+ s of CPU time in the VM over \d+ grids, (\d+) instructions)");
    EXPECT_EQ(stats_instr, prof_instr) << out;
    EXPECT_EQ(number_after(out, R"(surface shader: [\d.]+ s of CPU time in the VM over (\d+) grids)"),
              number_after(out, R"(profile of shader 'marble': [\d.]+ s of CPU time in the VM over (\d+) grids)"))
        << out;
    double sum = 0;
    for (const Row& row : r) sum += row.share;
    EXPECT_NEAR(sum, 100.0, 0.05 * static_cast<double>(r.size()) + 1e-9) << out;
}

TEST(ProfileCli, TheTotalTimeMatchesStats) {
    // A shader heavy enough per grid (64 octaves of noise at each point) that the few microseconds
    // each grid spends reading the CPU clock (a system call, on both sides) do not decide it;
    // docs/architecture.md gives the marble's figures. Two numbers from one run, not a time bound:
    // on a quiet machine they agree within 5%; the bound is 15% because on a machine loaded
    // several times over its cores the per-line clock reads are preempted more often than the
    // per-grid ones, and this test is about the accounting, not the clock.
    TempDir dir;
    std::string sl = dir.write("heavy.sl",
                               "surface heavy()\n{\n    float i, x = 0;\n    for (i = 1; i <= 64; i += 1)\n"
                               "        x += noise(P * i) / i;\n    Ci = x * diffuse(normalize(N));\n}\n");
    std::string out, err;
    ASSERT_EQ(run(kBin + "/slrender " + sl + " --res 256 256 --threads 2 --stats --profile -o " + dir.file("h.png"), &out, &err), 0)
        << err;
    const double stats = number_after(out, R"(surface shader: ([\d.]+) s of CPU time in the VM)");
    const double profile = number_after(out, R"(profile of shader 'heavy': ([\d.]+) s of CPU time in the VM)");
    ASSERT_GT(stats, 0) << out;
    EXPECT_NEAR(profile, stats, 0.15 * stats) << out;
    // The octaves' line is most of it.
    std::vector<Row> r = rows(out);
    ASSERT_FALSE(r.empty()) << out;
    EXPECT_EQ(r[0].where, dir.file("heavy.sl") + ":5") << out;
}
