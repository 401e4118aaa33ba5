// slrender --serve over HTTP: a real server on a free port, good requests and hostile ones.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <regex>
#include <thread>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "tests/test_util.h"
#include "tools/serve.h"


namespace {

using nlohmann::json;
using mortar::tools::ServeLimits;

using mortar::test::slurp;

const std::string kBin = MORTAR_BIN_DIR;

std::vector<unsigned char> unbase64(const std::string& s) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        return c == '+' ? 62 : c == '/' ? 63 : -1;
    };
    std::vector<unsigned char> out;
    uint32_t bits = 0;
    int count = 0;
    for (char c : s) {
        int v = value(c);
        if (v < 0) continue;
        bits = (bits << 6) | static_cast<uint32_t>(v);
        count += 6;
        if (count >= 8) {
            count -= 8;
            out.push_back(static_cast<unsigned char>((bits >> count) & 0xff));
        }
    }
    return out;
}

struct Decoded {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> pixels;
};

// The PNG from an answer, read back through OpenImageIO from memory.
bool decode(const json& answer, Decoded& out) {
    if (!answer.contains("image")) return false;
    std::vector<unsigned char> png = unbase64(answer["image"].get<std::string>());
    OIIO::Filesystem::IOMemReader mem(png.data(), png.size());
    auto in = OIIO::ImageInput::open("answer.png", nullptr, &mem);
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    out.width = spec.width;
    out.height = spec.height;
    out.channels = spec.nchannels;
    out.pixels.resize(static_cast<size_t>(out.width) * out.height * out.channels);
    return in->read_image(0, 0, 0, out.channels, OIIO::TypeDesc::UINT8, out.pixels.data());
}

// One server for the whole suite, on a port the system picks (--serve 0).
class Serve : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_dir = new mortar::test::TempDir;
        std::string out = s_dir->file("out"), err = s_dir->file("err");
        s_pid = mortar::test::spawn({kBin + "/slrender", "--serve", "0", "--threads", "2"}, out, err);
        auto start = std::chrono::steady_clock::now();
        static const std::regex kListening(R"(preview at http://127\.0\.0\.1:(\d+)/)");
        while (s_pid > 0 && std::chrono::steady_clock::now() - start < mortar::test::kHangGuard) {
            std::smatch m;
            std::string text = slurp(out);
            if (std::regex_search(text, m, kListening)) {
                s_port = std::stoi(m[1]);
                s_startup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }
    static void TearDownTestSuite() {
        if (s_pid > 0) {
            kill(s_pid, SIGTERM);
            waitpid(s_pid, nullptr, 0);
        }
        delete s_dir;
    }
    void SetUp() override {
        ASSERT_GT(s_pid, 0) << "cannot start slrender";
        ASSERT_GT(s_port, 0) << "slrender --serve 0 did not announce its port; stderr:\n" << slurp(s_dir->file("err"));
    }

    static httplib::Client client() {
        httplib::Client c("127.0.0.1", s_port);
        c.set_read_timeout(30, 0);
        return c;
    }
    static json render(const json& body, int* status = nullptr) {
        auto res = client().Post("/api/render", body.dump(), "application/json");
        if (!res) return json();
        if (status) *status = res->status;
        return json::parse(res->body, nullptr, false);
    }
    static std::string brick() {
        auto res = client().Get("/api/start");
        return res ? json::parse(res->body)["source"].get<std::string>() : "";
    }

    static inline mortar::test::TempDir* s_dir = nullptr;
    static inline pid_t s_pid = -1;
    static inline int s_port = 0;
    static inline double s_startup_ms = 0;
};

