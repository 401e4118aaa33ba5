// The accuracy of the library's own transcendental functions (runtime/rsl_math.h): the largest
// error in ulps against long double (glibc's sinl, asinl, ...) over 4 million random floats per
// range, beside glibc's float functions (sinf, asinf, ...) over the same floats. Prints the table
// docs/architecture.md and the README quote.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "runtime/rsl_math.h"

namespace {

namespace rsl = mortar::rsl;

constexpr int kSamples = 4'000'000;

// |got - want| in units of the float spacing at |want| (the smallest denormal at zero).
double ulps(float got, long double want) {
    const float w = std::fabs(static_cast<float>(want));
    const float spacing = w == 0.0f ? std::nextafter(0.0f, 1.0f)
                                    : (w < FLT_MAX ? std::nextafter(w, INFINITY) - w : w - std::nextafter(w, 0.0f));
    return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / spacing);
}

// Where the arguments come from: uniform in [-range, range] (or [lo, hi]), or uniform over the bit
// patterns of the finite floats (every binade of either sign, "all floats").
struct Pick {
    double lo = 0, hi = 0;
    bool all_bits = false, positive = false;  // positive: the positive floats only
    float operator()(std::mt19937& rng) const {
        if (all_bits)
            for (;;) {
                const auto u = static_cast<uint32_t>(rng()) & (positive ? 0x7fffffffu : 0xffffffffu);
                float f;
                std::memcpy(&f, &u, sizeof f);
                if (std::isfinite(f) && (!positive || f > 0.0f)) return f;
            }
        return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(rng));
    }
    std::string name() const {
        if (all_bits) return positive ? "all positive floats" : "all floats";
        char buf[64];
        if (lo == -hi)
            std::snprintf(buf, sizeof buf, "|x| < %g", hi);
        else
            std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
        return buf;
    }
};

struct Row1 {
    const char* function;
    Pick pick;
    std::function<float(float)> ours, glibc;
    std::function<long double(long double)> exact;
};
struct Row2 {
    const char* function;
    Pick pick_x, pick_y;
    std::function<float(float, float)> ours, glibc;
    std::function<long double(long double, long double)> exact;
};

void print(const char* function, const std::string& range, double ours, double glibc) {
    std::printf("| %-8s | %-29s | %10.3f | %10.3f |\n", function, range.c_str(), ours, glibc);
}

}  // namespace

