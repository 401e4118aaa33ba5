// Command-line parsing shared by the tools (CLI11, header-only): usage errors exit with 2, and an
// unknown option is named even when the required input is missing too (CLI11 alone would report
// only "file is required" for `slc --bogus`).
#pragma once

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "runtime/simd.h"

namespace mortar::tools {

/// Parses argv. Returns -1 to go on, or the exit status to end with: 0 after --help or --version,
/// 2 for a usage error (said on stderr). `input` is the positional input the tool requires
/// (added without ->required()), checked after the unknown arguments.
inline int parse_command_line(CLI::App& app, int argc, char** argv, const CLI::Option* input) {
    app.allow_extras();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    std::string extra;
    for (const std::string& a : app.remaining()) extra += (extra.empty() ? "" : " ") + a;
    std::string what = !extra.empty() ? "The following argument was not expected: " + extra
                     : input && input->count() == 0 ? input->get_name() + " is required"
                                                   : std::string();
    if (what.empty()) return -1;
    std::fprintf(stderr, "%s\nRun with --help for more information.\n", what.c_str());
    return 2;
}

/// Adds --simd: the instruction set of the SIMD kernels (the environment variable MORTAR_SIMD when
/// the option is not given; the best the machine has when neither is).
inline void add_simd_option(CLI::App& app, std::string& target) {
    app.add_option("--simd", target,
                   "the SIMD kernels' instruction set: scalar, sse4, avx2, avx512 or best (the default, or "
                   "MORTAR_SIMD); every one gives the same bits")
        ->check(CLI::IsMember({"scalar", "sse4", "avx2", "avx512", "best"}));
}

/// Puts --simd (or MORTAR_SIMD) into effect. Returns -1 to go on, or 2 after saying on stderr
/// that the machine cannot run the target asked for.
inline int apply_simd_option(const std::string& target) {
    std::string error;
    bool ok = target.empty() ? simd::use_target_from_environment(error) : simd::use_target(target, error);
    if (ok) return -1;
    std::fprintf(stderr, "error: %s\n", error.c_str());
    return 2;
}

}  // namespace mortar::tools
