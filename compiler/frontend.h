// The front end in one call: preprocess, parse and check a shader, keeping every result for later
// phases and for tests.
#pragma once

#include <string>
#include <vector>

#include "compiler/ast.h"
#include "compiler/diagnostics.h"
#include "compiler/preprocess.h"
#include "runtime/bytecode.h"

namespace mortar {

struct FrontEnd {
    SourceManager sources;
    Diagnostics diags;
    std::vector<Token> tokens;
    Program program;

    /// Checks the file at `path`. The checker runs only if preprocessing and parsing succeeded
    /// (a tree rebuilt by error recovery would only add errors that are not the user's).
    bool run_file(const std::string& path, const PreprocessOptions& options);
    /// The same for source text held in memory under the name `path`.
    bool run_text(const std::string& path, std::string text, const PreprocessOptions& options);

    /// Generates bytecode from a program that checked cleanly; false (with diagnostics) otherwise.
    /// `bandlimit`: the smoothed shader (--bandlimit), with what the pass did in bandlimit_notes.
    bool generate(bc::Program& out, bool optimize = true, bool bandlimit = false);

    /// After generate(..., bandlimit = true): "file:line: what the pass did there", in code order.
    std::vector<std::string> bandlimit_notes;

    /// The files the preprocessor read from disk: the main file first (for run_file), then each
    /// #included one in the order first read, each once. Complete up to the point where
    /// preprocessing stopped, so it is useful after a failed compile too (a watcher's list).
    std::vector<std::string> files_read() const;

    /// Diagnostics rendered in clang's format.
    std::string report() const { return diags.render(sources); }

private:
    bool finish();
};

}  // namespace mortar
