// The ground plane, shadow() by rays and by shadow maps, and occlusion()/indirectdiffuse(), against
// hand geometry and closed forms.
#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "runtime/render/render.h"
#include "runtime/render/scene.h"
#include "runtime/render/shadow_map.h"
#include "tests/render/render_util.h"

using namespace mortar;
using mortar::test::compile_file;
using mortar::test::compile_text;
using rsl::Vec3;

namespace {

const std::string kShaders = std::string(MORTAR_SOURCE_DIR) + "/shaders/";

// A light 4 units above the sphere's centre: the tangent rays from it touch the unit sphere at
// sin(a) = 1/4 off the axis and meet the ground (5 below the light) at 5 tan(a) = 5 / sqrt(15).
const float kLightHeight = 4.0f;
const float kShadowRadius = 5.0f / std::sqrt(15.0f);

// The surface that shows what the lights bring: Ci is the sum of their Cl.
const char* kGather = "surface gather() { Ci = 0; illuminance(P) { Ci += Cl; } }";

// A camera 9 units above the ground looking straight down: the renderer's frame then has x to the
// right and world z up the image (world y is the view axis, so z serves as up).
render::RenderOptions top_view(int size) {
    render::RenderOptions o;
    o.width = o.height = size;
    o.object = render::Object::SpherePlane;
    o.camera.position[0] = 0;
    o.camera.position[1] = 8;
    o.camera.position[2] = 0;
    o.camera.look_at[0] = 0;
    o.camera.look_at[1] = -1;
    o.camera.look_at[2] = 0;
    o.camera.fov = 40;
    return o;
}

// Where pixel (x, y)'s centre ray from the top view meets the scene: false if it meets the sphere
// first (or nothing), else the ground point.
bool ground_point(const render::RenderOptions& o, int x, int y, Vec3& p) {
    const float t = std::tan(o.camera.fov * 0.5f * 3.14159265f / 180.0f);
    const float cx = (2 * (static_cast<float>(x) + 0.5f) / static_cast<float>(o.width) - 1) * t;
    const float cy = (1 - 2 * (static_cast<float>(y) + 0.5f) / static_cast<float>(o.height)) * t;
    const Vec3 eye(0, 8, 0);
    const Vec3 d = rsl::normalize(Vec3(0, -1, 0) + Vec3(1, 0, 0) * cx + Vec3(0, 0, 1) * cy);
    // The sphere: |eye + s d|^2 = 1.
    const float b = rsl::dot(eye, d), c = rsl::dot(eye, eye) - 1;
    if (b * b - c >= 0) return false;
    const float s = (-1 - eye.y) / d.y;
    p = eye + d * s;
    return std::fabs(p.x) <= render::Scene::kGroundHalf && std::fabs(p.z) <= render::Scene::kGroundHalf;
}

// The same, as the ground point's distance from the axis under the sphere.
bool ground_radius(const render::RenderOptions& o, int x, int y, float& r) {
    Vec3 p;
    if (!ground_point(o, x, y, p)) return false;
    r = std::sqrt(p.x * p.x + p.z * p.z);
    return true;
}

render::Image render_with(const render::ShaderInstance& surface, const std::vector<render::ShaderInstance>& lights,
                          const render::RenderOptions& o, render::RenderStats* stats_out = nullptr) {
    render::Image img;
    render::RenderStats stats;
    std::string err;
    EXPECT_TRUE(render::render(surface, lights, o, img, stats, err)) << err;
    if (stats_out) *stats_out = stats;
    return img;
}

// Checks every ground pixel away from the shadow's edge: in shadow (0) where `inside(p)` is
// negative, lit where it is positive; |inside(p)| < margin is too near the edge to tell.
template <class Inside>
void expect_shadow_where(const render::Image& img, const render::RenderOptions& o, Inside inside, float margin) {
    int shadowed = 0, lit = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            Vec3 p;
            if (!ground_point(o, x, y, p)) continue;
            const float r = inside(p), radius = 0;
            if (std::fabs(r) < margin) continue;
            const float got = img.rgb[static_cast<size_t>((y * o.width + x) * 3)];
            if (r < radius) {
                EXPECT_EQ(got, 0.0f) << "pixel " << x << "," << y << " at radius " << r << " should be in shadow";
                ++shadowed;
            } else {
                EXPECT_GT(got, 0.0f) << "pixel " << x << "," << y << " at radius " << r << " should be lit";
                ++lit;
            }
        }
    EXPECT_GT(shadowed, 100);
    EXPECT_GT(lit, 1000);
}

