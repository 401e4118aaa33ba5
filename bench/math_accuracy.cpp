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
    bool all_bits = false;
    float operator()(std::mt19937& rng) const {
        if (all_bits)
            for (;;) {
                const auto u = static_cast<uint32_t>(rng());
                float f;
                std::memcpy(&f, &u, sizeof f);
                if (std::isfinite(f)) return f;
            }
        return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(rng));
    }
    std::string name() const {
        if (all_bits) return "all floats";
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
    std::printf("| %-8s | %-22s | %10.3f | %10.3f |\n", function, range.c_str(), ours, glibc);
}

}  // namespace

int main() {
    const Pick unit{-1, 1}, all{0, 0, true};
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
    std::printf("Largest error in ulps against long double, %d random floats per row\n\n", kSamples);
    std::printf("| %-8s | %-22s | %10s | %10s |\n", "function", "arguments", "ours", "glibc");
    std::printf("|----------|------------------------|------------|------------|\n");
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
    return 0;
}
