#include "monitor/web_server.hpp"

#include <httplib.h>

#include <fmt/format.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "monitor/live_feed.hpp"
#include "monitor/recorded_runs.hpp"
#include "monitor/web_assets.hpp"
#include "runtime/stop_signal.hpp"

namespace tdswitch::monitor {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr const char* kTool = "tdswitch-monitor";

bool loopback(const std::string& address) {
  return address == "127.0.0.1" || address == "::1" || address == "localhost" || address.rfind("127.", 0) == 0;
}

bool same_token(const std::string& given, const std::string& expected) {
  // Compares every byte whatever the first difference: the answer's timing says nothing of the token.
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ expected[i % std::max<std::size_t>(1, expected.size())]);
  return diff == 0 && !expected.empty();
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + p.string() + " (install libjs-dygraphs)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Debian's cpp-httplib compresses application/json, application/javascript and text/* (brotli at
// its slowest quality when the browser accepts it: 2.6 s for a 0.5 MB series on a loaded machine).
// With a charset the types are not on its list, so the larger answers go as they are.
constexpr const char* kJson = "application/json; charset=utf-8";
constexpr const char* kJavaScript = "application/javascript; charset=utf-8";

void error_json(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(Json{{"error", message}}.dump(), kJson);
}

std::optional<std::int64_t> query_number(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) return std::nullopt;
  const std::string v = req.get_param_value(name);
  try {
    std::size_t used = 0;
    const auto n = std::stoll(v, &used);
    if (used == v.size()) return n;
  } catch (const std::exception&) {
  }
  throw std::domain_error(fmt::format("query {}: '{}' is not an integer", name, v));
}

// One live stream's hold on a worker: counted while its content provider lives.
class StreamSlot final {
 public:
  explicit StreamSlot(std::atomic<std::size_t>& active) : active_(active) {}
  ~StreamSlot() { --active_; }
  StreamSlot(const StreamSlot&) = delete;
  StreamSlot& operator=(const StreamSlot&) = delete;

 private:
  std::atomic<std::size_t>& active_;
};

bool send_event(httplib::DataSink& sink, const char* event, const std::string& data) {
  const std::string text = fmt::format("event: {}\ndata: {}\n\n", event, data);
  return sink.write(text.data(), text.size());
}

