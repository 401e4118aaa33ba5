// The front end's driver.
#include "compiler/frontend.h"

#include <algorithm>

#include "compiler/codegen.h"
#include "compiler/parse.h"
#include "compiler/typecheck.h"

namespace mortar {

bool FrontEnd::run_file(const std::string& path, const PreprocessOptions& options) {
    preprocess_file(path, options, sources, diags, tokens);
    return finish();
}

bool FrontEnd::run_text(const std::string& path, std::string text, const PreprocessOptions& options) {
    preprocess_text(path, std::move(text), options, sources, diags, tokens);
    return finish();
}

std::vector<std::string> FrontEnd::files_read() const {
    std::vector<std::string> out;
    for (uint32_t i = 0; i < sources.file_count(); ++i) {
        const SourceFile& f = sources.file(i);
        if (f.on_disk && std::find(out.begin(), out.end(), f.path) == out.end()) out.push_back(f.path);
    }
    return out;
}

bool FrontEnd::finish() {
    if (diags.saturated()) return false;
    ParseContext ctx(tokens, sources, diags);
    parse_program(ctx);
    program = std::move(ctx.program);
    if (diags.has_errors()) return false;
    return check_program(program, diags);
}

}  // namespace mortar

namespace mortar {

bool FrontEnd::generate(bc::Program& out, bool optimize, bool bandlimit) {
    if (diags.has_errors() || !program.shader) return false;
    CodegenOptions options;
    options.optimize = optimize;
    options.bandlimit = bandlimit;
    bandlimit_notes.clear();
    options.bandlimit_notes = &bandlimit_notes;
    return generate_code(program, sources, diags, options, out);
}

}  // namespace mortar
