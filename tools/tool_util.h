// Small pieces the command-line programs share: the version, loading a shader from .sl or .slo,
// and writing a file so that a failure never leaves half of it behind.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "runtime/bytecode.h"

namespace mortar::tools {

inline constexpr const char* kVersion = "0.1.0";

/// Writes `data` to a temporary file beside `path`, then renames it into place.
bool write_file_atomically(const std::string& path, const std::vector<uint8_t>& data, std::string& error);

/// Loads a shader: a .slo file is read and verified; anything else is compiled as source (with
/// diagnostics printed to stderr). False with `error` set (empty if diagnostics were printed).
/// `files_read`, if given, receives the source files the compile read (FrontEnd::files_read), even
/// when it failed; it is left empty for a .slo file. `bandlimit` compiles the smoothed shader
/// (--bandlimit); a .slo file cannot be bandlimited (an error: the pass needs the source).
bool load_shader(const std::string& path, const std::vector<std::string>& includes, bc::Program& out,
                 std::string& error, std::vector<std::string>* files_read = nullptr, bool bandlimit = false);

/// A shader named on a command line: a .sl or .slo path, or the name of a shipped shader
/// ("brick", "distantlight", ...).
bool load_named_shader(const std::string& spec, const std::vector<std::string>& includes, bc::Program& out,
                       std::string& error, std::vector<std::string>* files_read = nullptr, bool bandlimit = false);

/// A parameter setting NAME=V1[,V2,...] or NAME="text", checked against the shader's parameters:
/// an unknown name lists the known ones; a wrong count says what the type wants (a triple also
/// takes one number, for all three components).
struct ParamValue {
    std::string name;
    std::vector<float> numbers;
    std::string text;
    bool is_string = false;
};
bool parse_param(const bc::Program& program, const std::string& setting, ParamValue& out, std::string& error);

/// Lines of source files for the tools' listings (the profile's table): read once per file, or
/// for a shipped shader compiled by name ("marble.sl", which is no file), its built-in text.
class SourceLines {
public:
    /// The text of line `line` (from 1) of `file`, or empty if there is none.
    std::string line(const std::string& file, uint32_t line);

private:
    std::map<std::string, std::vector<std::string>> m_files;
};

}  // namespace mortar::tools
