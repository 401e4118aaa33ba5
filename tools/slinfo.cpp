// slinfo: what a compiled (or source) shader is and which parameters it takes, one per line.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "runtime/vm.h"
#include "tools/cli.h"
#include "tools/tool_util.h"

int main(int argc, char** argv) {
    CLI::App app{"slinfo: print a shader's kind, name and parameters (storage, type, name, default).\n"
                 "Exit status: 0 success, 1 an unreadable or invalid shader, 2 a usage error."};
    app.set_version_flag("--version", std::string("slinfo (Mortar) ") + mortar::tools::kVersion);
    std::string input;
    std::vector<std::string> includes;
    CLI::Option* file = app.add_option("file", input, "a compiled shader (.slo) or its source (.sl)");
    app.add_option("-I", includes, "#include search path for a .sl file")->type_name("DIR")->allow_extra_args(false);
    if (int status = mortar::tools::parse_command_line(app, argc, argv, file); status >= 0) return status;
    mortar::bc::Program prog;
    std::string error;
    if (!mortar::tools::load_shader(input, includes, prog, error)) {
        if (!error.empty()) std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
    }
    // Defaults may be expressions: run the program's default code (not the body, which may assign
    // a parameter) once on a single point.
    std::string why;
    auto vm = mortar::Vm::create(mortar::bc::defaults_only(prog), why);
    bool have_defaults = vm && vm->run(1, 1, why);
    std::string out = fmt::format("{} {}\n", mortar::bc::shader_kind_name(prog.kind), prog.str(prog.name));
    for (const auto& p : prog.params) {
        const auto& reg = prog.regs[p.reg];
        std::string value = "(not computed)";
        if (have_defaults) {
            const float* d = vm->reg_data(p.reg);
            int comps = mortar::bc::components(reg.kind);
            auto element = [&](uint32_t e) {
                std::string s;
                for (int c = 0; c < comps; ++c) {
                    size_t at = reg.varying ? (e * comps + c) * mortar::kGridSize : e * comps + c;
                    s += fmt::format("{}{:g}", c ? " " : "", d[at]);
                }
                return comps > 1 ? "[" + s + "]" : s;
            };
            value.clear();
            for (uint32_t e = 0; e < reg.length; ++e) value += (e ? ", " : "") + element(e);
            if (reg.length > 1) value = "{" + value + "}";
        }
        if (reg.kind == mortar::bc::RegKind::String && have_defaults) value = "\"" + vm->reg_string(p.reg) + "\"";
        std::string array = reg.length > 1 ? fmt::format("[{}]", reg.length) : "";
        out += fmt::format("    {}{} {} {}{} = {}\n", p.output ? "output " : "", p.varying ? "varying" : "uniform",
                           mortar::bc::param_type_name(p.type), prog.str(p.name), array, value);
    }
    std::fputs(out.c_str(), stdout);
    return 0;
}