TEST_F(Serve, ServesThePageAndItsFiles) {
    std::printf("slrender --serve answered %.0f ms after it was started\n", s_startup_ms);
    auto c = client();
    auto page = c.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
    EXPECT_NE(page->body.find("<textarea"), std::string::npos);
    for (const char* file : {"/app.js", "/style.css", "/index.html"}) {
        auto res = c.Get(file);
        ASSERT_TRUE(res) << file;
        EXPECT_EQ(res->status, 200) << file;
        EXPECT_FALSE(res->body.empty()) << file;
    }
    auto start = c.Get("/api/start");
    ASSERT_TRUE(start);
    json s = json::parse(start->body);
    EXPECT_EQ(s["file"], "brick.sl");
    EXPECT_NE(s["source"].get<std::string>().find("surface brick"), std::string::npos);
    EXPECT_NE(std::find(s["examples"].begin(), s["examples"].end(), "marble"), s["examples"].end());
    EXPECT_EQ(std::find(s["examples"].begin(), s["examples"].end(), "distantlight"), s["examples"].end());
}

TEST_F(Serve, RendersAPngOfTheAskedSizeWithTheParameters) {
    json a = render({{"source", brick()}, {"width", 64}, {"height", 48}, {"spp", 1}});
    ASSERT_TRUE(a.is_object());
    ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
    Decoded img;
    ASSERT_TRUE(decode(a, img));
    EXPECT_EQ(img.width, 64);
    EXPECT_EQ(img.height, 48);
    EXPECT_EQ(img.channels, 3);
    EXPECT_TRUE(a["diagnostics"].empty());
    ASSERT_EQ(a["params"].size(), 4u);
    json ka = a["params"][0], cbrick = a["params"][2];
    EXPECT_EQ(ka["name"], "Ka");
    EXPECT_EQ(ka["type"], "float");
    EXPECT_EQ(ka["control"], "checkbox");  // its default is 1
    EXPECT_EQ(cbrick["name"], "Cbrick");
    EXPECT_EQ(cbrick["control"], "color");
    EXPECT_NEAR(cbrick["default"][1].get<double>(), 0.15, 1e-6);
}

TEST_F(Serve, AParameterChangesTheImage) {
    std::string src = brick();
    json base = {{"source", src}, {"width", 32}, {"height", 32}, {"object", "plane"}};
    json blue = base;
    blue["params"] = {{"Cbrick", {0.0, 0.0, 1.0}}, {"Cmortar", {0.0, 0.0, 1.0}}};
    Decoded a, b;
    ASSERT_TRUE(decode(render(base), a));
    ASSERT_TRUE(decode(render(blue), b));
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_NE(a.pixels, b.pixels);
    // The centre of the plane: reddish brick by default, blue with the new colours.
    size_t centre = (16 * 32 + 16) * 3;
    EXPECT_GT(a.pixels[centre], a.pixels[centre + 2]);
    EXPECT_LT(b.pixels[centre], b.pixels[centre + 2]);
    // One number for a colour stands for all three components.
    json grey = base;
    grey["params"] = {{"Cbrick", 1.0}};
    EXPECT_TRUE(render(grey)["ok"].get<bool>());
}

TEST_F(Serve, ControlsFollowTypesAndDefaults) {
    json a = render({{"source", "surface c(float freq = 4; float on = 0; float neg = -0.5; point centre = point(1, 2, 3);\n"
                                "          vector dir = vector(0, 1, 0); string map = \"\"; float weights[2] = {1, 2};) {\n"
                                "    Ci = color(freq * on + neg);\n}\n"},
                     {"width", 16}, {"height", 16}});
    ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
    std::map<std::string, json> p;
    for (const json& j : a["params"]) p[j["name"]] = j;
    EXPECT_EQ(p["freq"]["control"], "slider");
    EXPECT_EQ(p["freq"]["min"], 0.0);
    EXPECT_EQ(p["freq"]["max"], 16.0);
    EXPECT_EQ(p["on"]["control"], "checkbox");
    EXPECT_EQ(p["neg"]["control"], "slider");
    EXPECT_LT(p["neg"]["min"].get<double>(), -0.5);
    EXPECT_EQ(p["centre"]["control"], "triple");
    EXPECT_EQ(p["centre"]["default"], json({1.0, 2.0, 3.0}));
    EXPECT_EQ(p["dir"]["control"], "triple");
    EXPECT_EQ(p["map"]["control"], "text");
    EXPECT_EQ(p["weights"]["control"], "none");
    EXPECT_EQ(p["weights"]["length"], 2);
}

