// slrun: the grid runner. Runs a shader over a W x H grid of points (u, v over [0, 1]), prints what
// it printf()s, and prints or saves chosen outputs. See runtime/grid.h for the globals' values.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "runtime/grid.h"
#include "tools/cli.h"
#include "tools/tool_util.h"

namespace {

// Binary PPM (8 bits, clamped to [0, 1]) or PFM (floats) by extension.
bool write_image(const std::string& path, const std::vector<float>& v, int comps, int w, int h, std::string& error) {
    bool pfm = path.size() >= 4 && path.substr(path.size() - 4) == ".pfm";
    std::vector<uint8_t> bytes;
    std::string header = fmt::format("{}\n{} {}\n{}\n", pfm ? "PF" : "P6", w, h, pfm ? "-1.0" : "255");
    bytes.insert(bytes.end(), header.begin(), header.end());
    for (int jj = 0; jj < h; ++jj) {
        int j = pfm ? h - 1 - jj : jj;  // PFM rows run bottom to top
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 3; ++c) {
                float x = v[static_cast<size_t>((j * w + i) * comps + (comps == 3 ? c : 0))];
                if (pfm) {
                    uint8_t b[4];
                    std::memcpy(b, &x, 4);
                    bytes.insert(bytes.end(), b, b + 4);
                } else {
                    x = x < 0 ? 0 : x > 1 ? 1 : x;
                    bytes.push_back(static_cast<uint8_t>(x * 255.0f + 0.5f));
                }
            }
    }
    return mortar::tools::write_file_atomically(path, bytes, error);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"slrun: run a shader over a grid of points and print what it prints.\n"
                 "Globals: u, v over [0,1] across the grid, s = u, t = v, P = (u, v, 0), N = Ng = (0,0,-1),\n"
                 "E = (0,0,-1), I = P - E, Cs = Os = 1; no lights.\n"
                 "Exit status: 0 success, 1 a shader or run error, 2 a usage error."};
    app.set_version_flag("--version", std::string("slrun (Mortar) ") + mortar::tools::kVersion);
    std::string input;
    std::vector<std::string> includes, params, prints;
    std::vector<std::string> image;
    std::vector<int> grid{1, 1}, tile{16, 16};
    uint64_t budget = 50'000'000;
    CLI::Option* file = app.add_option("file", input, "the shader (.sl source or .slo)");
    app.add_option("--grid", grid, "grid size in points")->expected(2)->type_name("W H");
    app.add_option("--tile", tile, "points per VM run (W*H at most 256)")->expected(2)->type_name("W H");
    app.add_option("-p,--param", params, "set a parameter: NAME=V1[,V2,...] or NAME=\"text\"")->type_name("NAME=VALUE");
    app.add_option("--print", prints, "print a global or parameter at every point after shading")->type_name("NAME");
    app.add_option("--image", image, "save a global or parameter as an image (.ppm or .pfm)")->expected(2)->type_name("NAME FILE");
    app.add_option("--budget", budget, "instructions one VM run may execute");
    std::string noise_name = "gradient";
    app.add_option("--noise", noise_name, "the noise behind noise(), snoise() and pnoise(): gradient, value, improved or simplex")
        ->check(CLI::IsMember({"gradient", "value", "improved", "simplex"}));
    app.add_option("-I", includes, "#include search path for a .sl file")->type_name("DIR")->allow_extra_args(false);
    bool stats = false, profile = false, bandlimit = false;
    app.add_flag("--bandlimit", bandlimit, "run the shader's smoothed version (slc --bandlimit); the footprint is the "
                                           "grid's: |Du(x) du| + |Dv(x) dv|");
    app.add_flag("--stats", stats, "print the VM's instructions and its CPU time after the output");
    app.add_flag("--profile", profile, "print where the shader's time goes, per source line (its includes' too), "
                                       "most expensive first, after the output");
    std::string simd_target;
    mortar::tools::add_simd_option(app, simd_target);
    if (int status = mortar::tools::parse_command_line(app, argc, argv, file); status >= 0) return status;
    if (int status = mortar::tools::apply_simd_option(simd_target); status >= 0) return status;
    mortar::bc::Program prog;
    std::string error;
    if (!mortar::tools::load_shader(input, includes, prog, error, nullptr, bandlimit)) {
        if (!error.empty()) std::fprintf(stderr, "error: %s\n", error.c_str());
        return 1;
    }
    mortar::GridOptions opt;
    mortar::noise::variant_from_name(noise_name, opt.noise);
    opt.width = grid[0];
    opt.height = grid[1];
    opt.tile_width = tile[0];
    opt.tile_height = tile[1];
    opt.instruction_budget = budget;
    opt.profile = profile;
    opt.measure_time = stats;
    for (const auto& p : params) {
        mortar::tools::ParamValue v;
        if (!mortar::tools::parse_param(prog, p, v, error)) {
            std::fprintf(stderr, "error: --param %s\n", error.c_str());
            return 2;
        }
        if (v.is_string) opt.string_params.emplace_back(v.name, v.text);
        else opt.params.emplace_back(v.name, v.numbers);
    }
    opt.capture = prints;
    if (!image.empty()) opt.capture.push_back(image[0]);
    mortar::GridResult result;
    if (!mortar::run_grid(prog, opt, result, error)) {
        std::fprintf(stderr, "error: %s: %s\n", input.c_str(), error.c_str());
        return 1;
    }
    std::fputs(result.output.c_str(), stdout);
    for (size_t k = 0; k < prints.size(); ++k) {
        const auto& [name, values] = result.values[k];
        size_t points = static_cast<size_t>(opt.width * opt.height);
        size_t comps = values.size() / points;
        for (size_t pt = 0; pt < points; ++pt) {
            std::string line = fmt::format("{} {} {}:", name, pt % static_cast<size_t>(opt.width), pt / static_cast<size_t>(opt.width));
            for (size_t c = 0; c < comps; ++c) line += fmt::format(" {:g}", values[pt * comps + c]);
            std::puts(line.c_str());
        }
    }
    if (!image.empty()) {
        const auto& values = result.values.back().second;
        int comps = static_cast<int>(values.size() / static_cast<size_t>(opt.width * opt.height));
        if (!write_image(image[1], values, comps, opt.width, opt.height, error)) {
            std::fprintf(stderr, "error: %s: %s\n", image[1].c_str(), error.c_str());
            return 1;
        }
    }
    if (stats)
        std::printf("slrun: %.4f s of CPU time in the VM over %d grids, %llu instructions\n", result.vm_seconds,
                    result.tiles, static_cast<unsigned long long>(result.instructions));
    if (profile) {
        mortar::tools::SourceLines lines;
        std::string table = mortar::format_profile(mortar::profile_by_line(prog, result.profile),
                                                   [&](const std::string& f, uint32_t n) { return lines.line(f, n); });
        std::fputs(table.c_str(), stdout);
    }
    return 0;
}
