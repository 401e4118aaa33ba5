// The atmosphere (volume) and imager stages of the renderer (runtime/render/stages.h).
#include "runtime/render/stages.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include <time.h>

namespace mortar::render {

namespace {

constexpr int N = kGridSize;

// An atmosphere sees what the surface sees (the grid's lights, maps, spaces), except that its
// "shader" space is the world.
class VolumeServices : public ShadingServices {
public:
    explicit VolumeServices(ShadingServices& surface) : m_surface(surface) {}
    bool space_to_current(std::string_view from, float out[16]) override {
        return m_surface.space_to_current(from == "shader" ? std::string_view("world") : from, out);
    }
    const std::vector<LightValues>& lights() override { return m_surface.lights(); }
    bool u_wraps() const override { return m_surface.u_wraps(); }
    noise::Variant noise_variant() const override { return m_surface.noise_variant(); }
    const Vm* surface_shader() const override { return m_surface.surface_shader(); }
    const Vm* displacement_shader() const override { return m_surface.displacement_shader(); }
    bool info(std::string_view kind, std::string_view name, NamedValue& out) const override {
        return m_surface.info(kind, name, out);
    }
    const TextureSource* textures() const override { return m_surface.textures(); }
    void clipping(float& near, float& far) const override { m_surface.clipping(near, far); }

private:
    ShadingServices& m_surface;
};

// The calling thread's CPU time (RenderStats counts shader time so, whatever else runs).
std::chrono::nanoseconds thread_cpu_time() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

void copy_triple(float* to, const float* from, float fill) {
    if (from) std::copy(from, from + 3 * N, to);
    else std::fill(to, to + 3 * N, fill);
}

}  // namespace

bool check_stage_kind(const ShaderInstance* s, bc::ShaderKind kind, const char* what, std::string& error) {
    if (!s || s->program.kind == kind) return true;
    const char* kind_name = bc::shader_kind_name(s->program.kind);
    error = fmt::format("'{}' is {} {} shader, not {}", s->program.str(s->program.name), kind_name[0] == 'i' ? "an" : "a",
                        kind_name, what);
    return false;
}

struct Atmosphere::Impl {
    explicit Impl(ShadingServices& surface) : services(surface) {}
    VolumeServices services;
    std::unique_ptr<Vm> vm;
};

Atmosphere::Atmosphere(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
Atmosphere::~Atmosphere() = default;

std::unique_ptr<Atmosphere> Atmosphere::create(const ShaderInstance& s, ShadingServices& surface, const ParamSetup& setup,
                                               std::string& error) {
    auto impl = std::make_unique<Impl>(surface);
    impl->vm = Vm::create(s.program, error, &impl->services);
    if (!impl->vm || !setup(*impl->vm, error)) return nullptr;
    return std::unique_ptr<Atmosphere>(new Atmosphere(std::move(impl)));
}

Vm& Atmosphere::vm() { return *m_impl->vm; }

bool Atmosphere::run(int width, int height, const uint8_t* mask, const float* ci, const float* oi, uint32_t seed,
                     std::string& error) {
    Vm& vm = *m_impl->vm;
    if (float* g = vm.global("Ci")) copy_triple(g, ci, 0.0f);
    if (float* g = vm.global("Oi")) copy_triple(g, oi, 1.0f);
    return vm.run(width, height, error, mask, seed);
}

const float* Atmosphere::ci(const float* surface_ci) {
    const float* g = m_impl->vm->global("Ci");
    return g ? g : surface_ci;
}

const float* Atmosphere::oi(const float* surface_oi) {
    const float* g = m_impl->vm->global("Oi");
    return g ? g : surface_oi;
}

bool run_imager(const ShaderInstance& imager, const ImagerContext& context, const RenderOptions& o, Image& image,
                RenderStats& stats, std::string& error) {
    constexpr int kTile = 16;
    const int tiles_x = (image.width + kTile - 1) / kTile, tiles_y = (image.height + kTile - 1) / kTile;
    const int tiles = tiles_x * tiles_y;
    std::atomic<int> next{0};
    std::atomic<int64_t> imager_ns{0};
    std::mutex mutex;
    std::string first_error;                                 // guarded by mutex
    uint64_t printed = 0, dropped = 0, nonfinite = 0;         // guarded by mutex
    bool nonfinite_noted = !stats.first_nonfinite.empty();    // guarded by mutex
    auto fail = [&](const std::string& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (first_error.empty()) first_error = e;
    };
    auto work = [&]() {
        std::unique_ptr<ShadingServices> services = context.services();
        std::string err;
        std::unique_ptr<Vm> vm = Vm::create(imager.program, err, services.get());
        if (!vm || !context.setup(*vm, err)) return fail(err);
        vm->set_instruction_budget(o.instruction_budget);
        vm->set_check_nonfinite(o.check_nonfinite);
        float* P = vm->global("P");
        float* Ci = vm->global("Ci");
        float* Oi = vm->global("Oi");
        float* alpha = vm->global("alpha");
        if (float* n = vm->global("ncomps")) n[0] = 3.0f;
        while (true) {
            const int job = next++;
            if (job >= tiles) return;
            {
                std::lock_guard<std::mutex> lock(mutex);
                if (!first_error.empty()) return;
            }
            if (o.cancel && o.cancel->load(std::memory_order_relaxed)) return fail("cancelled");
            const int x0 = (job % tiles_x) * kTile, y0 = (job / tiles_x) * kTile;
            const int tw = std::min(kTile, image.width - x0), th = std::min(kTile, image.height - y0);
            auto pixel = [&](int lane) {
                return static_cast<size_t>(y0 + lane / tw) * static_cast<size_t>(image.width) + static_cast<size_t>(x0 + lane % tw);
            };
            const int lanes = tw * th;
            for (int l = 0; l < lanes; ++l) {
                const size_t q = pixel(l);
                const float a = image.alpha[q];
                if (P) {
                    // Raster space is the full frame's: a crop's pixels keep their place in it.
                    P[l] = static_cast<float>(image.x + x0 + l % tw) + 0.5f;
                    P[l + N] = static_cast<float>(image.y + y0 + l / tw) + 0.5f;
                    P[l + 2 * N] = 0.0f;
                }
                for (int c = 0; c < 3; ++c) {
                    if (Ci) Ci[l + c * N] = image.rgb[q * 3 + static_cast<size_t>(c)];
                    if (Oi) Oi[l + c * N] = a;
                }
                if (alpha) alpha[l] = a;
            }
            const auto start = thread_cpu_time();
            const bool ran = vm->run(tw, th, err, nullptr, static_cast<uint32_t>(job));
            imager_ns += (thread_cpu_time() - start).count();
            if (!ran) return fail(err);
            uint64_t bad = 0;
            for (int l = 0; l < lanes; ++l) {
                const size_t q = pixel(l);
                float c[3];
                for (int k = 0; k < 3; ++k) c[k] = Ci ? Ci[l + k * N] : image.rgb[q * 3 + static_cast<size_t>(k)];
                float a = alpha ? alpha[l] : image.alpha[q];
                if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]) || !std::isfinite(a)) {
                    c[0] = c[1] = c[2] = a = 0.0f;  // counted and reported, never carried into the image
                    ++bad;
                }
                std::copy(c, c + 3, &image.rgb[q * 3]);
                image.alpha[q] = a;
            }
            std::string text = vm->take_output();
            std::vector<std::string> found = vm->take_warnings();
            const Vm::NonFinite* f = o.check_nonfinite ? vm->first_nonfinite() : nullptr;
            std::lock_guard<std::mutex> lock(mutex);
            nonfinite += bad;
            const size_t room = printed < o.print_limit ? static_cast<size_t>(o.print_limit - printed) : 0;
            const size_t n = std::min(room, text.size());
            if (n > 0) {
                if (o.print) o.print(std::string_view(text).substr(0, n));
                else std::fwrite(text.data(), 1, n, stdout);
            }
            printed += n;
            dropped += text.size() - n;
            for (auto& m : found)
                if (std::find(stats.warnings.begin(), stats.warnings.end(), m) == stats.warnings.end())
                    stats.warnings.push_back(std::move(m));
            if (f && !nonfinite_noted) {
                nonfinite_noted = true;
                const bc::Program& p = vm->program();
                stats.first_nonfinite = fmt::format("pixel ({}, {}): imager '{}'{}{}: {} with {}", image.x + x0 + f->lane % tw,
                                                    image.y + y0 + f->lane / tw, p.str(p.name), f->where.empty() ? "" : " at ",
                                                    f->where, f->instruction, f->values);
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min(o.threads, tiles); ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    stats.nonfinite_samples += nonfinite;
    stats.print_dropped += dropped;
    stats.imager_seconds += static_cast<double>(imager_ns.load()) * 1e-9;
    if (!first_error.empty()) {
        error = first_error;
        return false;
    }
    return true;
}

}  // namespace mortar::render
