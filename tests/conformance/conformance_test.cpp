// The conformance suite's driver: each folder of tests/conformance/ is one test (format: README.md there).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "compiler/frontend.h"
#include "runtime/grid.h"
#include "runtime/vm.h"

namespace {

namespace fs = std::filesystem;

const fs::path kSuiteDir = fs::path(MORTAR_SOURCE_DIR) / "tests" / "conformance";

// --- expected values: numbers written as small arithmetic expressions ------------------------------

// Evaluates `2*0.25`, `sqrt(2)/2`, `pow(2,-3)`, `-pi/4`: numbers, pi and e, + - * / with the usual
// precedence, unary minus, parentheses and a few functions of the C library.
class Arithmetic {
public:
    explicit Arithmetic(std::string_view text) : m_text(text) {}

    std::optional<double> evaluate() {
        double v = sum();
        skip_space();
        if (m_failed || m_pos != m_text.size()) return std::nullopt;
        return v;
    }

private:
    void skip_space() {
        while (m_pos < m_text.size() && std::isspace(static_cast<unsigned char>(m_text[m_pos]))) ++m_pos;
    }
    bool take(char c) {
        skip_space();
        if (m_pos < m_text.size() && m_text[m_pos] == c) {
            ++m_pos;
            return true;
        }
        return false;
    }
    double sum() {
        double v = product();
        for (;;) {
            if (take('+')) v += product();
            else if (take('-')) v -= product();
            else return v;
        }
    }
    double product() {
        double v = unary();
        for (;;) {
            if (take('*')) v *= unary();
            else if (take('/')) v /= unary();
            else return v;
        }
    }
    double unary() {
        if (take('-')) return -unary();
        if (take('+')) return unary();
        return primary();
    }
    double primary() {
        skip_space();
        if (take('(')) {
            double v = sum();
            if (!take(')')) m_failed = true;
            return v;
        }
        if (m_pos < m_text.size() && std::isalpha(static_cast<unsigned char>(m_text[m_pos]))) {
            size_t start = m_pos;
            while (m_pos < m_text.size() && std::isalnum(static_cast<unsigned char>(m_text[m_pos]))) ++m_pos;
            std::string name(m_text.substr(start, m_pos - start));
            if (name == "pi") return 3.14159265358979323846;
            if (name == "e") return 2.71828182845904523536;
            std::vector<double> args;
            if (!take('(')) {
                m_failed = true;
                return 0;
            }
            do args.push_back(sum());
            while (take(','));
            if (!take(')')) m_failed = true;
            return call(name, args);
        }
        const char* begin = m_text.data() + m_pos;
        char* end = nullptr;
        double v = std::strtod(begin, &end);
        if (end == begin) m_failed = true;
        m_pos += static_cast<size_t>(end - begin);
        return v;
    }
    double call(const std::string& name, const std::vector<double>& a) {
        using F1 = double (*)(double);
        static const std::map<std::string, F1> one = {
            {"sqrt", [](double x) { return std::sqrt(x); }}, {"sin", [](double x) { return std::sin(x); }},
            {"cos", [](double x) { return std::cos(x); }},   {"tan", [](double x) { return std::tan(x); }},
            {"asin", [](double x) { return std::asin(x); }}, {"acos", [](double x) { return std::acos(x); }},
            {"atan", [](double x) { return std::atan(x); }}, {"exp", [](double x) { return std::exp(x); }},
            {"log", [](double x) { return std::log(x); }},   {"abs", [](double x) { return std::fabs(x); }},
        };
        if (a.size() == 1) {
            auto it = one.find(name);
            if (it != one.end()) return it->second(a[0]);
        }
        if (a.size() == 2 && name == "pow") return std::pow(a[0], a[1]);
        if (a.size() == 2 && name == "atan2") return std::atan2(a[0], a[1]);
        m_failed = true;
        return 0;
    }