// In shadow inside a disc of `radius` around the axis under the sphere.
void expect_disc_shadow(const render::Image& img, const render::RenderOptions& o, float radius, float margin) {
    expect_shadow_where(img, o, [&](const Vec3& p) { return std::sqrt(p.x * p.x + p.z * p.z) - radius; }, margin);
}

// A texture source that holds shadow maps in memory (the file reader is image_io's, tested in
// golden_tests).
class MemoryMaps : public TextureSource {
public:
    std::map<std::string, DepthMap, std::less<>> maps;
    bool texture(std::string_view, const TextureOptions&, int, int, const TextureLookup*, float*, std::string& e) const override {
        return (e = "no textures here", false);
    }
    bool environment(std::string_view, const TextureOptions&, int, int, const TextureLookup*, float*, std::string& e) const override {
        return (e = "no environments here", false);
    }
    bool depth_map(std::string_view file, DepthMap& out, std::string& error) const override {
        auto it = maps.find(file);
        if (it == maps.end()) return (error = "no such map", false);
        out = it->second;
        return true;
    }
};

}  // namespace

TEST(Scene, APointUnderTheSphereIsShadowedFromALightAbove) {
    render::Scene scene(render::Object::SpherePlane);
    const Vec3 light(0, kLightHeight, 0);
    auto blocked = [&](const Vec3& p) {
        Vec3 d = light - p;
        float len = rsl::length(d);
        return scene.blocked(p, d / len, render::Scene::kRayStart, len);
    };
    // Directly below the centre (the contact point, and just beside it), and inside the disc.
    EXPECT_TRUE(blocked(Vec3(0, -1, 0)));
    EXPECT_TRUE(blocked(Vec3(0.01f, -1, 0)));
    EXPECT_TRUE(blocked(Vec3(0.9f, -1, 0.3f)));
    // The shadow's edge is where the tangent ray meets the ground: just inside and just outside.
    EXPECT_TRUE(blocked(Vec3(kShadowRadius - 1e-3f, -1, 0)));
    EXPECT_FALSE(blocked(Vec3(kShadowRadius + 1e-3f, -1, 0)));
    EXPECT_TRUE(blocked(Vec3(0, -1, -(kShadowRadius - 1e-3f))));
    EXPECT_FALSE(blocked(Vec3(0, -1, -(kShadowRadius + 1e-3f))));
    // The top of the sphere faces the light; the ground far away sees it too.
    EXPECT_FALSE(blocked(Vec3(0, 1, 0)));
    EXPECT_FALSE(blocked(Vec3(3, -1, 3)));
    // The bottom of the sphere is behind the sphere itself.
    EXPECT_TRUE(blocked(Vec3(0, -0.999f, 0.04f)));
}

TEST(Scene, CameraRaysMeetTheNearerOfTheSphereAndTheGround) {
    render::Scene scene(render::Object::SpherePlane);
    float t;
    // Straight down from above: the sphere's top at distance 4 from (0, 5, 0).
    EXPECT_EQ(scene.nearest(Vec3(0, 5, 0), Vec3(0, -1, 0), 0, 1e30f, t), render::Shape::Sphere);
    EXPECT_FLOAT_EQ(t, 4.0f);
    // Beside the sphere: the ground at y = -1, 6 below.
    EXPECT_EQ(scene.nearest(Vec3(2, 5, 0), Vec3(0, -1, 0), 0, 1e30f, t), render::Shape::Ground);
    EXPECT_FLOAT_EQ(t, 6.0f);
    // Past the ground's edge (|x| <= 4): nothing.
    EXPECT_EQ(scene.nearest(Vec3(4.5f, 5, 0), Vec3(0, -1, 0), 0, 1e30f, t), render::Shape::None);
    // The sphere alone has no ground.
    EXPECT_EQ(render::Scene(render::Object::Sphere).nearest(Vec3(2, 5, 0), Vec3(0, -1, 0), 0, 1e30f, t), render::Shape::None);
}