TEST_F(Serve, ControlsShowTheDeclaredDefaultNotWhatTheBodyAssigns) {
    json a = render({{"source", "surface d(float Kd = 0.5; color tint = color(0.25, 0.5, 0.75)) {\n"
                                "    Kd = Kd * 2; tint = 1;\n    Ci = Kd * tint;\n}\n"},
                     {"width", 16}, {"height", 16}});
    ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
    ASSERT_EQ(a["params"].size(), 2u);
    EXPECT_EQ(a["params"][0]["default"], 0.5);
    EXPECT_EQ(a["params"][0]["control"], "slider");  // not a checkbox for the body's 1
    EXPECT_EQ(a["params"][1]["default"], json({0.25, 0.5, 0.75}));
}

TEST_F(Serve, ABrokenShaderGivesDiagnosticsAtItsLine) {
    json a = render({{"source", "surface broken() {\n    float x = 1;\n    Ci = colr(x);\n}\n"}});
    ASSERT_TRUE(a.is_object());
    EXPECT_FALSE(a["ok"].get<bool>());
    EXPECT_FALSE(a.contains("image"));
    ASSERT_FALSE(a["diagnostics"].empty()) << a.dump();
    json d = a["diagnostics"][0];
    EXPECT_EQ(d["severity"], "error");
    EXPECT_EQ(d["line"], 3);
    EXPECT_EQ(d["column"], 10);
    EXPECT_NE(d["message"].get<std::string>().find("colr"), std::string::npos) << d.dump();
    // A syntax error too, and a shader of the wrong kind.
    json b = render({{"source", "surface s() {\n\n  Ci = 1\n}\n"}});
    ASSERT_FALSE(b["diagnostics"].empty());
    EXPECT_EQ(b["diagnostics"][0]["line"], 4);
    json c = render({{"source", "light l() { Cl = 1; }"}});
    EXPECT_FALSE(c["ok"].get<bool>());
    EXPECT_NE(c["diagnostics"][0]["message"].get<std::string>().find("light shader"), std::string::npos);
}

TEST_F(Serve, ARunawayShaderStopsAtItsBudgetAndNamesItsLine) {
    json a = render({{"source", "surface loop() {\n    float x = 0;\n    while (x >= 0) { x += s; }\n    Ci = x;\n}\n"},
                     {"width", 64}, {"height", 64}});
    ASSERT_TRUE(a.is_object());
    EXPECT_FALSE(a["ok"].get<bool>());
    EXPECT_NE(a["error"].get<std::string>().find("instruction budget"), std::string::npos) << a.dump();
    bool at_line = false;
    for (const json& d : a["diagnostics"]) at_line = at_line || d["line"] == 3;
    EXPECT_TRUE(at_line) << a["diagnostics"].dump();
}