    std::string_view m_text;
    size_t m_pos = 0;
    bool m_failed = false;
};

// --- the expected file -------------------------------------------------------------------------------

struct PointExpect {
    std::string name;
    int i = -1, j = -1;  // -1: every point
    std::vector<double> values;
    double tolerance = -1;  // -1: the case's tolerance
    int line = 0;
};

struct RangeExpect {
    std::string name;
    double lo = 0, hi = 0;
    int line = 0;
};

struct DiagExpect {
    int line = 0, column = 0;
    std::string text;
};

struct Case {
    std::string name;
    fs::path dir;
    int width = 1, height = 1;
    double tolerance = 1e-5;
    bool whole_tile_only = false;
    std::vector<std::pair<std::string, std::vector<float>>> params;
    std::vector<std::pair<std::string, std::string>> string_params;
    std::vector<std::pair<std::string, std::array<float, 16>>> spaces;
    std::vector<std::string> lights;
    std::vector<PointExpect> points;
    std::vector<RangeExpect> ranges;
    bool check_output = false;
    std::vector<std::string> output;
    std::vector<DiagExpect> errors;
};

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::string line;
    std::istringstream in(text);
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        lines.push_back(line);
    }
    return lines;
}

std::vector<std::string> words_of(std::string_view s) {
    std::vector<std::string> words;
    std::istringstream in{std::string(s)};
    for (std::string w; in >> w;) words.push_back(w);
    return words;
}

