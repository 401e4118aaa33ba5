// What one live-preview update costs (slrender --serve): the lecture's brick rendered at 256x256,
// 1 spp, on 2 threads, and encoded as the PNG the page shows. The HTTP round trip adds little
// to it; tests/tools/serve_test.cpp checks the behaviour, this measures the time.
#include <benchmark/benchmark.h>

#include "compiler/frontend.h"
#include "runtime/render/image_io.h"

using namespace mortar;

static void BM_PreviewBrick256(benchmark::State& state) {
    render::ShaderInstance brick, ambient, key;
    const std::string dir = std::string(MORTAR_SOURCE_DIR) + "/shaders/";
    for (auto [name, s] : {std::pair{"brick", &brick}, std::pair{"ambientlight", &ambient}, std::pair{"distantlight", &key}}) {
        FrontEnd f;
        if (!f.run_file(dir + name + ".sl", {}) || !f.generate(s->program)) return state.SkipWithError(f.report().c_str());
    }
    ambient.params = {{"intensity", {0.2f}}};
    key.params = {{"from", {-1, 1.5f, -2}}, {"to", {0, 0, 0}}};
    render::RenderOptions opt;
    opt.width = opt.height = 256;
    opt.threads = 2;
    std::vector<unsigned char> png;
    for (auto _ : state) {
        render::Image img;
        render::RenderStats stats;
        std::string err;
        if (!render::render(brick, {ambient, key}, opt, img, stats, err) || !render::encode_png(img, png, err))
            return state.SkipWithError(err.c_str());
        benchmark::DoNotOptimize(png.data());
    }
}
BENCHMARK(BM_PreviewBrick256)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
