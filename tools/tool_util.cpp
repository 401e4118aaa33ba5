// Shared helpers of the command-line programs.
#include "tools/tool_util.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "compiler/frontend.h"
#include "compiler/preprocess.h"
#include "tools/embedded_shaders.h"

namespace mortar::tools {

bool write_file_atomically(const std::string& path, const std::vector<uint8_t>& data, std::string& error) {
    namespace fs = std::filesystem;
    fs::path target(path);
    fs::path tmp = target;
    tmp += fmt::format(".tmp{}", std::random_device{}());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) {
            error = "cannot create the file (does its folder exist and is it writable?)";
            return false;
        }
        out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
        out.flush();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            error = "write failed";
            return false;
        }
    }
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        error = fmt::format("cannot replace the file: {}", ec.message());
        return false;
    }
    return true;
}

bool load_shader(const std::string& path, const std::vector<std::string>& includes, bc::Program& out,
                 std::string& error, std::vector<std::string>* files_read, bool bandlimit) {
    if (files_read) files_read->clear();
    if (path.size() >= 4 && path.substr(path.size() - 4) == ".slo") {
        if (bandlimit) {
            error = fmt::format("{}: --bandlimit needs the shader's source (.sl); a compiled .slo cannot be bandlimited", path);
            return false;
        }
        std::string bytes, why;
        if (!read_file(path, bytes, why)) {
            error = fmt::format("{}: {}", path, why);
            return false;
        }
        if (!bc::deserialize(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), out, why)) {
            error = fmt::format("{}: {}", path, why);
            return false;
        }
        return true;
    }
    FrontEnd fe;
    PreprocessOptions pp;
    pp.include_dirs = includes;
    bool ok = fe.run_file(path, pp) && fe.generate(out, true, bandlimit);
    if (files_read) *files_read = fe.files_read();
    std::string report = fe.report();
    if (!report.empty()) std::fputs(report.c_str(), stderr);
    error.clear();
    return ok;
}

bool load_named_shader(const std::string& spec, const std::vector<std::string>& includes, bc::Program& out,
                       std::string& error, std::vector<std::string>* files_read, bool bandlimit) {
    if (files_read) files_read->clear();
    std::error_code ec;
    if (std::filesystem::exists(spec, ec) || spec.find('/') != std::string::npos ||
        spec.find('.') != std::string::npos || !embedded_shader(spec))
        return load_shader(spec, includes, out, error, files_read, bandlimit);
    FrontEnd fe;
    bool ok = fe.run_text(spec + ".sl", embedded_shader(spec), {}) && fe.generate(out, true, bandlimit);
    if (!ok) error = fe.report();
    return ok;
}

bool parse_param(const bc::Program& program, const std::string& setting, ParamValue& out, std::string& error) {
    auto eq = setting.find('=');
    if (eq == std::string::npos || eq == 0) {
        error = fmt::format("'{}': expected NAME=VALUE", setting);
        return false;
    }
    out = ParamValue{};
    out.name = setting.substr(0, eq);
    std::string value = setting.substr(eq + 1);
    const bc::Param* param = nullptr;
    std::string known;
    for (const auto& p : program.params) {
        if (program.str(p.name) == out.name) param = &p;
        known += (known.empty() ? "" : ", ") + program.str(p.name);
    }
    if (!param) {
        error = fmt::format("shader '{}' has no parameter '{}' (its parameters: {})", program.str(program.name), out.name,
                            known.empty() ? "none" : known);
        return false;
    }
    const char* type = bc::param_type_name(param->type);
    if (param->type == 's') {
        if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
        out.is_string = true;
        out.text = value;
        return true;
    }
    std::stringstream ss(value);
    std::string item;
    while (std::getline(ss, item, ',')) {
        size_t used = 0;
        float f = 0;
        try {
            f = std::stof(item, &used);
        } catch (...) {
            used = 0;
        }
        if (used == 0 || used != item.size() || !std::isfinite(f)) {
            error = fmt::format("parameter '{}' is a {}: '{}' is not a number", out.name, type, item);
            return false;
        }
        out.numbers.push_back(f);
    }
    const bc::Register& reg = program.regs[param->reg];
    size_t want = static_cast<size_t>(bc::components(reg.kind)) * reg.length;
    if (out.numbers.size() == 1 && reg.kind == bc::RegKind::Triple && reg.length == 1)
        out.numbers.assign(3, out.numbers[0]);
    if (out.numbers.size() != want) {
        error = fmt::format("parameter '{}' is a {}{}: give {} number{} (got {})", out.name, type,
                            reg.length > 1 ? fmt::format("[{}]", reg.length) : "", want, want == 1 ? "" : "s",
                            out.numbers.size());
        return false;
    }
    return true;
}

std::string SourceLines::line(const std::string& file, uint32_t line) {
    auto it = m_files.find(file);
    if (it == m_files.end()) {
        std::string text, why;
        std::error_code ec;
        std::filesystem::path path(file);
        if (std::filesystem::is_regular_file(path, ec)) {
            if (!read_file(file, text, why)) text.clear();
        } else if (path.extension() == ".sl" && !path.has_parent_path()) {
            if (const char* shipped = embedded_shader(path.stem().string())) text = shipped;
        }
        std::vector<std::string> lines;
        std::stringstream ss(text);
        for (std::string l; std::getline(ss, l);) lines.push_back(l);
        it = m_files.emplace(file, std::move(lines)).first;
    }
    return line >= 1 && line <= it->second.size() ? it->second[line - 1] : std::string();
}

}  // namespace mortar::tools