// Parses `expected`; on a malformed line returns false with a message naming it.
bool parse_expected(Case& c, std::string& error) {
    const std::vector<std::string> lines = split_lines(read_text(c.dir / "expected"));
    auto number = [&](const std::string& w, int line, double& out) {
        std::optional<double> v = Arithmetic(w).evaluate();
        if (!v) {
            error = fmt::format("expected:{}: '{}' is not a number or an expression", line, w);
            return false;
        }
        out = *v;
        return true;
    };
    auto numbers = [&](const std::vector<std::string>& w, size_t from, int line, std::vector<double>& out) {
        for (size_t k = from; k < w.size(); ++k) {
            double v = 0;
            if (!number(w[k], line, v)) return false;
            out.push_back(v);
        }
        return true;
    };
    for (size_t n = 0; n < lines.size(); ++n) {
        const int line = static_cast<int>(n + 1);
        const std::string& text = lines[n];
        if (text.rfind("out:", 0) == 0) {
            c.check_output = true;
            std::string rest = text.substr(4);
            if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
            c.output.push_back(rest);
            continue;
        }
        std::vector<std::string> w = words_of(text);
        if (w.empty() || w[0][0] == '#') continue;
        const std::string& key = w[0];
        auto bad = [&](const char* what) {
            error = fmt::format("expected:{}: {}: {}", line, what, text);
            return false;
        };
        if (key == "grid") {
            if (w.size() != 3) return bad("'grid W H'");
            c.width = std::atoi(w[1].c_str());
            c.height = std::atoi(w[2].c_str());
            if (c.width < 1 || c.height < 1 || c.width * c.height > mortar::kGridSize) return bad("grid size");
        } else if (key == "tolerance") {
            if (w.size() != 2 || !number(w[1], line, c.tolerance)) return bad("'tolerance T'");
        } else if (key == "whole-tile") {
            c.whole_tile_only = true;
        } else if (key == "param") {
            if (w.size() < 3) return bad("'param NAME VALUE...'");
            size_t q = text.find('"');
            if (q != std::string::npos) {
                size_t q2 = text.rfind('"');
                if (q2 == q) return bad("unterminated string");
                c.string_params.emplace_back(w[1], text.substr(q + 1, q2 - q - 1));
            } else {
                std::vector<double> v;
                if (!numbers(w, 2, line, v)) return false;
                c.params.emplace_back(w[1], std::vector<float>(v.begin(), v.end()));
            }
        } else if (key == "space") {
            if (w.size() < 3) return bad("'space NAME ...'");
            std::array<float, 16> m{};
            for (int k = 0; k < 16; ++k) m[static_cast<size_t>(k)] = k % 5 == 0 ? 1.0f : 0.0f;
            std::vector<double> v;
            if (w[2] == "translate" || w[2] == "scale") {
                if (!numbers(w, 3, line, v) || v.size() != 3) return bad("three numbers");
                for (size_t k = 0; k < 3; ++k) {
                    if (w[2] == "translate") m[12 + k] = static_cast<float>(v[k]);
                    else m[k * 5] = static_cast<float>(v[k]);
                }
            } else {
                if (!numbers(w, 2, line, v) || v.size() != 16) return bad("sixteen numbers");
                for (size_t k = 0; k < 16; ++k) m[k] = static_cast<float>(v[k]);
            }
            c.spaces.emplace_back(w[1], m);
        } else if (key == "light") {
            if (w.size() != 2) return bad("'light FILE.sl'");
            c.lights.push_back(w[1]);
        } else if (key == "at") {
            // at NAME I J [tol T]: V...   or   at NAME * [tol T]: V...
            size_t colon = text.find(':');
            if (colon == std::string::npos) return bad("missing ':'");
            std::vector<std::string> head = words_of(std::string_view(text).substr(0, colon));
            PointExpect p;
            p.line = line;
            if (head.size() < 3) return bad("'at NAME I J: values'");
            p.name = head[1];
            size_t k = 2;
            if (head[2] == "*") {
                k = 3;
            } else {
                if (head.size() < 4) return bad("'at NAME I J: values'");
                p.i = std::atoi(head[2].c_str());
                p.j = std::atoi(head[3].c_str());
                k = 4;
            }
            if (k + 1 < head.size() && head[k] == "tol") {
                if (!number(head[k + 1], line, p.tolerance)) return false;
                k += 2;
            }
            if (k != head.size()) return bad("unexpected words before ':'");
            if (!numbers(words_of(std::string_view(text).substr(colon + 1)), 0, line, p.values)) return false;
            if (p.values.empty()) return bad("no values");
            c.points.push_back(std::move(p));
        } else if (key == "range") {
            RangeExpect r;
            r.line = line;
            if (w.size() != 4) return bad("'range NAME LO HI'");
            r.name = w[1];
            if (!number(w[2], line, r.lo) || !number(w[3], line, r.hi)) return false;
            c.ranges.push_back(r);
        } else if (key == "no-output") {
            c.check_output = true;
        } else if (key == "error") {
            // error LINE:COL message text
            DiagExpect d;
            if (w.size() < 3 || std::sscanf(w[1].c_str(), "%d:%d", &d.line, &d.column) != 2) return bad("'error LINE:COL TEXT'");
            size_t at = text.find(w[1]) + w[1].size();
            d.text = text.substr(text.find_first_not_of(' ', at));
            c.errors.push_back(d);
        } else {
            return bad("unknown directive");
        }
    }
    if (c.points.empty() && c.ranges.empty() && !c.check_output && c.errors.empty()) {
        error = "expected: the file checks nothing";
        return false;
    }
    return true;
}

// KNOWN_FAILURES: `folder  what the spec says and what Mortar does`, one a line.
std::map<std::string, std::string> known_failures() {
    std::map<std::string, std::string> known;
    for (const std::string& line : split_lines(read_text(kSuiteDir / "KNOWN_FAILURES"))) {
        std::vector<std::string> w = words_of(line);
        if (w.empty() || w[0][0] == '#') continue;
        size_t at = line.find(w[0]) + w[0].size();
        size_t rest = line.find_first_not_of(" \t", at);
        known[w[0]] = rest == std::string::npos ? std::string("(no reason given)") : line.substr(rest);
    }
    return known;
}

std::vector<std::string> discover_cases() {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(kSuiteDir, ec))
        if (entry.is_directory() && fs::exists(entry.path() / "shader.sl")) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// --- lights and named spaces for the grid runner -----------------------------------------------------

