// The per-line cost profile: the clock's calibration, merging, grouping by source line, the table.
#include "runtime/profile.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "runtime/builtin_rows.h"

namespace mortar {

double profile_ns_per_tick() {
#if defined(__x86_64__) || defined(__i386__)
    static const double ns = [] {
        // Both clocks run in wall time, so being descheduled during the wait changes nothing.
        auto t0 = std::chrono::steady_clock::now();
        uint64_t c0 = profile_ticks();
        auto t1 = t0;
        while (t1 - t0 < std::chrono::milliseconds(2)) t1 = std::chrono::steady_clock::now();
        uint64_t c1 = profile_ticks();
        double elapsed = std::chrono::duration<double, std::nano>(t1 - t0).count();
        return c1 > c0 ? elapsed / static_cast<double>(c1 - c0) : 1.0;
    }();
    return ns;
#else
    return 1.0;
#endif
}

int64_t thread_cpu_ns() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void VmProfile::merge(const VmProfile& other) {
    if (code.size() < other.code.size()) code.resize(other.code.size());
    for (size_t pc = 0; pc < other.code.size(); ++pc) {
        code[pc].dispatches += other.code[pc].dispatches;
        code[pc].lanes += other.code[pc].lanes;
        code[pc].seconds += other.code[pc].seconds;
    }
    overhead_seconds += other.overhead_seconds;
    runs += other.runs;
}

double VmProfile::seconds() const {
    double s = overhead_seconds;
    for (const InstrCost& c : code) s += c.seconds;
    return s;
}

uint64_t VmProfile::dispatches() const {
    uint64_t n = 0;
    for (const InstrCost& c : code) n += c.dispatches;
    return n;
}

LineProfile profile_by_line(const bc::Program& program, const VmProfile& profile) {
    LineProfile out;
    out.shader = program.str(program.name);
    out.runs = profile.runs;
    // (file index, line) -> row; the line table is sorted by pc, so one sweep finds each pc's line.
    std::map<std::pair<uint32_t, uint32_t>, size_t> rows;
    std::vector<std::map<std::string, BuiltinCost>> calls;
    auto row_for = [&](uint32_t file, uint32_t line) -> size_t {
        auto [it, fresh] = rows.emplace(std::make_pair(file, line), out.lines.size());
        if (fresh) {
            LineCost c;
            if (file != UINT32_MAX && file < program.strings.size()) {
                c.file = program.str(file);
                c.line = line;
            }
            out.lines.push_back(std::move(c));
            calls.emplace_back();
        }
        return it->second;
    };
    size_t next_line = 0;
    uint32_t file = UINT32_MAX, line = 0;
    const size_t n = std::min(profile.code.size(), program.code.size());
    for (size_t pc = 0; pc < n; ++pc) {
        while (next_line < program.lines.size() && program.lines[next_line].pc <= pc) {
            file = program.lines[next_line].file;
            line = program.lines[next_line].line;
            ++next_line;
        }
        const InstrCost& c = profile.code[pc];
        if (c.dispatches == 0) continue;
        size_t r = row_for(file, line);
        LineCost& row = out.lines[r];
        row.seconds += c.seconds;
        row.instructions += c.dispatches;
        row.lanes += c.lanes;
        const bc::Instr& in = program.code[pc];
        if (in.op == bc::Op::CALL && in.a < std::size(kBuiltinRows)) {
            BuiltinCost& b = calls[r][kBuiltinRows[in.a].name];
            b.name = kBuiltinRows[in.a].name;
            b.seconds += c.seconds;
            b.lanes += c.lanes;
        }
    }
    if (profile.overhead_seconds > 0 || profile.runs > 0) {
        size_t r = row_for(UINT32_MAX, UINT32_MAX);  // no line table entry has this key
        out.lines[r].entry_exit = true;
        out.lines[r].seconds += profile.overhead_seconds;
    }
    for (size_t r = 0; r < out.lines.size(); ++r) {
        for (auto& [name, b] : calls[r]) out.lines[r].builtins.push_back(std::move(b));
        std::stable_sort(out.lines[r].builtins.begin(), out.lines[r].builtins.end(),
                         [](const BuiltinCost& a, const BuiltinCost& b) { return a.seconds > b.seconds; });
    }
    for (const LineCost& l : out.lines) {
        out.seconds += l.seconds;
        out.instructions += l.instructions;
        out.lanes += l.lanes;
    }
    for (LineCost& l : out.lines) l.share = out.seconds > 0 ? l.seconds / out.seconds : 0.0;
    std::sort(out.lines.begin(), out.lines.end(), [](const LineCost& a, const LineCost& b) {
        return std::tie(b.seconds, b.lanes, a.file, a.line) < std::tie(a.seconds, a.lanes, b.file, b.line);
    });
    return out;
}

std::string format_profile(const LineProfile& p,
                           const std::function<std::string(const std::string& file, uint32_t line)>& source_line,
                           size_t max_lines) {
    std::string out = fmt::format("profile of shader '{}': {:.4f} s of CPU time in the VM over {} grids, {} instructions, "
                                  "{} instructions x lanes\n",
                                  p.shader, p.seconds, p.runs, p.instructions, p.lanes);
    std::vector<std::string> where(p.lines.size());
    size_t width = 4;
    const size_t shown = max_lines == 0 ? p.lines.size() : std::min(max_lines, p.lines.size());
    for (size_t i = 0; i < shown; ++i) {
        const LineCost& l = p.lines[i];
        where[i] = l.entry_exit ? "(VM entry and exit)" : l.file.empty() ? "(no source line)" : fmt::format("{}:{}", l.file, l.line);
        width = std::max(width, where[i].size());
    }
    out += fmt::format("  {:>6}  {:>9}  {:>10}  {:>14}  {:<{}}  {}\n", "share", "time (ms)", "instrs", "instrs x lanes",
                       "line", width, "builtins (their share of the line) | source");
    for (size_t i = 0; i < shown; ++i) {
        const LineCost& l = p.lines[i];
        std::string builtins;
        for (size_t k = 0; k < l.builtins.size() && k < 3; ++k) {
            const BuiltinCost& b = l.builtins[k];
            builtins += fmt::format("{}{} {:.0f}%", k ? ", " : "", b.name, l.seconds > 0 ? 100.0 * b.seconds / l.seconds : 0.0);
        }
        if (l.builtins.size() > 3) builtins += fmt::format(", +{}", l.builtins.size() - 3);
        std::string text;
        if (source_line && !l.file.empty()) {
            text = source_line(l.file, l.line);
            size_t b = text.find_first_not_of(" \t");
            text = b == std::string::npos ? std::string() : text.substr(b);
            while (!text.empty() && (text.back() == '\r' || text.back() == '\n' || text.back() == ' ')) text.pop_back();
            if (text.size() > 60) text = text.substr(0, 57) + "...";
        }
        std::string tail = builtins;
        if (!text.empty()) tail += (tail.empty() ? "| " : "  | ") + text;
        std::string row = fmt::format("  {:>5.1f}%  {:>9.3f}  {:>10}  {:>14}  {:<{}}  {}", 100.0 * l.share, 1e3 * l.seconds,
                                      l.instructions, l.lanes, where[i], width, tail);
        while (!row.empty() && row.back() == ' ') row.pop_back();
        out += row + "\n";
    }
    if (shown < p.lines.size()) {
        double rest = 0;
        for (size_t i = shown; i < p.lines.size(); ++i) rest += p.lines[i].share;
        out += fmt::format("  ... {} more lines ({:.1f}% of the time)\n", p.lines.size() - shown, 100.0 * rest);
    }
    return out;
}

}  // namespace mortar