TEST_F(Serve, BadRequestsGetA4xxWithAJsonError) {
    auto c = client();
    std::string huge(ServeLimits::kMaxBodyBytes + 10, ' ');
    std::string deep = std::string(200000, '[') + std::string(200000, ']');
    struct Case {
        const char* what;
        httplib::Result res;
    };
    std::vector<Case> cases;
    auto post = [&](const std::string& body, const char* type = "application/json") {
        return c.Post("/api/render", body, type);
    };
    cases.push_back({"malformed JSON", post("{\"source\": ")});
    cases.push_back({"not an object", post("[1, 2]")});
    cases.push_back({"deeply nested", post(deep)});
    cases.push_back({"no source", post("{\"width\": 64}")});
    cases.push_back({"source not a string", post("{\"source\": 3}")});
    cases.push_back({"huge body", post(huge)});
    cases.push_back({"wide", post(json({{"source", ""}, {"width", 100000}}).dump())});
    cases.push_back({"negative", post(json({{"source", ""}, {"height", -5}}).dump())});
    cases.push_back({"tiny", post(json({{"source", ""}, {"width", 2}}).dump())});
    cases.push_back({"zero samples", post(json({{"source", ""}, {"spp", 0}}).dump())});
    cases.push_back({"beyond 64 bits", post("{\"source\": \"\", \"width\": 99999999999999999999}")});
    cases.push_back({"fractional", post(json({{"source", ""}, {"width", 10.5}}).dump())});
    cases.push_back({"many samples", post(json({{"source", ""}, {"spp", 1000}}).dump())});
    cases.push_back({"unknown object", post(json({{"source", ""}, {"object", "teapot"}}).dump())});
    cases.push_back({"bad parameter value", post(json({{"source", ""}, {"params", {{"Ka", {{"x", 1}}}}}}).dump())});
    cases.push_back({"params not an object", post(json({{"source", ""}, {"params", 3}}).dump())});
    cases.push_back({"not JSON content", post("{\"source\": \"\"}", "text/plain")});
    cases.push_back({"traversal", c.Get("/../../etc/passwd")});
    cases.push_back({"encoded traversal", c.Get("/%2e%2e/%2e%2e/etc/passwd")});
    cases.push_back({"unknown file", c.Get("/secret.txt")});
    cases.push_back({"unknown route", c.Get("/api/nothing")});
    cases.push_back({"unknown example", c.Get("/api/example/nothing")});
    cases.push_back({"wrong method", c.Delete("/api/render")});
    cases.push_back({"foreign host", c.Get("/", httplib::Headers{{"Host", "attacker.example"}})});
    for (const Case& k : cases) {
        ASSERT_TRUE(k.res) << k.what << ": no answer (" << httplib::to_string(k.res.error()) << ")";
        EXPECT_GE(k.res->status, 400) << k.what;
        EXPECT_LT(k.res->status, 500) << k.what;
        json body = json::parse(k.res->body, nullptr, false);
        EXPECT_TRUE(body.is_object() && body.contains("error")) << k.what << ": " << k.res->body;
    }
    // Values that no longer fit the shader are skipped with a warning, not refused.
    json a = render({{"source", brick()}, {"width", 16}, {"height", 16},
                     {"params", {{"Ka", {1, 2}}, {"gone", 1}, {"Kd", true}}}});
    EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
    EXPECT_EQ(a["warnings"].size(), 2u) << a.dump();
    // And the server is still there.
    auto res = client().Get("/api/start");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
    EXPECT_EQ(kill(s_pid, 0), 0);
}

TEST_F(Serve, ConcurrentRequestsAreAllAnswered) {
    std::string src = brick();
    std::vector<std::thread> threads;
    std::vector<json> answers(6);
    for (size_t k = 0; k < answers.size(); ++k)
        threads.emplace_back([&, k] {
            answers[k] = render({{"source", src}, {"width", 128}, {"height", 128}, {"spp", 4},
                                 {"params", {{"Kd", 0.1 * static_cast<double>(k)}}}});
        });
    for (auto& t : threads) t.join();
    int rendered = 0;
    for (const json& a : answers) {
        ASSERT_TRUE(a.is_object());
        // Each is either rendered or replaced by a newer one; none fails otherwise.
        EXPECT_TRUE(a["ok"].get<bool>() || a["cancelled"].get<bool>()) << a.dump().substr(0, 300);
        rendered += a["ok"].get<bool>();
    }
    EXPECT_GE(rendered, 1);
}

TEST_F(Serve, SigtermStopsItAsTheSignalWould) {
    ASSERT_EQ(kill(s_pid, SIGTERM), 0);
    int status = 0;
    ASSERT_EQ(waitpid(s_pid, &status, 0), s_pid);
    s_pid = -1;
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
    EXPECT_NE(slurp(s_dir->file("err")).find("slrender: stopped by SIGTERM; preview stopped"), std::string::npos);
}

}  // namespace