// Named spaces from the expected file, and light shaders run at the grid's points the way a renderer
// runs them: Ps (and P) the surface point, their L reversed to point from the surface to the light.
class CaseServices : public mortar::ShadingServices {
public:
    explicit CaseServices(const Case& c) : m_case(c) {}

    bool add_light(const mortar::bc::Program& program, std::string& error) {
        auto vm = mortar::Vm::create(program, error, this);
        if (!vm) return false;
        m_vms.push_back(std::move(vm));
        return true;
    }

    bool space_to_current(std::string_view from, float out[16]) override {
        for (const auto& [name, m] : m_case.spaces)
            if (name == from) {
                std::copy(m.begin(), m.end(), out);
                return true;
            }
        return mortar::grid_space_to_current(from, m_case.width, m_case.height, out);
    }

    const std::vector<mortar::LightValues>& lights() override {
        constexpr int N = mortar::kGridSize;
        m_values.clear();
        m_toward.assign(m_vms.size(), std::vector<float>(3 * N, 0.0f));
        m_cl.assign(m_vms.size(), std::vector<float>(3 * N, 0.0f));
        const int w = m_case.width, h = m_case.height;
        const float du = w > 1 ? 1.0f / static_cast<float>(w - 1) : 1.0f;
        const float dv = h > 1 ? 1.0f / static_cast<float>(h - 1) : 1.0f;
        for (size_t k = 0; k < m_vms.size(); ++k) {
            mortar::Vm& vm = *m_vms[k];
            auto fill = [&](const char* name, auto at) {
                float* g = vm.global(name);
                if (!g) return;
                const bool varying = vm.global_is_varying(name);
                int comps = 1;
                for (const auto& gl : vm.program().globals)
                    if (vm.program().str(gl.name) == name) comps = mortar::bc::components(vm.program().regs[gl.reg].kind);
                for (int lane = 0; lane < (varying ? w * h : 1); ++lane) {
                    float uu = w > 1 ? static_cast<float>(lane % w) / static_cast<float>(w - 1) : 0.0f;
                    float vv = h > 1 ? static_cast<float>(lane / w) / static_cast<float>(h - 1) : 0.0f;
                    std::array<float, 3> x = at(uu, vv);
                    for (int cc = 0; cc < comps; ++cc) g[varying ? lane + cc * N : cc] = x[static_cast<size_t>(cc)];
                }
            };
            using A = std::array<float, 3>;
            fill("Ps", [](float uu, float vv) { return A{uu, vv, 0}; });
            fill("P", [](float uu, float vv) { return A{uu, vv, 0}; });
            fill("N", [](float, float) { return A{0, 0, -1}; });
            fill("Ng", [](float, float) { return A{0, 0, -1}; });
            fill("u", [](float uu, float) { return A{uu, 0, 0}; });
            fill("v", [](float, float vv) { return A{vv, 0, 0}; });
            fill("s", [](float uu, float) { return A{uu, 0, 0}; });
            fill("t", [](float, float vv) { return A{vv, 0, 0}; });
            fill("du", [&](float, float) { return A{du, 0, 0}; });
            fill("dv", [&](float, float) { return A{dv, 0, 0}; });
            fill("dPdu", [](float, float) { return A{1, 0, 0}; });
            fill("dPdv", [](float, float) { return A{0, 1, 0}; });
            fill("E", [](float, float) { return A{0, 0, -1}; });
            fill("L", [](float, float) { return A{0, 0, 0}; });
            fill("Cl", [](float, float) { return A{0, 0, 0}; });
            fill("Ol", [](float, float) { return A{0, 0, 0}; });
            fill("ncomps", [](float, float) { return A{3, 0, 0}; });
            std::string err;
            if (!vm.run(w, h, err)) {
                if (m_error.empty()) m_error = "light " + std::to_string(k) + ": " + err;
                continue;
            }
            const float* L = vm.global("L");
            const float* Cl = vm.global("Cl");
            bool L_varying = vm.global_is_varying("L"), Cl_varying = vm.global_is_varying("Cl");
            for (int cc = 0; cc < 3; ++cc)
                for (int lane = 0; lane < w * h; ++lane) {
                    if (L) m_toward[k][static_cast<size_t>(cc * N + lane)] = -L[L_varying ? cc * N + lane : cc];
                    if (Cl) m_cl[k][static_cast<size_t>(cc * N + lane)] = Cl[Cl_varying ? cc * N + lane : cc];
                }
            const std::string* category = vm.param_string("__category");
            m_values.push_back(mortar::LightValues{m_toward[k].data(), m_cl[k].data(),
                                                   category ? std::string_view(*category) : std::string_view(), &vm});
        }
        return m_values;
    }