TEST(Shadow, RaytracedPointLightCastsTheHandComputedDiscOnTheGround) {
    render::ShaderInstance gather = compile_text("gather.sl", kGather);
    render::ShaderInstance lamp = compile_text(
        "lamp.sl", "light lamp() { illuminate(point \"world\" (0, 4, 0)) Cl = 1 - shadow(\"raytrace\", Ps); }");
    render::RenderOptions o = top_view(128);
    render::Image img = render_with(gather, {lamp}, o);
    expect_disc_shadow(img, o, kShadowRadius, 0.01f);
}

TEST(Shadow, TheShippedShadowspotWithRaytraceCastsTheSameDisc) {
    render::ShaderInstance gather = compile_text("gather.sl", kGather);
    render::ShaderInstance spot = compile_file(kShaders + "shadowspot.sl");
    spot.params = {{"from", {0, kLightHeight, 0}}, {"to", {0, -1, 0}}, {"coneangle", {1.2f}}, {"intensity", {10}}};
    spot.string_params = {{"shadowname", "raytrace"}};
    render::RenderOptions o = top_view(128);
    expect_disc_shadow(render_with(gather, {spot}, o), o, kShadowRadius, 0.01f);
}

TEST(Shadow, ADistantLightCastsTheSpheresCylinderOfShadowOnTheGround) {
    // Parallel light from 45 degrees up, toward -x: a ground point p is in shadow when the line
    // from it toward the light, p + t l (l = (1, 1, 0) / sqrt 2, t > 0), passes within 1 of the
    // sphere's centre: |p|^2 - (p . l)^2 < 1 with p . l < 0.
    render::ShaderInstance gather = compile_text("gather.sl", kGather);
    render::ShaderInstance sun = compile_file(kShaders + "shadowdistant.sl");
    sun.params = {{"from", {1, 1, 0}}, {"to", {0, 0, 0}}};
    sun.string_params = {{"shadowname", "raytrace"}};
    render::RenderOptions o = top_view(128);
    const Vec3 l = rsl::normalize(Vec3(1, 1, 0));
    expect_shadow_where(render_with(gather, {sun}, o), o, [&](const Vec3& p) {
        const float along = rsl::dot(p, l);
        if (along >= 0) return 1.0f;  // the light's side of the sphere: lit
        return std::sqrt(rsl::dot(p, p) - along * along) - 1.0f;
    }, 0.01f);
}

TEST(Shadow, AnEmptyNameIsUnshadowedAndAnUnreadableMapWarnsOnce) {
    render::ShaderInstance gather = compile_text("gather.sl", kGather);
    render::ShaderInstance spot = compile_file(kShaders + "shadowspot.sl");
    spot.params = {{"from", {0, kLightHeight, 0}}, {"to", {0, -1, 0}}, {"coneangle", {1.2f}}};
    render::ShaderInstance plain = compile_file(kShaders + "spotlight.sl");
    plain.params = spot.params;
    render::RenderOptions o = top_view(48);
    o.threads = 2;
    render::Image want = render_with(gather, {plain}, o);
    render::Image empty = render_with(gather, {spot}, o);
    EXPECT_EQ(empty.rgb, want.rgb);
    spot.string_params = {{"shadowname", "no-such-map.tex"}};
    render::RenderStats stats;
    render::Image missing = render_with(gather, {spot}, o, &stats);
    EXPECT_EQ(missing.rgb, want.rgb);
    ASSERT_EQ(stats.warnings.size(), 1u);
    EXPECT_NE(stats.warnings[0].find("cannot read shadow map 'no-such-map.tex'"), std::string::npos) << stats.warnings[0];
}

