// slrender --serve over HTTP: a real server on a free port, good requests and hostile ones.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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

// A running slrender --serve on a port the system picks (--serve 0): its port and the token it
// printed, read from its output.
struct Server {
    mortar::test::TempDir dir;
    pid_t pid = -1;
    int port = 0;
    std::string token;
    double startup_ms = 0;

    void start(std::vector<std::string> args) {
        args.insert(args.begin(), {kBin + "/slrender", "--serve", "0", "--threads", "2"});
        pid = mortar::test::spawn(args, dir.file("out"), dir.file("err"));
        auto t0 = std::chrono::steady_clock::now();
        static const std::regex kListening(R"(preview at http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+) )");
        while (pid > 0 && std::chrono::steady_clock::now() - t0 < mortar::test::kHangGuard) {
            std::smatch m;
            std::string text = slurp(dir.file("out"));
            if (std::regex_search(text, m, kListening)) {
                port = std::stoi(m[1]);
                token = m[2];
                startup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
                return;
            }
            if (waitpid(pid, nullptr, WNOHANG) == pid) {
                pid = -1;
                return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }
    ~Server() {
        if (pid > 0) {
            kill(pid, SIGTERM);
            waitpid(pid, nullptr, 0);
        }
    }
    std::string failure() const {
        return "slrender --serve 0 did not announce its port and token; stderr:\n" + slurp(dir.file("err"));
    }

    /// A client that sends the token with every request (as the page does), or none.
    httplib::Client client(bool with_token = true) const {
        httplib::Client c("127.0.0.1", port);
        c.set_read_timeout(30, 0);
        if (with_token) c.set_default_headers({{"X-Mortar-Token", token}});
        return c;
    }
    json render(const json& body, int* status = nullptr) const {
        auto res = client().Post("/api/render", body.dump(), "application/json");
        if (!res) return json();
        if (status) *status = res->status;
        return json::parse(res->body, nullptr, false);
    }
    json start_answer() const {
        auto res = client().Get("/api/start");
        return res ? json::parse(res->body, nullptr, false) : json();
    }
};

// One server for most of the suite: the brick, no folders, slrender's default scene.
class Serve : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        s_server = new Server;
        s_server->start({});
    }
    static void TearDownTestSuite() {
        delete s_server;
        s_server = nullptr;
    }
    void SetUp() override {
        ASSERT_GT(s_server->pid, 0) << "cannot start slrender";
        ASSERT_GT(s_server->port, 0) << s_server->failure();
    }

    static httplib::Client client(bool with_token = true) { return s_server->client(with_token); }
    static json render(const json& body, int* status = nullptr) { return s_server->render(body, status); }
    static std::string brick() {
        json s = s_server->start_answer();
        return s.is_object() ? s["source"].get<std::string>() : "";
    }

    static inline Server* s_server = nullptr;
};