    const std::string& error() const { return m_error; }

private:
    const Case& m_case;
    std::vector<std::unique_ptr<mortar::Vm>> m_vms;
    std::vector<std::vector<float>> m_toward, m_cl;
    std::vector<mortar::LightValues> m_values;
    std::string m_error;
};

// --- comparing ---------------------------------------------------------------------------------------

bool close(double got, double want, double tolerance) {
    return std::fabs(got - want) <= tolerance * std::max(1.0, std::fabs(want));
}

// A printed line as words: numbers wherever they stand (`x=1.5` is `x=` and 1.5), and the runs of
// other characters between them; whitespace, commas, parentheses and brackets only separate.
struct Word {
    std::string text;
    std::optional<double> number;
};

std::vector<Word> printed_words(const std::string& line) {
    std::vector<Word> words;
    auto separator = [](char ch) {
        return std::isspace(static_cast<unsigned char>(ch)) || ch == ',' || ch == '(' || ch == ')' || ch == '[' || ch == ']';
    };
    size_t k = 0;
    while (k < line.size()) {
        if (separator(line[k])) {
            ++k;
            continue;
        }
        const char* begin = line.c_str() + k;
        char* end = nullptr;
        bool starts_number = std::isdigit(static_cast<unsigned char>(line[k])) ||
                             ((line[k] == '-' || line[k] == '+' || line[k] == '.') && k + 1 < line.size() &&
                              (std::isdigit(static_cast<unsigned char>(line[k + 1])) || line[k + 1] == '.'));
        if (starts_number) {
            double v = std::strtod(begin, &end);
            if (end != begin) {
                words.push_back(Word{std::string(begin, static_cast<size_t>(end - begin)), v});
                k += static_cast<size_t>(end - begin);
                continue;
            }
        }
        std::string text;
        while (k < line.size() && !separator(line[k])) {
            bool digit_next = std::isdigit(static_cast<unsigned char>(line[k]));
            if (digit_next || ((line[k] == '-' || line[k] == '+') && k + 1 < line.size() &&
                               std::isdigit(static_cast<unsigned char>(line[k + 1])) && !text.empty()))
                break;
            text += line[k++];
        }
        if (text.empty()) text += line[k++];
        words.push_back(Word{text, std::nullopt});
    }
    return words;
}

bool same_line(const std::string& got, const std::string& want, double tolerance) {
    std::vector<Word> g = printed_words(got), w = printed_words(want);
    if (g.size() != w.size()) return false;
    for (size_t k = 0; k < g.size(); ++k) {
        if (g[k].number && w[k].number) {
            if (!close(*g[k].number, *w[k].number, tolerance)) return false;
        } else if (g[k].text != w[k].text) {
            return false;
        }
    }
    return true;
}

std::string quoted_block(const std::vector<std::string>& lines) {
    std::string s;
    for (const std::string& l : lines) s += "    | " + l + "\n";
    return s.empty() ? "    (nothing)\n" : s;
}

