// The accuracy of the library's own sin and cos (runtime/rsl_math.h): the largest error in ulps
// against long double sinl/cosl over uniform random floats in growing ranges, beside glibc's
// sinf/cosf. Prints the table docs/architecture.md quotes.
#include <cmath>
#include <cstdio>
#include <random>

#include "runtime/rsl_math.h"

namespace {

// |got - want| in units of the float spacing at want (the smallest denormal near zero).
double ulps(float got, long double want) {
    const float w = std::fabs(static_cast<float>(want));
    const float spacing = w < 1e-30f ? std::nextafter(0.0f, 1.0f) : std::nextafter(w, INFINITY) - w;
    return static_cast<double>(std::fabs(static_cast<long double>(got) - want) / spacing);
}

}  // namespace

int main() {
    std::mt19937 rng(1);
    std::printf("%-18s %10s %10s %12s %12s\n", "range", "sin", "cos", "libm sinf", "libm cosf");
    for (double range : {3.14159265, 100.0, 1e5, 1.6e6, 1e7}) {
        std::uniform_real_distribution<double> pick(-range, range);
        double s = 0, c = 0, ls = 0, lc = 0;
        for (int i = 0; i < 4'000'000; ++i) {
            const float x = static_cast<float>(pick(rng));
            const long double xs = sinl(x), xc = cosl(x);
            s = std::max(s, ulps(mortar::rsl::sin(x), xs));
            c = std::max(c, ulps(mortar::rsl::cos(x), xc));
            ls = std::max(ls, ulps(std::sin(x), xs));
            lc = std::max(lc, ulps(std::cos(x), xc));
        }
        std::printf("|x| < %-12g %10.3f %10.3f %12.3f %12.3f\n", range, s, c, ls, lc);
    }
    return 0;
}
