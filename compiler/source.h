// Source files, locations and the macro-expansion records that tie a token back to where it came from.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mortar {

/// A point in a source file. `expansion` is non-zero when the token was produced by a macro
/// expansion; it indexes SourceManager's expansion table (which records the macro and where it was
/// used). `file` indexes SourceManager's file table; file 0 is "no file" (command line, builtin).
struct SourceLoc {
    uint32_t file = 0;
    uint32_t line = 0;
    uint32_t column = 0;
    uint32_t expansion = 0;

    bool valid() const { return file != 0; }
    friend bool operator==(const SourceLoc&, const SourceLoc&) = default;
};

/// A half-open span of source, as bison's location type.
struct SourceRange {
    SourceLoc begin;
    SourceLoc end;
};

/// One macro expansion: the tokens of macro `name`'s body, spelled at their definition, were put
/// in place of the use at `use_site` (which may itself lie inside another expansion).
struct Expansion {
    std::string name;
    SourceLoc use_site;
};

struct SourceFile {
    std::string path;
    std::string text;
    std::vector<uint32_t> line_starts;  // byte offset of each line's first character
    bool on_disk = false;               // read from a file, not given as text or made up
};

/// Owns every file read during a compile and every macro expansion, so locations stay small.
class SourceManager {
public:
    SourceManager();

    /// Adds a file's contents under `path` (`on_disk`: read from the file at that path); returns its
    /// file index.
    uint32_t add_file(std::string path, std::string text, bool on_disk = false);
    const SourceFile& file(uint32_t index) const { return *m_files[index]; }
    uint32_t file_count() const { return static_cast<uint32_t>(m_files.size()); }

    uint32_t add_expansion(std::string name, SourceLoc use_site);
    const Expansion& expansion(uint32_t index) const { return m_expansions[index]; }

    /// The text of line `line` (1-based) of `file`, without its newline.
    std::string_view line_text(uint32_t file, uint32_t line) const;

    /// The outermost location a user wrote: follows expansions back to the first use site.
    SourceLoc user_loc(SourceLoc loc) const;

private:
    std::vector<std::unique_ptr<SourceFile>> m_files;
    std::vector<Expansion> m_expansions;
};

}  // namespace mortar