TEST_F(Serve, ServesThePageAndItsFiles) {
    std::printf("slrender --serve answered %.0f ms after it was started\n", s_server->startup_ms);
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
    EXPECT_EQ(ka["control"], "slider");  // its default is 1, but its name does not say it is a switch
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

TEST_F(Serve, AZeroOrOneFloatIsACheckboxOnlyWhenItsNameSaysSwitch) {
    // The rule (docs/preview.md): the first word is use, do, enable, ..., or the last is on, off,
    // flag, ...; words split at '_' and at a lower-to-upper-case change.
    const std::vector<std::pair<std::string, bool>> names = {
        {"Ka", false},         {"Kd", false},        {"Ks", false},         {"roughness", false},
        {"user", false},       {"onion", false},     {"doom", false},       {"island", false},
        {"useBump", true},     {"use_noise", true},  {"doMortar", true},    {"enable", true},
        {"showGrid", true},    {"is_metal", true},   {"hasMap", true},      {"invertNormal", true},
        {"shadows_on", true},  {"ShadowsOn", true},  {"glow_off", true},    {"clampFlag", true},
        {"USE_AO", true},      {"mirrorEnabled", true}, {"noShadows", true}, {"Kon", false}};
    std::string params, body;
    for (size_t k = 0; k < names.size(); ++k) {
        params += (k ? "; " : "") + std::string("float ") + names[k].first + " = " + (k % 2 ? "1" : "0");
        body += (k ? " + " : "") + names[k].first;
    }
    // A value of 0.5 is a slider whatever the name, and so is anything but a float.
    params += "; float useHalf = 0.5; color showColour = 1";
    json a = render({{"source", "surface switches(" + params + ") {\n    Ci = " + body + " + useHalf;\n}\n"},
                     {"width", 8}, {"height", 8}});
    ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
    std::map<std::string, std::string> control;
    for (const json& j : a["params"]) control[j["name"]] = j["control"];
    for (const auto& [name, is_switch] : names)
        EXPECT_EQ(control[name], is_switch ? "checkbox" : "slider") << name;
    EXPECT_EQ(control["useHalf"], "slider");
    EXPECT_EQ(control["showColour"], "color");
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
    EXPECT_EQ(kill(s_server->pid, 0), 0);
}

TEST_F(Serve, TheApiAnswersOnlyWithTheTokenItPrinted) {
    const std::string token = s_server->token;
    ASSERT_EQ(token.size(), 2 * ServeLimits::kTokenBytes);  // 128 bits in hex
    std::string wrong = token;
    wrong[5] = wrong[5] == '0' ? '1' : '0';
    const std::string body = json({{"source", "surface s() { Ci = 1; }"}, {"width", 8}, {"height", 8}}).dump();
    auto bare = client(false);
    struct Case {
        const char* what;
        httplib::Result res;
        int status;
    };
    std::vector<Case> cases;
    cases.push_back({"no token, start", bare.Get("/api/start"), 403});
    cases.push_back({"no token, render", bare.Post("/api/render", body, "application/json"), 403});
    cases.push_back({"no token, example", bare.Get("/api/example/brick"), 403});
    cases.push_back({"no token, unknown route", bare.Get("/api/nothing"), 403});
    cases.push_back({"no token, encoded route", bare.Get("/%61pi/start"), 403});
    cases.push_back({"empty token", bare.Get("/api/start?token="), 403});
    cases.push_back({"empty header", bare.Get("/api/start", httplib::Headers{{"X-Mortar-Token", ""}}), 403});
    cases.push_back({"one digit wrong", bare.Get("/api/start?token=" + wrong), 403});
    cases.push_back({"one digit wrong, header", bare.Get("/api/start", httplib::Headers{{"X-Mortar-Token", wrong}}), 403});
    cases.push_back({"upper-case digits", bare.Get("/api/start?token=" + [&] {
                         std::string u = token;
                         for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                         return u;
                     }()), 403});
    cases.push_back({"too short", bare.Get("/api/start?token=" + token.substr(0, token.size() - 1)), 403});
    cases.push_back({"one digit too many", bare.Get("/api/start?token=" + token + "0"), 403});
    cases.push_back({"token twice over", bare.Get("/api/start?token=" + token + token), 403});
    cases.push_back({"4 KiB header", bare.Get("/api/start", httplib::Headers{{"X-Mortar-Token", token + std::string(4096, 'a')}}), 403});
    cases.push_back({"right query, wrong header",
                     bare.Get("/api/start?token=" + token, httplib::Headers{{"X-Mortar-Token", wrong}}), 403});
    cases.push_back({"right header, wrong query",
                     bare.Get("/api/start?token=" + wrong, httplib::Headers{{"X-Mortar-Token", token}}), 403});
    cases.push_back({"right and wrong query", bare.Get("/api/start?token=" + token + "&token=" + wrong), 403});
    cases.push_back({"another parameter's name", bare.Get("/api/start?tok=" + token), 403});
    cases.push_back({"query", bare.Get("/api/start?token=" + token), 200});
    cases.push_back({"header", bare.Get("/api/start", httplib::Headers{{"X-Mortar-Token", token}}), 200});
    cases.push_back({"both", bare.Get("/api/start?token=" + token, httplib::Headers{{"X-Mortar-Token", token}}), 200});
    cases.push_back({"query, render", bare.Post("/api/render?token=" + token, body, "application/json"), 200});
    cases.push_back({"header, example", bare.Get("/api/example/wood", httplib::Headers{{"X-Mortar-Token", token}}), 200});
    // The page's files hold nothing of the owner's: the page must load to read its token.
    cases.push_back({"the page", bare.Get("/"), 200});
    cases.push_back({"the script", bare.Get("/app.js"), 200});
    for (const Case& k : cases) {
        ASSERT_TRUE(k.res) << k.what << ": no answer (" << httplib::to_string(k.res.error()) << ")";
        EXPECT_EQ(k.res->status, k.status) << k.what << ": " << k.res->body.substr(0, 200);
        if (k.status == 403) {
            json e = json::parse(k.res->body, nullptr, false);
            ASSERT_TRUE(e.is_object() && e.contains("error")) << k.what;
            EXPECT_NE(e["error"].get<std::string>().find("token"), std::string::npos) << k.what;
            EXPECT_EQ(k.res->body.find("surface"), std::string::npos) << k.what << " leaks a shader";
        }
    }
    // The answer with the token is the real one.
    auto res = bare.Get("/api/start?token=" + token);
    ASSERT_TRUE(res);
    EXPECT_NE(json::parse(res->body)["source"].get<std::string>().find("surface brick"), std::string::npos);
}

TEST_F(Serve, TheProfileComesOnlyWithTheTokenAndCountsTheEditorsLines) {
    // The plane in an 8 x 8 image, one grid: from the default camera (0, 0, -4.7), fov 30 degrees,
    // pixel column i looks at x = 4.7 tan(15) (2 (i + 0.5) / 8 - 1), inside [-1, 1] for columns
    // 1 to 6, so 6 x 6 = 36 lanes run; line 5 is the body of a loop that runs four times.
    const std::string src = "surface s()\n{\n    float i, x = 0;\n    for (i = 0; i < 4; i += 1)\n"
                            "        x += noise(P * i);\n    Ci = x;\n}\n";
    const json body = {{"source", src}, {"width", 8}, {"height", 8}, {"object", "plane"}, {"profile", true}};
    // Without the token, or with a wrong one, no profile (nor anything else) comes back.
    std::string wrong = s_server->token;
    wrong[0] = wrong[0] == 'a' ? 'b' : 'a';
    for (const httplib::Headers& h : {httplib::Headers{}, httplib::Headers{{"X-Mortar-Token", wrong}}}) {
        auto res = client(false).Post("/api/render", h, body.dump(), "application/json");
        ASSERT_TRUE(res);
        EXPECT_EQ(res->status, 403);
        EXPECT_EQ(res->body.find("profile"), std::string::npos) << res->body;
        EXPECT_EQ(res->body.find("lines"), std::string::npos) << res->body;
    }
    int status = 0;
    json a = render(body, &status);
    ASSERT_EQ(status, 200);
    ASSERT_TRUE(a["ok"].get<bool>()) << a.dump();
    ASSERT_TRUE(a.contains("profile")) << a.dump();
    const json& p = a["profile"];
    double shares = 0;
    const json* noise_line = nullptr;
    for (const json& l : p["lines"]) {
        shares += l["share"].get<double>();
        if (l["file"] == a["file"] && l["line"] == 5) noise_line = &l;
    }
    EXPECT_NEAR(shares, 1.0, 1e-9);
    ASSERT_NE(noise_line, nullptr) << p.dump();
    // Line 5 is MULTF, CALL noise, ADD: 3 instructions, 4 times, over 36 lanes.
    EXPECT_EQ(a["samples"], 36);
    EXPECT_EQ((*noise_line)["instructions"], 12);
    EXPECT_EQ((*noise_line)["lanes"], 12 * 36);
    EXPECT_EQ((*noise_line)["builtins"][0]["name"], "noise");
    EXPECT_EQ(p["grids"], 1);
    // Without asking, there is no profile.
    json plain = body;
    plain.erase("profile");
    json b = render(plain);
    EXPECT_TRUE(b["ok"].get<bool>());
    EXPECT_FALSE(b.contains("profile"));
    // 'profile' must be a boolean.
    json bad = body;
    bad["profile"] = "yes";
    render(bad, &status);
    EXPECT_EQ(status, 400);
}

TEST_F(Serve, EachStartMakesANewToken) {
    Server other;
    other.start({});
    ASSERT_GT(other.port, 0) << other.failure();
    EXPECT_EQ(other.token.size(), s_server->token.size());
    EXPECT_NE(other.token, s_server->token);
    // Neither server takes the other's token.
    auto res = other.client(false).Get("/api/start", httplib::Headers{{"X-Mortar-Token", s_server->token}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 403);
}

TEST_F(Serve, WithoutFoldersThePageReadsNoFile) {
    // The brick is served from memory: no folder is readable, so an include names that.
    json a = render({{"source", "#include \"/etc/passwd\"\nsurface s() { Ci = 1; }\n"}});
    ASSERT_FALSE(a["diagnostics"].empty()) << a.dump();
    EXPECT_EQ(a["diagnostics"][0]["message"],
              "#include \"/etc/passwd\": outside the folders this preview may read (it may read none: serve a .sl "
              "file or give -I DIR)");
    EXPECT_EQ(a.dump().find("root"), std::string::npos) << a.dump();
    json b = render({{"source", "#include \"brick.sl\"\nsurface s() { Ci = 1; }\n"}});
    ASSERT_FALSE(b["diagnostics"].empty());
    EXPECT_NE(b["diagnostics"][0]["message"].get<std::string>().find("outside the folders"), std::string::npos);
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

// 8-bit sRGB of a linear value, as the preview's PNGs hold it.
int srgb8(double linear) {
    double v = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    return static_cast<int>(std::lround(255 * v));
}

// A constant-colour PNG of w x h pixels.
bool write_png(const std::string& path, int w, int h, unsigned char r, unsigned char g, unsigned char b) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out || !out->open(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8))) return false;
    std::vector<unsigned char> px;
    for (int k = 0; k < w * h; ++k) px.insert(px.end(), {r, g, b});
    return out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close();
}

