// Small helpers the benchmark programs share for their command lines.
#pragma once

#include <string>
#include <vector>

namespace mortar::bench {

/// The non-empty fields of a comma-separated list: "a,,b" gives {"a", "b"}.
inline std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    size_t at = 0;
    while (at <= s.size()) {
        size_t comma = s.find(',', at);
        if (comma == std::string::npos) comma = s.size();
        if (comma > at) out.push_back(s.substr(at, comma - at));
        at = comma + 1;
    }
    return out;
}

}  // namespace mortar::bench