TEST(ShadowMap, DepthsAreCameraSpaceZFromTheLight) {
    // From 4 above the centre looking down, an odd size puts the middle texel's ray on the axis:
    // it meets the sphere's top, 3 away. Every texel that sees the ground sees it 5 below the
    // light, and camera-space z of a plane square to the view is that distance at every texel.
    render::ShadowCamera cam;
    cam.from = Vec3(0, 4, 0);
    cam.to = Vec3(0, 0, 0);
    cam.fov = 60;
    DepthMap map;
    std::string err;
    ASSERT_TRUE(render::render_depth_map(render::Object::SpherePlane, cam, 65, 65, map, err)) << err;
    EXPECT_NEAR(map.z[32 * 65 + 32], 3.0f, 1e-5f);
    EXPECT_NEAR(map.z[0], 5.0f, 1e-4f);
    EXPECT_NEAR(map.z[64 * 65 + 64], 5.0f, 1e-4f);
    // The matrices put the sphere's top at the map's centre and at z = 3.
    render::LoadedShadowMap m;
    ASSERT_TRUE(render::load_shadow_map(map, m, err)) << err;
    Vec3 screen = rsl::transform_point(m.world_to_screen, Vec3(0, 1, 0));
    EXPECT_NEAR(screen.x, 0.0f, 1e-6f);
    EXPECT_NEAR(screen.y, 0.0f, 1e-6f);
    EXPECT_NEAR(rsl::transform_point(m.world_to_camera, Vec3(0, 1, 0)).z, 3.0f, 1e-6f);
    // A point on the ground at the map's edge (tan 30 * 5 across) lands at screen x = 1.
    Vec3 edge = rsl::transform_point(m.world_to_screen, Vec3(5 * std::tan(30 * 3.14159265f / 180), -1, 0));
    EXPECT_NEAR(std::fabs(edge.x) + std::fabs(edge.y), 1.0f, 1e-5f);
}

TEST(ShadowMap, PercentageCloserFilteringOfAHalfCoveredMapGivesAHalf) {
    // An orthographic map looking down -y over [-1, 1]^2: the left half (s < 0.5) holds a blocker
    // at depth 1, the right half nothing.
    render::ShadowCamera cam;
    cam.from = Vec3(0, 10, 0);
    cam.to = Vec3(0, 0, 0);
    cam.ortho_half = 1;
    DepthMap map;
    map.width = map.height = 64;
    rsl::Mat4 w2c, w2s;
    render::shadow_camera_matrices(cam, 64, 64, w2c, w2s);
    rsl::matrix_to_rsl(w2c, map.world_to_camera);
    rsl::matrix_to_rsl(w2s, map.world_to_screen);
    map.z.assign(64 * 64, render::kNoDepth);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 32; ++x) map.z[static_cast<size_t>(y * 64 + x)] = 1.0f;
    render::LoadedShadowMap m;
    std::string err;
    ASSERT_TRUE(render::load_shadow_map(map, m, err)) << err;
    // The frame: right is world x; the map's s grows with x. A point 2 below the light.
    ShadowOptions o;
    const Vec3 zero(0.0f);
    // On the dividing line, with a filter half a map wide: 8 of 16 samples behind the blocker.
    o.blur = 0.5f;
    EXPECT_EQ(render::filter_shadow(m, Vec3(0, 8, 0), zero, zero, o), 0.5f);
    o.samples = 64;
    EXPECT_EQ(render::filter_shadow(m, Vec3(0, 8, 0), zero, zero, o), 0.5f);
    // Point lookups (no footprint, no blur) inside either half.
    o.blur = 0;
    EXPECT_EQ(render::filter_shadow(m, Vec3(-0.5f, 8, 0), zero, zero, o), 1.0f);
    EXPECT_EQ(render::filter_shadow(m, Vec3(0.5f, 8, 0), zero, zero, o), 0.0f);
    // The footprint from the point's derivatives: a pixel spanning half the map's width across
    // the dividing line is half covered too; "width" scales the footprint.
    EXPECT_EQ(render::filter_shadow(m, Vec3(0, 8, 0), Vec3(1, 0, 0), zero, o), 0.5f);
    o.swidth = 0.25f;
    EXPECT_EQ(render::filter_shadow(m, Vec3(-0.3f, 8, 0), Vec3(1, 0, 0), zero, o), 1.0f);
    o.swidth = 1;
    // The bias: a surface just behind the blocker's depth shadows only once the bias is smaller.
    o.bias = 0.05f;
    EXPECT_EQ(render::filter_shadow(m, Vec3(-0.5f, 8.97f, 0), zero, zero, o), 0.0f);
    o.bias = 0.01f;
    EXPECT_EQ(render::filter_shadow(m, Vec3(-0.5f, 8.97f, 0), zero, zero, o), 1.0f);
    // Outside the map, and behind the light: lit.
    EXPECT_EQ(render::filter_shadow(m, Vec3(-3, 8, 0), zero, zero, o), 0.0f);
    EXPECT_EQ(render::filter_shadow(m, Vec3(-0.5f, 12, 0), zero, zero, o), 0.0f);
}