// A server that previews a file, with an -I folder, a folder outside both and the scene flags:
//   served/   main.sl, inc.h, sub/, tex.png (green), link.h -> outside/secret.h,
//             linkdir -> outside/, texlink.png -> outside/secret.png
//   lib/      libinc.h (the -I folder)
//   outside/  secret.h (its first word would be quoted if it were read), secret.png (red), sky.png
//   owner/    disp.sl, the --displacement shader
class ServeFolders : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        namespace fs = std::filesystem;
        s_server = new Server;
        const fs::path root = s_server->dir.path / "tree";
        for (const char* d : {"served/sub", "lib", "outside", "owner"}) fs::create_directories(root / d);
        auto write = [&](const char* name, const std::string& text) { std::ofstream(root / name) << text; };
        write("served/main.sl", "surface main() { Ci = 1; }\n");
        write("served/inc.h", "#define FROM_SERVED 0.25\n");
        write("lib/libinc.h", "#define FROM_LIB 0.5\n");
        write("outside/secret.h", "xyzzy_secret plugh\n");
        write("owner/disp.sl", "displacement disp(output varying float mark = 0; float level = 0) { mark = level; }\n");
        write_png((root / "served/tex.png").string(), 16, 16, 0, 255, 0);
        write_png((root / "outside/secret.png").string(), 16, 16, 255, 0, 0);
        write_png((root / "outside/sky.png").string(), 32, 16, 0, 0, 200);
        fs::create_symlink(root / "outside/secret.h", root / "served/link.h");
        fs::create_symlink("../outside", root / "served/linkdir");
        fs::create_symlink(root / "outside/secret.png", root / "served/texlink.png");
        s_root = new fs::path(root);
        s_server->start({(root / "served/main.sl").string(), "-I", (root / "lib").string(),
                         "--camera", "0", "0", "-20", "--look-at", "0.5", "0", "0", "--fov", "10",
                         "--light", "distantlight:from=1,0,0,to=0,0,0", "--environment", (root / "outside/sky.png").string(),
                         "--displacement", (root / "owner/disp.sl").string() + ":level=0.5"});
    }
    static void TearDownTestSuite() {
        delete s_server;
        delete s_root;
        s_server = nullptr;
    }
    void SetUp() override {
        ASSERT_GT(s_server->port, 0) << s_server->failure();
    }
    // The answer for a shader that includes `name`.
    static json include(const std::string& name, const std::string& body = "Ci = 1;") {
        return s_server->render({{"source", "#include \"" + name + "\"\nsurface s() { " + body + " }\n"},
                                 {"width", 8}, {"height", 8}});
    }
    static std::string first_message(const json& a) {
        return a.is_object() && !a["diagnostics"].empty() ? a["diagnostics"][0]["message"].get<std::string>() : "";
    }

    static inline Server* s_server = nullptr;
    static inline std::filesystem::path* s_root = nullptr;
};