// Checks one run's results against the case; returns the mismatches, one per line.
std::string compare(const Case& c, const mortar::GridResult& r, const std::vector<std::string>& names) {
    std::string out;
    auto values_of = [&](const std::string& name) -> const std::vector<float>& {
        size_t k = static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
        return r.values[k].second;
    };
    const size_t points = static_cast<size_t>(c.width * c.height);
    for (const PointExpect& p : c.points) {
        const std::vector<float>& v = values_of(p.name);
        const size_t comps = v.size() / points;
        const double tol = p.tolerance >= 0 ? p.tolerance : c.tolerance;
        if (p.i >= c.width || p.j >= c.height) {
            out += fmt::format("  expected:{}: point ({}, {}) is outside the {}x{} grid\n", p.line, p.i, p.j, c.width, c.height);
            continue;
        }
        if (p.values.size() != comps && !(p.values.size() == 1 && comps > 1)) {
            out += fmt::format("  expected:{}: '{}' has {} components, the line gives {}\n", p.line, p.name, comps,
                               p.values.size());
            continue;
        }
        for (int j = 0; j < c.height; ++j)
            for (int i = 0; i < c.width; ++i) {
                if (p.i >= 0 && (p.i != i || p.j != j)) continue;
                const size_t pt = static_cast<size_t>(j * c.width + i);
                std::string want, got;
                bool ok = true;
                for (size_t k = 0; k < comps; ++k) {
                    double w = p.values.size() == 1 ? p.values[0] : p.values[k];
                    float g = v[pt * comps + k];
                    ok = ok && close(g, w, tol);
                    want += fmt::format(" {:.7g}", w);
                    got += fmt::format(" {:.7g}", g);
                }
                if (!ok)
                    out += fmt::format("  expected:{}: {} at point ({}, {}): expected{}, got{}\n", p.line, p.name, i, j, want,
                                       got);
            }
    }
    for (const RangeExpect& rg : c.ranges) {
        const std::vector<float>& v = values_of(rg.name);
        const size_t comps = v.size() / points;
        for (size_t k = 0; k < v.size(); ++k)
            if (!(v[k] >= rg.lo && v[k] <= rg.hi)) {
                out += fmt::format("  expected:{}: {} at point ({}, {}) component {}: expected in [{}, {}], got {:.7g}\n",
                                   rg.line, rg.name, (k / comps) % static_cast<size_t>(c.width),
                                   (k / comps) / static_cast<size_t>(c.width), k % comps, rg.lo, rg.hi, v[k]);
                break;
            }
    }
    if (c.check_output) {
        std::vector<std::string> got = split_lines(r.output);
        bool ok = got.size() == c.output.size();
        for (size_t k = 0; ok && k < got.size(); ++k) ok = same_line(got[k], c.output[k], c.tolerance);
        if (!ok) out += "  printed output differs; expected:\n" + quoted_block(c.output) + "  got:\n" + quoted_block(got);
    }
    return out;
}