class Server final {
 public:
  Server(const CommonOptions& common, const ServeOptions& options)
      : options_(options), feed_(common), pool_size_(options.max_streams + 8) {
    if (!options.runs.empty()) runs_.emplace(options.runs);
    const fs::path d(options.dygraphs);
    assets_["/"] = {kIndexHtml, "text/html; charset=utf-8"};
    assets_["/app.js"] = {kAppJs, kJavaScript};
    assets_["/dygraph.min.js"] = {read_file(d / "dygraph.min.js"), kJavaScript};
    assets_["/dygraph.min.css"] = {read_file(d / "dygraph.min.css"), "text/css"};
    assets_["/synchronizer.js"] = {read_file(d / "extras" / "synchronizer.js"), kJavaScript};
    http_.new_task_queue = [this] { return new httplib::ThreadPool(pool_size_); };
    http_.set_read_timeout(5, 0);
    http_.set_write_timeout(5, 0);
    http_.set_keep_alive_max_count(20);
    http_.set_keep_alive_timeout(2);
    http_.set_payload_max_length(64 * 1024);
    http_.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) { return gate(req, res); });
    routes();
  }

  int listen() {
    // Port 0: any free one, which the message then names.
    const int port = options_.port == 0 ? http_.bind_to_any_port(options_.bind) : options_.port;
    if (port <= 0 || (options_.port != 0 && !http_.bind_to_port(options_.bind, port))) {
      std::fprintf(stderr, "%s: error: serve: cannot listen on %s port %d\n", kTool, options_.bind.c_str(), options_.port);
      return 1;
    }
    std::fprintf(stderr, "%s: serving http://%s:%d/%s\n", kTool, options_.bind.c_str(), port,
                 options_.token.empty() ? "" : " (token required)");
    std::fflush(stderr);
    http_.listen_after_bind();
    return 0;
  }
  void stop() {
    feed_.stop();  // the live streams end, so the workers are free to join
    http_.stop();
  }

 private:
  // Before any route: read-only methods only, and the token when there is one.
  httplib::Server::HandlerResponse gate(const httplib::Request& req, httplib::Response& res) {
    if (req.method != "GET" && req.method != "HEAD") {
      res.set_header("Allow", "GET, HEAD");
      error_json(res, 405, "read-only: " + req.method + " is not served");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (options_.token.empty()) return httplib::Server::HandlerResponse::Unhandled;
    std::string given = req.get_param_value("token");
    const std::string auth = req.get_header_value("Authorization");
    if (auth.rfind("Bearer ", 0) == 0) given = auth.substr(7);
    if (same_token(given, options_.token)) return httplib::Server::HandlerResponse::Unhandled;
    error_json(res, 401, given.empty() ? "a token is required" : "wrong token");
    return httplib::Server::HandlerResponse::Handled;
  }

  void routes() {
    if (!options_.token.empty()) {
      // The page's own scripts and style carry the token too (it was in the page's URL already).
      std::string& page = assets_["/"].first;
      for (const char* ext : {".js\"", ".css\""})
        for (auto at = page.find(ext); at != std::string::npos; at = page.find(ext, at + 1))
          page.insert(at + std::strlen(ext) - 1, "?token=" + options_.token);
    }
    for (const auto& [path, asset] : assets_)
      http_.Get(path, [&asset = asset](const httplib::Request&, httplib::Response& res) {
        res.set_content(asset.first, asset.second.c_str());
        res.set_header("Cache-Control", "no-store");
      });
    http_.Get("/api/snapshot", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(feed_.snapshot().second, kJson);
    });
    http_.Get("/api/live", [this](const httplib::Request&, httplib::Response& res) { live(res); });
    http_.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
      recorded(res, [&] { return runs_->list(); });
    });
    http_.Get("/api/run", [this](const httplib::Request& req, httplib::Response& res) {
      recorded(res, [&] {
        const auto max_points = query_number(req, "max").value_or(2000);
        if (max_points < 1 || max_points > 1000000) throw std::domain_error("query max: not in [1, 1000000]");
        return runs_->series(req.get_param_value("path"), query_number(req, "from"), query_number(req, "to"),
                             static_cast<std::size_t>(max_points));
      });
    });
    http_.Get("/api/evaluation", [this](const httplib::Request& req, httplib::Response& res) {
      recorded(res, [&] { return runs_->evaluation(req.get_param_value("path")); });
    });
    http_.Get(R"(/files/(.+))", [this](const httplib::Request& req, httplib::Response& res) { run_file(req, res); });
    http_.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (res.body.empty()) error_json(res, res.status, fmt::format("HTTP {}", res.status));
    });
  }

  template <class Make>
  void recorded(httplib::Response& res, Make&& make) {
    if (!runs_) return error_json(res, 404, "no recorded runs: serve was started without --runs");
    try {
      res.set_content(make().dump(), kJson);
    } catch (const BadRunFile& e) {
      error_json(res, 422, e.what());
    } catch (const std::domain_error& e) {  // a malformed query
      error_json(res, 400, e.what());
    } catch (const std::exception& e) {
      error_json(res, 404, e.what());
    }
  }

  // A file of a run or evaluation folder under --runs; anything else (.., absolute, a symlink out) 404.
  void run_file(const httplib::Request& req, httplib::Response& res) {
    const auto path = runs_ ? inside(runs_root(), req.matches[1].str()) : std::nullopt;
    if (!path || !fs::is_regular_file(*path) ||
        !(fs::exists(path->parent_path() / "episodes.csv") || fs::exists(path->parent_path() / "cross_evaluation.json")))
      return error_json(res, 404, "no such file of a run folder");
    const std::string ext = path->extension().string();
    res.set_content(read_file(*path), ext == ".json" ? kJson : "application/octet-stream");
  }
  fs::path runs_root() const { return fs::canonical(options_.runs); }

  void live(httplib::Response& res) {
    if (active_streams_.fetch_add(1) >= options_.max_streams) {
      --active_streams_;
      res.set_header("Retry-After", "5");
      return error_json(res, 503, fmt::format("at most {} live streams at once", options_.max_streams));
    }
    auto slot = std::make_shared<StreamSlot>(active_streams_);
    auto seq = std::make_shared<std::optional<std::uint64_t>>();
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider("text/event-stream", [this, slot, seq](std::size_t, httplib::DataSink& sink) {
      if (!*seq) {
        auto [s, text] = feed_.snapshot();
        *seq = s;
        return send_event(sink, "snapshot", text);
      }
      std::vector<std::pair<std::uint64_t, std::string>> batches;
      if (!feed_.batches_after(**seq, std::chrono::seconds(1), batches)) {
        if (feed_.stopped()) return false;
        seq->reset();  // fell behind the batches kept: a new snapshot
        return true;
      }
      for (const auto& [s, text] : batches) {
        if (!send_event(sink, "batch", text)) return false;
        *seq = s;
      }
      if (batches.empty()) return sink.write(": idle\n\n", 8);  // finds a client gone
      return true;
    });
  }

  ServeOptions options_;
  LiveFeed feed_;
  std::size_t pool_size_;
  std::optional<RecordedRuns> runs_;
  std::map<std::string, std::pair<std::string, std::string>> assets_;  // path: body, type
  std::atomic<std::size_t> active_streams_{0};
  httplib::Server http_;
};

}  // namespace

std::string serve_refusal(const ServeOptions& o) {
  if (!loopback(o.bind) && o.token.empty())
    return fmt::format("--bind {}: not a loopback address, so anyone on the network could read the runs; give "
                       "--token T (every request must then carry it)", o.bind);
  if (o.token.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._~-") != std::string::npos)
    return "--token: only letters, digits and . _ ~ - (it goes into URLs as it is)";
  if (o.port < 0 || o.port > 65535) return fmt::format("--port {}: not in [0, 65535]", o.port);
  if (!o.runs.empty() && !fs::is_directory(o.runs)) return "--runs " + o.runs + ": not a folder";
  return {};
}

int serve_command(const CommonOptions& common, const ServeOptions& options) {
  if (const std::string why = serve_refusal(options); !why.empty()) {
    std::fprintf(stderr, "%s: error: serve: %s\n", kTool, why.c_str());
    return 2;
  }
  std::unique_ptr<Server> server;
  try {
    server = std::make_unique<Server>(common, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: serve: %s\n", kTool, e.what());
    return 1;
  }
  runtime::StopCallback on_stop(common.stop, [&] { server->stop(); });
  return server->listen();
}

}  // namespace tdswitch::monitor