TEST_F(ServeFolders, IncludesFromTheServedAndTheIncludeFoldersWork) {
    json a = include("inc.h", "Ci = FROM_SERVED;");
    EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
    json b = include("libinc.h", "Ci = FROM_LIB;");
    EXPECT_TRUE(b["ok"].get<bool>()) << b.dump();
    // `..` that stays inside is fine.
    json c = include("sub/../inc.h", "Ci = FROM_SERVED;");
    EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
    json d = include("../lib/libinc.h", "Ci = FROM_LIB;");
    EXPECT_TRUE(d["ok"].get<bool>()) << d.dump();
    // A file that is in none of them is simply not found.
    EXPECT_EQ(first_message(include("missing.h")), "'missing.h' file not found");
}

TEST_F(ServeFolders, IncludesOutsideTheFoldersAreRefusedWithoutBeingRead) {
    const std::string secret = (*s_root / "outside/secret.h").string();
    const std::string outside = "outside the folders this preview may read";
    struct Case {
        std::string name, message;
    };
    const std::vector<Case> cases = {
        {"/etc/passwd", "#include \"/etc/passwd\": " + outside},
        {secret, "#include \"" + secret + "\": " + outside},
        // Absolute even where it points inside: names are relative to the folders.
        {(*s_root / "served/inc.h").string(), "#include \"" + (*s_root / "served/inc.h").string() + "\": " + outside},
        {"../outside/secret.h", "#include \"../outside/secret.h\": " + outside},
        {"sub/../../outside/secret.h", "#include \"sub/../../outside/secret.h\": " + outside},
        {"../../../../../../../../../etc/passwd", "#include \"../../../../../../../../../etc/passwd\": " + outside},
        {"link.h", "#include \"link.h\": " + outside},                        // a symlink pointing out
        {"linkdir/secret.h", "#include \"linkdir/secret.h\": " + outside},    // through a linked folder
        {"%2e%2e/outside/secret.h", "'%2e%2e/outside/secret.h' file not found"},  // no URL decoding here
    };
    for (const Case& k : cases) {
        json a = include(k.name);
        ASSERT_TRUE(a.is_object()) << k.name;
        EXPECT_FALSE(a["ok"].get<bool>()) << k.name;
        EXPECT_EQ(first_message(a), k.message) << k.name;
        EXPECT_EQ(a["diagnostics"][0]["line"], 1) << k.name;
        EXPECT_EQ(a.dump().find("xyzzy"), std::string::npos) << k.name << ": " << a.dump();
        EXPECT_EQ(a.dump().find("root:"), std::string::npos) << k.name;
    }
    // A NUL in the name, where a path would be cut short by the system.
    json n = s_server->render({{"source", std::string("#include \"inc.h\0/../../outside/secret.h\"\nsurface s() { Ci = 1; }\n", 59)},
                               {"width", 8}, {"height", 8}});
    ASSERT_TRUE(n.is_object());
    EXPECT_FALSE(n["ok"].get<bool>()) << n.dump();
    EXPECT_EQ(n.dump().find("xyzzy"), std::string::npos) << n.dump();
    // Through a macro, the same.
    json m = s_server->render({{"source", "#define SECRET \"../outside/secret.h\"\n#include SECRET\nsurface s() { Ci = 1; }\n"},
                               {"width", 8}, {"height", 8}});
    EXPECT_EQ(first_message(m), "#include \"../outside/secret.h\": " + outside);
}