TEST(ShadowMap, AShadowspotWithAMapCastsTheDiscOfTheRaytracedOne) {
    render::ShadowCamera cam;
    cam.from = Vec3(0, kLightHeight, 0);
    cam.to = Vec3(0, -1, 0);
    cam.fov = 100;
    MemoryMaps maps;
    std::string err;
    ASSERT_TRUE(render::render_depth_map(render::Object::SpherePlane, cam, 512, 512, maps.maps["spot.tex"], err)) << err;
    render::ShaderInstance gather = compile_text("gather.sl", kGather);
    render::ShaderInstance spot = compile_file(kShaders + "shadowspot.sl");
    spot.params = {{"from", {0, kLightHeight, 0}}, {"to", {0, -1, 0}}, {"coneangle", {0.87f}}, {"samples", {1}}};
    spot.string_params = {{"shadowname", "spot.tex"}};
    render::RenderOptions o = top_view(128);
    o.shadow_maps = &maps;
    // A texel is 2 tan(50 deg) 5 / 512 = 0.023 units on the ground: a margin of three.
    render::RenderStats stats;
    render::Image img = render_with(gather, {spot}, o, &stats);
    EXPECT_TRUE(stats.warnings.empty());
    int checked = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            float r;
            // Inside the cone (its edge is at 5 tan(0.87) = 5.9, beyond the view) and off the edge.
            if (!ground_radius(o, x, y, r) || std::fabs(r - kShadowRadius) < 0.07f) continue;
            const float got = img.rgb[static_cast<size_t>((y * o.width + x) * 3)];
            if (r < kShadowRadius) EXPECT_EQ(got, 0.0f) << x << "," << y << " r " << r;
            else EXPECT_GT(got, 0.0f) << x << "," << y << " r " << r;
            ++checked;
        }
    EXPECT_GT(checked, 5000);
}

TEST(ShadowMap, ShadowpointPicksTheMapOfEachDirection) {
    // Six 90-degree maps from a point light off to one side, one along each axis of the shader
    // (world) space. The ground in view lies partly within 45 degrees of straight down from the
    // light (the -y map) and partly farther out (the -x and +-z maps); a point looked up in any
    // other map is outside it and lit, so a wrong choice leaves part of the shadow out. The
    // shadow is where the segment from the ground point to the light passes within 1 of the
    // sphere's centre.
    MemoryMaps maps;
    const char* names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    const Vec3 axes[6] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
    const Vec3 light(2, 3, 0.5f);
    render::ShaderInstance point = compile_file(kShaders + "shadowpoint.sl");
    point.params = {{"from", {light.x, light.y, light.z}}, {"intensity", {20}}, {"samples", {1}}};
    std::string err;
    for (int k = 0; k < 6; ++k) {
        render::ShadowCamera cam;
        cam.from = light;
        cam.to = light + axes[k];
        cam.fov = 95;  // a little over 90, so that a footprint at a face's edge stays in its map
        ASSERT_TRUE(render::render_depth_map(render::Object::SpherePlane, cam, 512, 512, maps.maps[names[k]], err)) << err;
        point.string_params.push_back({std::string("sf") + names[k], names[k]});
    }
    auto inside = [&](const Vec3& p) {
        const Vec3 d = light - p;
        const float t = std::clamp(-rsl::dot(p, d) / rsl::dot(d, d), 0.0f, 1.0f);
        return rsl::length(p + d * t) - 1.0f;
    };
    render::ShaderInstance gather = compile_text("gather.sl", kGather);
    render::RenderOptions o = top_view(128);
    o.shadow_maps = &maps;
    render::RenderStats stats;
    render::Image img = render_with(gather, {point}, o, &stats);
    EXPECT_TRUE(stats.warnings.empty());
    SCOPED_TRACE("six maps");
    // A texel is at most 2 * 6 / 512 = 0.025 units on the ground in view: a margin of three.
    expect_shadow_where(img, o, inside, 0.08f);
    // With "raytrace" for every face, the same shadow, exactly at its edge.
    for (auto& [name, value] : point.string_params) value = "raytrace";
    SCOPED_TRACE("raytrace");
    expect_shadow_where(render_with(gather, {point}, o), o, inside, 0.01f);
}