int main() {
    std::pair<double, double> pow_rows[2];
    const Pick unit{-1, 1}, all{0, 0, true};
    Pick positive = all;
    positive.positive = true;
    auto sym = [](double r) { return Pick{-r, r}; };
    const std::vector<Row1> rows1 = {
        {"sin", sym(3.14159265), [](float x) { return rsl::sin(x); }, [](float x) { return std::sin(x); }, [](long double x) { return sinl(x); }},
        {"sin", sym(1e5), [](float x) { return rsl::sin(x); }, [](float x) { return std::sin(x); }, [](long double x) { return sinl(x); }},
        {"sin", sym(1.6e6), [](float x) { return rsl::sin(x); }, [](float x) { return std::sin(x); }, [](long double x) { return sinl(x); }},
        {"sin", sym(1e7), [](float x) { return rsl::sin(x); }, [](float x) { return std::sin(x); }, [](long double x) { return sinl(x); }},
        {"cos", sym(3.14159265), [](float x) { return rsl::cos(x); }, [](float x) { return std::cos(x); }, [](long double x) { return cosl(x); }},
        {"cos", sym(1e5), [](float x) { return rsl::cos(x); }, [](float x) { return std::cos(x); }, [](long double x) { return cosl(x); }},
        {"cos", sym(1.6e6), [](float x) { return rsl::cos(x); }, [](float x) { return std::cos(x); }, [](long double x) { return cosl(x); }},
        {"cos", sym(1e7), [](float x) { return rsl::cos(x); }, [](float x) { return std::cos(x); }, [](long double x) { return cosl(x); }},
        {"tan", sym(3.14159265), [](float x) { return rsl::tan(x); }, [](float x) { return std::tan(x); }, [](long double x) { return tanl(x); }},
        {"tan", sym(1e5), [](float x) { return rsl::tan(x); }, [](float x) { return std::tan(x); }, [](long double x) { return tanl(x); }},
        {"exp", Pick{-103.9, 88.7}, [](float x) { return rsl::exp(x); }, [](float x) { return std::exp(x); }, [](long double x) { return expl(x); }},
        {"log", Pick{0, 10}, [](float x) { return rsl::log(x); }, [](float x) { return std::log(x); }, [](long double x) { return logl(x); }},
        {"log", positive, [](float x) { return rsl::log(x); }, [](float x) { return std::log(x); }, [](long double x) { return logl(x); }},
        {"asin", unit, [](float x) { return rsl::asin(x); }, [](float x) { return std::asin(x); }, [](long double x) { return asinl(x); }},
        {"acos", unit, [](float x) { return rsl::acos(x); }, [](float x) { return std::acos(x); }, [](long double x) { return acosl(x); }},
        {"atan", sym(4), [](float x) { return rsl::atan(x); }, [](float x) { return std::atan(x); }, [](long double x) { return atanl(x); }},
        {"atan", all, [](float x) { return rsl::atan(x); }, [](float x) { return std::atan(x); }, [](long double x) { return atanl(x); }},
    };
    const std::vector<Row2> rows2 = {
        {"atan2", unit, unit, [](float y, float x) { return rsl::atan(y, x); }, [](float y, float x) { return std::atan2(y, x); },
         [](long double y, long double x) { return atan2l(y, x); }},
        {"atan2", all, all, [](float y, float x) { return rsl::atan(y, x); }, [](float y, float x) { return std::atan2(y, x); },
         [](long double y, long double x) { return atan2l(y, x); }},
    };
    // pow: x in [0, 10] and y in [-30, 30] where the result is finite, and negative x with whole y.
    {
        double ours = 0, glibc = 0, nours = 0, nglibc = 0;
        std::mt19937 prng(2);
        std::uniform_real_distribution<double> base(0, 10), power(-30, 30);
        for (int i = 0; i < kSamples; ++i) {
            const float x = static_cast<float>(base(prng)), y = static_cast<float>(power(prng));
            const long double want = powl(x, y);
            if (want < FLT_MAX) {
                ours = std::max(ours, ulps(rsl::pow(x, y), want));
                glibc = std::max(glibc, ulps(std::pow(x, y), want));
            }
            const float nx = -x, ny = std::round(y);
            const long double nwant = powl(nx, ny);
            if (std::fabs(nwant) < FLT_MAX) {
                nours = std::max(nours, ulps(rsl::pow(nx, ny), nwant));
                nglibc = std::max(nglibc, ulps(std::pow(nx, ny), nwant));
            }
        }
        pow_rows[0] = {ours, glibc};
        pow_rows[1] = {nours, nglibc};
    }
    std::printf("Largest error in ulps against long double, %d random floats per row\n\n", kSamples);
    std::printf("| %-8s | %-29s | %10s | %10s |\n", "function", "arguments", "ours", "glibc");
    std::printf("|----------|-------------------------------|------------|------------|\n");
    std::mt19937 rng(1);
    for (const Row1& r : rows1) {
        double ours = 0, glibc = 0;
        for (int i = 0; i < kSamples; ++i) {
            const float x = r.pick(rng);
            const long double want = r.exact(x);
            ours = std::max(ours, ulps(r.ours(x), want));
            glibc = std::max(glibc, ulps(r.glibc(x), want));
        }
        print(r.function, r.pick.name(), ours, glibc);
    }
    for (const Row2& r : rows2) {
        double ours = 0, glibc = 0;
        for (int i = 0; i < kSamples; ++i) {
            const float y = r.pick_y(rng), x = r.pick_x(rng);
            const long double want = r.exact(y, x);
            ours = std::max(ours, ulps(r.ours(y, x), want));
            glibc = std::max(glibc, ulps(r.glibc(y, x), want));
        }
        print(r.function, r.pick_y.name() + " (y and x)", ours, glibc);
    }
    print("pow", "x in [0, 10], y in [-30, 30]", pow_rows[0].first, pow_rows[0].second);
    print("pow", "x in [-10, 0], whole y", pow_rows[1].first, pow_rows[1].second);
    return 0;
}