TEST_F(ServeFolders, TextureNamesAreConfinedToo) {
    const std::string src = "surface t(string map = \"\") { Ci = color texture(map, s, t); }\n";
    // The sphere's centre is at pixel (91, 128) of this server's camera (see TheSceneIsTheOneAskedFor).
    auto centre = [&](const std::string& map, json* answer = nullptr) {
        json a = s_server->render({{"source", src}, {"params", {{"map", map}}}, {"width", 256}, {"height", 256}});
        if (answer) *answer = a;
        Decoded img;
        if (!decode(a, img)) return std::vector<int>{-1, -1, -1};
        const size_t at = (128 * 256 + 91) * 3;
        return std::vector<int>{img.pixels[at], img.pixels[at + 1], img.pixels[at + 2]};
    };
    json a;
    EXPECT_EQ(centre("tex.png", &a), (std::vector<int>{0, 255, 0})) << a.dump().substr(0, 400);
    EXPECT_TRUE(a["warnings"].empty()) << a["warnings"].dump();
    const std::string outside = "outside the folders this preview may read";
    const std::vector<std::pair<std::string, std::string>> refused = {
        {(*s_root / "outside/secret.png").string(), outside},
        {(*s_root / "served/tex.png").string(), outside},  // absolute names are refused outright
        {"../outside/secret.png", outside},
        {"texlink.png", outside},
        {"linkdir/secret.png", outside},
        {"%2e%2e/outside/secret.png", "no such file in the folders this preview may read"},
        {std::string("tex.png\0/../../outside/secret.png", 33), "a file name cannot hold a NUL character"},
    };
    for (const auto& [map, why] : refused) {
        json r;
        // The fill value, black: the red secret is never read.
        EXPECT_EQ(centre(map, &r), (std::vector<int>{0, 0, 0})) << map;
        ASSERT_TRUE(r.is_object() && r["ok"].get<bool>()) << map << ": " << r.dump().substr(0, 400);
        ASSERT_EQ(r["warnings"].size(), 1u) << map << ": " << r["warnings"].dump();
        EXPECT_NE(r["warnings"][0].get<std::string>().find(why), std::string::npos) << r["warnings"][0];
    }
    // The owner's --environment file is outside the folders, and the page's shader still sees the
    // sky through "raytrace" but not the file by its name.
    json e = s_server->render({{"source", "surface e() { Ci = color environment(\"../outside/sky.png\", vector(0, 0, 1)); }"},
                               {"width", 8}, {"height", 8}});
    ASSERT_TRUE(e["ok"].get<bool>());
    ASSERT_EQ(e["warnings"].size(), 1u);
    EXPECT_NE(e["warnings"][0].get<std::string>().find(outside), std::string::npos);
}

