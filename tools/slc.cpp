// slc: the shader compiler's command line.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "compiler/frontend.h"
#include "tools/cli.h"
#include "tools/tool_util.h"

int main(int argc, char** argv) {
    CLI::App app{"slc: compile a RenderMan shading language (.sl) shader to bytecode (.slo).\n"
                 "Exit status: 0 success, 1 errors in the shader or its output, 2 a usage error."};
    app.set_version_flag("--version", std::string("slc (Mortar) ") + mortar::tools::kVersion);
    std::string input;
    std::vector<std::string> includes, defines;
    std::string output;
    bool check_only = false, assembly = false, no_opt = false, bandlimit = false;
    CLI::Option* file = app.add_option("file", input, "the shader source (.sl)");
    app.add_option("-I", includes, "add DIR to the #include search path (after the shader's folder)")
        ->type_name("DIR")->allow_extra_args(false);
    app.add_option("-D", defines, "define macro NAME, as VALUE or 1")->type_name("NAME[=VALUE]")->allow_extra_args(false);
    app.add_flag("--check", check_only, "check the shader and stop (no code is generated)");
    app.add_option("-o", output, "write the compiled shader to FILE (default: NAME.slo in the current folder, "
                                 "NAME being the shader's name)")->type_name("FILE");
    app.add_flag("-S", assembly, "print the bytecode as assembly, each instruction under its source line");
    app.add_flag("--no-optimize", no_opt, "no constant folding or dead-code removal");
    app.add_flag("--bandlimit", bandlimit, "compile the shader's smoothed version: each nonlinear operation averaged "
                                           "over the footprint's gaussian (-S lists what the pass did)");
    if (int status = mortar::tools::parse_command_line(app, argc, argv, file); status >= 0) return status;

    mortar::PreprocessOptions pp;
    pp.include_dirs = includes;
    for (const auto& d : defines) {
        auto eq = d.find('=');
        pp.defines.emplace_back(d.substr(0, eq), eq == std::string::npos ? "1" : d.substr(eq + 1));
    }
    mortar::FrontEnd fe;
    bool ok = fe.run_file(input, pp);
    mortar::bc::Program prog;
    if (ok && !check_only) ok = fe.generate(prog, !no_opt, bandlimit);
    std::string report = fe.report();
    if (!report.empty()) std::fputs(report.c_str(), stderr);
    if (!ok) return 1;
    if (check_only) return 0;
    if (assembly) {
        std::string text = mortar::bc::disassemble(prog, [&](const std::string& file, uint32_t line) {
            for (uint32_t f = 1; f < fe.sources.file_count(); ++f)
                if (fe.sources.file(f).path == file) return std::string(fe.sources.line_text(f, line));
            return std::string();
        });
        if (bandlimit) {
            std::string notes = "; --bandlimit:\n";
            for (const auto& n : fe.bandlimit_notes) notes += "; " + n + "\n";
            if (fe.bandlimit_notes.empty()) notes += "; nothing to smoothe (no nonlinear operation on a varying value)\n";
            text = notes + text;
        }
        std::fputs(text.c_str(), stdout);
        if (output.empty()) return 0;
    }
    if (output.empty()) output = prog.str(prog.name) + ".slo";
    std::string error;
    if (!mortar::tools::write_file_atomically(output, mortar::bc::serialize(prog), error)) {
        std::fputs(fmt::format("error: {}: {}\n", output, error).c_str(), stderr);
        return 1;
    }
    return 0;
}
