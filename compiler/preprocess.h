// The C-style preprocessor: directives, macro expansion and includes over the lexer's tokens.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "compiler/diagnostics.h"
#include "compiler/token.h"

namespace mortar {

struct PreprocessOptions {
    std::vector<std::string> include_dirs;  // searched after the including file's folder (-I)
    /// Command-line macros (-D NAME[=VALUE]); a missing value means "1".
    std::vector<std::pair<std::string, std::string>> defines;
    /// Asked before an #include looks at a file: `name` as written, `path` one place it may be
    /// (the name joined to a search folder, or the name itself when absolute). An empty answer
    /// lets the path be tried; any other says why not, and the path is then neither opened nor
    /// checked for existence. When no other place holds the file, the diagnostic is
    /// `#include "NAME": ANSWER`. Unset (slc, slrender): every path may be tried.
    std::function<std::string(const std::string& name, const std::string& path)> include_policy;
};

/// Limits that keep hostile input from hanging the compiler or exhausting memory.
struct PreprocessLimits {
    static constexpr size_t kMaxIncludeDepth = 64;
    static constexpr size_t kMaxArgNesting = 200;          // macro calls nested inside arguments
    static constexpr size_t kMaxExpandedTokens = 4000000;  // tokens made by expansion, in all
    static constexpr size_t kMaxFileBytes = 64u << 20;
};

/// Preprocesses the file at `path` into `out` (ending with one End token). Errors go to `diags`.
void preprocess_file(const std::string& path, const PreprocessOptions& options, SourceManager& sm,
                     Diagnostics& diags, std::vector<Token>& out);

/// The same for source held in memory under the name `path` (tests, the embedding API).
void preprocess_text(const std::string& path, std::string text, const PreprocessOptions& options,
                     SourceManager& sm, Diagnostics& diags, std::vector<Token>& out);

/// Reads a whole file; false with `error` set (e.g. "no such file or directory") on failure.
bool read_file(const std::string& path, std::string& text, std::string& error);

}  // namespace mortar