TEST_F(ServeFolders, TheSceneIsTheOneAskedFor) {
    json s = s_server->start_answer();
    ASSERT_TRUE(s.is_object());
    EXPECT_EQ(s["file"], "main.sl");
    EXPECT_EQ(s["scene"]["lights"], json({"distantlight"}));
    EXPECT_EQ(s["scene"]["displacement"], "disp");
    EXPECT_EQ(s["scene"]["camera"], json({0.0, 0.0, -20.0}));
    EXPECT_EQ(s["scene"]["look_at"], json({0.5, 0.0, 0.0}));
    EXPECT_EQ(s["scene"]["fov"], 10.0);
    EXPECT_EQ(s["scene"]["folders"], json({std::filesystem::canonical(*s_root / "served").string(),
                                           std::filesystem::canonical(*s_root / "lib").string()}));
    // Red: what the displacement shader passes on (its level, 0.5, from --displacement). Green:
    // diffuse light from the one --light, from +x (world +x is screen right).
    json a = s_server->render({{"source", "surface probe() {\n    float m = 0;\n    displacement(\"mark\", m);\n"
                                          "    Ci = color(m, 0, 0) + color(0, 1, 0) * diffuse(faceforward(normalize(N), I));\n}\n"},
                               {"width", 256}, {"height", 256}});
    Decoded img;
    ASSERT_TRUE(decode(a, img)) << a.dump().substr(0, 400);
    auto px = [&](int x, int y) {
        const size_t at = (static_cast<size_t>(y) * 256 + static_cast<size_t>(x)) * 3;
        return std::vector<int>{img.pixels[at], img.pixels[at + 1], img.pixels[at + 2]};
    };
    // From (0, 0, -20) looking at (0.5, 0, 0) with a 10 degree field, the unit sphere's centre is
    // 20 tan(atan(0.5/20)) / (20 tan 5deg) = 0.2857 of the half-width left of the middle, pixel
    // 91.4, and its radius tan(asin(1/20)) / tan(5deg) x 128 = 73.2 pixels: x from 18 to 165 on
    // the middle row. The default camera (0, 0, -4.7), 30 degrees, would cover 24 to 232.
    const int red = srgb8(0.5);
    for (int x : {40, 91, 150}) EXPECT_NEAR(px(x, 128)[0], red, 1) << "x " << x << " is on the sphere";
    for (int x : {5, 185, 240}) EXPECT_EQ(px(x, 128)[0], 0) << "x " << x << " is off the sphere";
    // Lit from the right only: the left part is black (no ambient light from the default rig).
    EXPECT_EQ(px(40, 128)[1], 0);
    EXPECT_GT(px(150, 128)[1], 150);
    // Off the sphere: the --environment sky, a constant (0, 0, 200/255).
    for (auto [x, y] : {std::pair{0, 0}, std::pair{255, 255}, std::pair{240, 128}}) {
        EXPECT_EQ(px(x, y)[0], 0);
        EXPECT_EQ(px(x, y)[1], 0);
        EXPECT_NEAR(px(x, y)[2], srgb8(200.0 / 255.0), 1) << x << "," << y;
    }
}