// Runs a case; returns an empty string when it passes, else what went wrong.
std::string run_case(const std::string& name) {
    Case c;
    c.name = name;
    c.dir = kSuiteDir / name;
    std::string error;
    if (!parse_expected(c, error)) return error;

    const fs::path shader = c.dir / "shader.sl";
    mortar::FrontEnd fe;
    mortar::bc::Program prog;
    const bool compiled = fe.run_file(shader.string(), {}) && fe.generate(prog);

    if (!c.errors.empty()) {
        if (compiled) return "the shader compiled, but it must be rejected with:\n" +
                             fmt::format("  {}:{}: {}\n", c.errors[0].line, c.errors[0].column, c.errors[0].text);
        std::string out;
        for (const DiagExpect& d : c.errors) {
            bool found = false;
            for (const mortar::Diagnostic& got : fe.diags.all()) {
                if (got.severity != mortar::Severity::Error) continue;
                mortar::SourceLoc at = fe.sources.user_loc(got.loc);
                if (static_cast<int>(at.line) == d.line && static_cast<int>(at.column) == d.column &&
                    got.message.find(d.text) != std::string::npos)
                    found = true;
            }
            if (!found) out += fmt::format("  expected an error at {}:{} containing '{}'\n", d.line, d.column, d.text);
        }
        if (!out.empty()) out += "  got:\n" + fe.report();
        return out;
    }
    if (!compiled) return "the shader does not compile:\n" + fe.report();

    CaseServices services(c);
    for (const std::string& file : c.lights) {
        mortar::FrontEnd lfe;
        mortar::bc::Program lprog;
        if (!lfe.run_file((c.dir / file).string(), {}) || !lfe.generate(lprog))
            return "light " + file + " does not compile:\n" + lfe.report();
        if (!services.add_light(lprog, error)) return "light " + file + ": " + error;
    }

    std::vector<std::string> names;
    for (const PointExpect& p : c.points)
        if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
    for (const RangeExpect& r : c.ranges)
        if (std::find(names.begin(), names.end(), r.name) == names.end()) names.push_back(r.name);

    mortar::GridOptions opt;
    opt.width = c.width;
    opt.height = c.height;
    opt.params = c.params;
    opt.string_params = c.string_params;
    opt.capture = names;
    // The whole grid as one VM run, then (unless the case needs neighbours or lights) one point per
    // run: the batched VM must give each point the same result either way.
    std::vector<std::pair<int, int>> tilings = {{c.width, c.height}};
    if (!c.whole_tile_only && c.lights.empty() && c.width * c.height > 1) tilings.push_back({1, 1});
    std::string out;
    for (const auto& [tw, th] : tilings) {
        opt.tile_width = tw;
        opt.tile_height = th;
        mortar::GridResult r;
        if (!mortar::run_grid(prog, opt, r, error, &services))
            return fmt::format("the shader does not run ({}x{} points per run): {}", tw, th, error);
        if (!services.error().empty()) return "a light does not run: " + services.error();
        std::string diff = compare(c, r, names);
        if (!diff.empty()) out += fmt::format("with {}x{} points per run:\n{}", tw, th, diff);
    }
    return out;
}

// --- the tests ---------------------------------------------------------------------------------------

class Conformance : public testing::TestWithParam<std::string> {};

TEST_P(Conformance, Case) {
    const std::string& name = GetParam();
    const std::map<std::string, std::string> known = known_failures();
    const std::string failure = run_case(name);
    auto it = known.find(name);
    if (it != known.end()) {
        // A listed case that passes now is a stale entry: the list must stay honest.
        if (failure.empty())
            FAIL() << "conformance case " << name << " passes now; remove it from tests/conformance/KNOWN_FAILURES";
        GTEST_SKIP() << "known failure: " << it->second << "\n" << failure;
    }
    EXPECT_TRUE(failure.empty()) << "conformance case " << name << " (tests/conformance/" << name
                                 << "/shader.sl)\n" << failure;
}

INSTANTIATE_TEST_SUITE_P(Spec, Conformance, testing::ValuesIn(discover_cases()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(ConformanceSuite, FoldersAreWellFormed) {
    const std::vector<std::string> names = discover_cases();
    EXPECT_GE(names.size(), 150u) << "cases found under " << kSuiteDir;
    for (const std::string& name : names) {
        EXPECT_TRUE(std::all_of(name.begin(), name.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }))
            << "folder names are test names: letters, digits and '_' only: " << name;
        EXPECT_TRUE(fs::exists(kSuiteDir / name / "expected")) << name << " has no 'expected' file";
        const std::string text = read_text(kSuiteDir / name / "shader.sl");
        EXPECT_TRUE(text.rfind("//", 0) == 0 || text.rfind("/*", 0) == 0)
            << name << "/shader.sl must open with a comment naming what it checks and the spec rule";
    }
    for (const auto& [name, reason] : known_failures())
        EXPECT_TRUE(std::find(names.begin(), names.end(), name) != names.end())
            << "KNOWN_FAILURES lists '" << name << "', which is not a case folder";
}

}  // namespace
