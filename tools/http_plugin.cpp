// libmortar_http.so: tools/http_plugin.h's server over cpp-httplib, opened by the preview only.
#include "tools/http_plugin.h"

#include <httplib.h>

namespace mortar::tools::http {

namespace {

class RequestOf final : public Request {
public:
    explicit RequestOf(const httplib::Request& r) : m_r(r) {}
    const std::string& path() const override { return m_r.path; }
    const std::string& body() const override { return m_r.body; }
    size_t header_count(const std::string& name) const override { return m_r.get_header_value_count(name.c_str()); }
    std::string header(const std::string& name, size_t k) const override { return m_r.get_header_value(name.c_str(), k); }
    size_t param_count(const std::string& name) const override { return m_r.get_param_value_count(name.c_str()); }
    std::string param(const std::string& name, size_t k) const override { return m_r.get_param_value(name.c_str(), k); }
    std::string match(size_t k) const override { return k < m_r.matches.size() ? m_r.matches[k].str() : std::string(); }

private:
    const httplib::Request& m_r;
};

class ResponseOf final : public Response {
public:
    explicit ResponseOf(httplib::Response& r) : m_r(r) {}
    int status() const override { return m_r.status; }
    void set_status(int status) override { m_r.status = status; }
    bool has_body() const override { return !m_r.body.empty(); }
    void set_content(const char* data, size_t size, const char* type) override { m_r.set_content(data, size, type); }

private:
    httplib::Response& m_r;
};

httplib::Server::Handler wrap(Handler h) {
    return [h = std::move(h)](const httplib::Request& req, httplib::Response& res) {
        RequestOf q(req);
        ResponseOf a(res);
        h(q, a);
    };
}

class HttplibServer final : public Server {
public:
    explicit HttplibServer(const Settings& s) {
        m_server.set_payload_max_length(s.max_body_bytes);
        m_server.set_read_timeout(s.read_timeout_s, 0);
        m_server.set_write_timeout(s.write_timeout_s, 0);
        m_server.set_keep_alive_timeout(s.keep_alive_s);
        httplib::Headers headers;
        for (const auto& [name, value] : s.default_headers) headers.emplace(name, value);
        m_server.set_default_headers(headers);
    }
    void get(const std::string& pattern, Handler h) override { m_server.Get(pattern, wrap(std::move(h))); }
    void post(const std::string& pattern, Handler h) override { m_server.Post(pattern, wrap(std::move(h))); }
    void pre_routing(PreRouting h) override {
        m_server.set_pre_routing_handler([h = std::move(h)](const httplib::Request& req, httplib::Response& res) {
            RequestOf q(req);
            ResponseOf a(res);
            return h(q, a) ? httplib::Server::HandlerResponse::Handled : httplib::Server::HandlerResponse::Unhandled;
        });
    }
    void on_error(Handler h) override { m_server.set_error_handler(wrap(std::move(h))); }
    void on_exception(ExceptionHandler h) override {
        m_server.set_exception_handler(
            [h = std::move(h)](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
                RequestOf q(req);
                ResponseOf a(res);
                h(q, a, ep);
            });
    }
    int bind(const std::string& host, int port) override {
        if (port == 0) return m_server.bind_to_any_port(host.c_str());
        return m_server.bind_to_port(host.c_str(), port) ? port : -1;
    }
    bool listen() override { return m_server.listen_after_bind(); }
    bool is_running() const override { return m_server.is_running(); }
    void stop() override { m_server.stop(); }

private:
    httplib::Server m_server;
};

Server* make_server(const Settings& s) { return new HttplibServer(s); }

const Plugin kPlugin{kPluginVersion, make_server};

}  // namespace

}  // namespace mortar::tools::http

extern "C" __attribute__((visibility("default"))) const mortar::tools::http::Plugin* mortar_http_plugin() {
    return &mortar::tools::http::kPlugin;
}
