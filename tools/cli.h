// Command-line parsing shared by the tools (CLI11, header-only): usage errors exit with 2, and an
// unknown option is named even when the required input is missing too (CLI11 alone would report
// only "file is required" for `slc --bogus`).
#pragma once

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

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

}  // namespace mortar::tools