TEST(Occlusion, AnOpenSquareIsNotOccluded) {
    render::Scene scene(render::Object::Plane);
    OcclusionOptions o;
    o.samples = 256;
    for (float x : {-0.9f, 0.0f, 0.5f})
        EXPECT_EQ(scene.occlusion(Vec3(x, 0.3f, 0), Vec3(0, 0, -1), o, [](const Vec3&) {}), 0.0f);
}

TEST(Occlusion, MatchesTheClosedFormOfASphereAboveAGroundPoint) {
    // A sphere of angular radius a whose centre is at angle b from the normal, wholly above the
    // horizon, hides sin^2(a) cos(b) of the cosine-weighted hemisphere. From a ground point at
    // distance x from the contact point, the centre is D = sqrt(x^2 + 1) away: sin(a) = 1/D,
    // cos(b) = 1/D, so the occlusion is 1/D^3 (the sphere just touches the horizon).
    render::Scene scene(render::Object::SpherePlane);
    OcclusionOptions o;
    o.samples = 4096;
    for (float x : {0.5f, 1.0f, 1.5f, 2.0f, 3.0f}) {
        const float D = std::sqrt(x * x + 1);
        const float want = 1 / (D * D * D);
        const float got = scene.occlusion(Vec3(x, -1, 0.0f), Vec3(0, 1, 0), o, [](const Vec3&) {});
        // Binomial error sqrt(p (1-p) / n) is under 0.008; stratification only lowers it.
        EXPECT_NEAR(got, want, 0.01f) << "at x = " << x;
    }
    // At the contact point nearly everything above is the sphere.
    EXPECT_GT(scene.occlusion(Vec3(0.01f, -1, 0), Vec3(0, 1, 0), o, [](const Vec3&) {}), 0.98f);
    // maxdist: the sphere is D - 1 = 1.24 from the point at x = 2, so within 1 nothing is hidden.
    o.maxdist = 1.0f;
    EXPECT_EQ(scene.occlusion(Vec3(2, -1, 0), Vec3(0, 1, 0), o, [](const Vec3&) {}), 0.0f);
}

TEST(Occlusion, TheShadersSeeOcclusionAndIndirectLightFromTheSameRays) {
    // indirectdiffuse under a constant white sky is what the open rays see: 1 - occlusion, per
    // point, with the same rays. Both are reproducible for any thread count.
    render::ShaderInstance s = compile_text(
        "ao.sl",
        "surface ao() { float o = occlusion(P, N, 64); color c = indirectdiffuse(P, N, \"samples\", 64); "
        "Ci = color(o, comp(c, 0), 1 - o - comp(c, 1)); }");
    render::RenderOptions o = top_view(64);
    o.background[0] = o.background[1] = o.background[2] = 1.0f;
    render::Image one = render_with(s, {}, o);
    o.threads = 3;
    render::Image three = render_with(s, {}, o);
    EXPECT_EQ(one.rgb, three.rgb);
    float near_contact = 0, far_out = 1;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            float r;
            const float* px = &one.rgb[static_cast<size_t>((y * o.width + x) * 3)];
            EXPECT_TRUE(std::isfinite(px[0]) && std::isfinite(px[1]));
            EXPECT_NEAR(px[2], 0.0f, 1e-6f);        // indirect = 1 - occlusion
            EXPECT_NEAR(px[0] + px[1], 1.0f, 1e-6f);
            if (!ground_radius(o, x, y, r)) continue;
            if (r > 1.15f && r < 1.3f) near_contact = std::max(near_contact, px[0]);
            if (r > 3.0f) far_out = std::min(far_out, px[0]);
        }
    // Ground points at radius 1.15 to 1.3 (the nearest the camera sees past the sphere) have 1/D^3
    // = 0.29 to 0.24 of their sky hidden, those beyond radius 3 less than 0.032.
    EXPECT_GT(near_contact, 0.2f);
    EXPECT_LT(far_out, 0.08f);
}