TEST(ServeFlags, ABadSceneFlagIsAUsageError) {
    struct Case {
        std::string flags, message;
    };
    const std::vector<Case> cases = {
        {"--light nosuchlight", "error: --light nosuchlight:"},
        {"--light matte", "error: --light matte: 'matte' is a surface shader, not a light"},
        {"--displacement plastic", "error: --displacement plastic: 'plastic' is a surface shader, not a displacement shader"},
        {"--light distantlight:nosuch=1", "error: --light distantlight:nosuch=1: shader 'distantlight' has no parameter 'nosuch'"},
        {"--environment /nonexistent/sky.exr", "error: --environment /nonexistent/sky.exr: no such file"},
    };
    for (const Case& k : cases) {
        std::string out, err;
        // Refused before the server starts, so the command ends by itself (`timeout` only guards
        // against a server that started after all).
        const std::string guard = "timeout " + std::to_string(mortar::test::kHangGuard.count()) + " ";
        EXPECT_EQ(mortar::test::run(guard + kBin + "/slrender --serve 0 " + k.flags, &out, &err), 2) << k.flags << ": " << err;
        EXPECT_NE(err.find(k.message), std::string::npos) << k.flags << ": " << err;
        EXPECT_EQ(out.find("preview at"), std::string::npos) << k.flags;
    }
}

TEST_F(Serve, SigtermStopsItAsTheSignalWould) {
    const pid_t pid = s_server->pid;
    ASSERT_EQ(kill(pid, SIGTERM), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    s_server->pid = -1;
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
    EXPECT_NE(slurp(s_server->dir.file("err")).find("slrender: stopped by SIGTERM; preview stopped"), std::string::npos);
}

}  // namespace
