// The interface between the live preview (serve.cpp) and libmortar_http.so, the plugin that holds
// cpp-httplib. Debian's cpp-httplib is built with OpenSSL and brotli, and its static initialiser
// sets up OpenSSL (reading openssl.cnf) in every process that links it; behind dlopen, only
// `slrender --serve` pays for that.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace mortar::tools::http {

/// The plugin's file name: looked for beside the program, then in ../lib from it.
inline constexpr const char* kPluginFile = "libmortar_http.so";
/// The plugin's one exported symbol, a function returning the Plugin table.
inline constexpr const char* kPluginEntry = "mortar_http_plugin";
/// Raised whenever the table or the types it passes change: a plugin from another build is refused.
inline constexpr int kPluginVersion = 1;

/// One request as the handlers see it. Header names compare without regard to case.
class Request {
public:
    virtual ~Request() = default;
    virtual const std::string& path() const = 0;
    virtual const std::string& body() const = 0;
    virtual size_t header_count(const std::string& name) const = 0;
    /// The k-th value of header `name` ("" if there is none).
    virtual std::string header(const std::string& name, size_t k = 0) const = 0;
    virtual size_t param_count(const std::string& name) const = 0;
    virtual std::string param(const std::string& name, size_t k = 0) const = 0;
    /// The route pattern's k-th group (0: the whole path).
    virtual std::string match(size_t k) const = 0;
};

class Response {
public:
    virtual ~Response() = default;
    virtual int status() const = 0;
    virtual void set_status(int status) = 0;
    virtual bool has_body() const = 0;
    virtual void set_content(const char* data, size_t size, const char* content_type) = 0;
};

using Handler = std::function<void(const Request&, Response&)>;
/// Runs before routing; true if it answered the request itself.
using PreRouting = std::function<bool(const Request&, Response&)>;
using ExceptionHandler = std::function<void(const Request&, Response&, std::exception_ptr)>;

struct Settings {
    size_t max_body_bytes = 0;
    int read_timeout_s = 5, write_timeout_s = 5, keep_alive_s = 5;
    std::vector<std::pair<std::string, std::string>> default_headers;
};

/// cpp-httplib's server, as much of it as the preview uses.
class Server {
public:
    virtual ~Server() = default;
    virtual void get(const std::string& pattern, Handler handler) = 0;
    virtual void post(const std::string& pattern, Handler handler) = 0;
    virtual void pre_routing(PreRouting handler) = 0;
    /// Called for every 4xx and 5xx answer, including those the library makes itself.
    virtual void on_error(Handler handler) = 0;
    virtual void on_exception(ExceptionHandler handler) = 0;
    /// Binds to `host`:`port` (0: a port the system picks); the port, or -1.
    virtual int bind(const std::string& host, int port) = 0;
    /// Serves until stop(); false if it stopped for another reason.
    virtual bool listen() = 0;
    virtual bool is_running() const = 0;
    virtual void stop() = 0;
};

struct Plugin {
    int version = kPluginVersion;
    Server* (*make_server)(const Settings& settings) = nullptr;
};

}  // namespace mortar::tools::http

extern "C" {
/// The plugin's entry point (kPluginEntry).
using MortarHttpPluginEntry = const mortar::tools::http::Plugin* (*)();
}
