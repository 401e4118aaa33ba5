// The grid runner: runs a shader over a W x H grid of points with u and v spread over [0, 1] and
// the other globals given simple defaults (as OSL's testshade does). Tests and slrun use it.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/vm.h"

namespace mortar {

struct GridOptions {
    int width = 1, height = 1;
    int tile_width = 16, tile_height = 16;  // points per VM run (at most kGridSize together)
    std::vector<std::pair<std::string, std::vector<float>>> params;
    std::vector<std::pair<std::string, std::string>> string_params;
    std::vector<std::string> capture;  // globals or parameters to read back after shading
    uint64_t instruction_budget = 50'000'000;
    /// The noise behind noise(), snoise() and pnoise() (when no services are given).
    noise::Variant noise = noise::Variant::Gradient;
    /// Profile the shader per instruction (GridResult::profile; Vm::set_profiling).
    bool profile = false;
    /// Measure the thread's CPU time in the VM (GridResult::vm_seconds): a system call or two per tile.
    bool measure_time = false;
};

struct GridResult {
    std::string output;  // what printf wrote, tile by tile, lane by lane
    /// For each captured name: components per point, points in row order.
    std::vector<std::pair<std::string, std::vector<float>>> values;
    uint64_t instructions = 0;  // dispatched, summed over the tiles
    int tiles = 0;
    /// With measure_time: the thread's CPU time inside the VM's runs, summed over the tiles.
    double vm_seconds = 0;
    VmProfile profile;  // with GridOptions::profile
    std::vector<std::string> warnings;  // the shader's (a texture that cannot be read), each once
};

/// The defaults: at point (i, j), u = i/(W-1) and v = j/(H-1) (0 for a single column or row),
/// s = u, t = v, P = (u, v, 0), dPdu = (1,0,0), dPdv = (0,1,0), N = Ng = (0,0,-1), E = (0,0,-1),
/// I = P - E, du = 1/(W-1), dv = 1/(H-1), Cs = Os = (1,1,1), Ps = P, everything else 0
/// (ncomps 3, alpha 1).
/// The spaces of a bare W x H grid (slrun's, and run_grid's without services), which has no
/// camera: "screen", "NDC" and "raster" as CameraSpaces::grid defines them (NDC is P itself),
/// every other name the identity, since "current", "camera", "world", "object" and "shader"
/// coincide there.
bool grid_space_to_current(std::string_view from, int width, int height, float out[16]);

bool run_grid(const bc::Program& program, const GridOptions& options, GridResult& result, std::string& error,
              ShadingServices* services = nullptr);

}  // namespace mortar
