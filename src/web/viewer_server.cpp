#include "touchtrack/web/viewer_server.h"

#include <algorithm>
#include <csignal>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"

namespace touchtrack {

struct ViewerServer::State {
  httplib::Server http;
  std::thread thread;
  std::chrono::duration<double> send_period{1.0 / 30.0};

  std::mutex snapshot_mutex;  // guards latest and sequence
  std::condition_variable snapshot_ready;
  std::shared_ptr<const std::string> latest;
  std::uint64_t sequence = 0;  // of latest; 0: none yet
  std::atomic<bool> stopping{false};

  std::mutex docs_mutex;
  std::map<std::string, std::shared_ptr<const std::string>> docs;
  std::function<void(const ViewerCommand&)> check;

  std::mutex commands_mutex;
  std::vector<ViewerCommand> commands;

  std::atomic<std::uint64_t> n_sent{0};
  std::atomic<std::uint64_t> n_dropped{0};
  std::atomic<std::uint64_t> n_commands{0};
};

namespace {

std::string ErrorJson(const std::string& message) { return nlohmann::json{{"error", message}}.dump(); }

std::string StatsJson(const ViewerStreamStats& s) {
  return nlohmann::json{{"published", s.n_published}, {"sent", s.n_sent}, {"dropped", s.n_dropped}, {"commands", s.n_commands}}
      .dump();
}

// The SSE stream of one page: the latest snapshot at most every send_period, a stats event
// each second, a comment to keep the connection alive while nothing is published.
void StreamSnapshots(ViewerServer::State* state, const std::function<ViewerStreamStats()>& stats,
                     httplib::Response& res) {
  struct Cursor {
    std::uint64_t last_sequence = 0;
    std::chrono::steady_clock::time_point next_send{};
    std::chrono::steady_clock::time_point next_stats{};
  };
  auto cursor = std::make_shared<Cursor>();
  res.set_header("Cache-Control", "no-cache");
  res.set_chunked_content_provider("text/event-stream", [state, stats, cursor](std::size_t, httplib::DataSink& sink) {
    using Clock = std::chrono::steady_clock;
    const auto now = Clock::now();
    if (now < cursor->next_send) std::this_thread::sleep_for(cursor->next_send - now);
    std::shared_ptr<const std::string> message;
    std::uint64_t sequence = 0;
    {
      std::unique_lock<std::mutex> lock(state->snapshot_mutex);
      state->snapshot_ready.wait_for(lock, std::chrono::milliseconds(500), [&] {
        return state->stopping.load() || state->sequence != cursor->last_sequence;
      });
      if (state->stopping.load()) return false;
      message = state->latest;
      sequence = state->sequence;
    }
    std::string event;
    if (sequence != cursor->last_sequence && message) {
      if (cursor->last_sequence != 0 && sequence > cursor->last_sequence + 1) {
        state->n_dropped.fetch_add(sequence - cursor->last_sequence - 1);
      }
      cursor->last_sequence = sequence;
      event.append("event: frame\ndata: ").append(*message).append("\n\n");
      state->n_sent.fetch_add(1);
      cursor->next_send = Clock::now() + std::chrono::duration_cast<Clock::duration>(state->send_period);
    } else {
      event.append(": idle\n\n");
    }
    if (Clock::now() >= cursor->next_stats) {
      event.append("event: stats\ndata: ").append(StatsJson(stats())).append("\n\n");
      cursor->next_stats = Clock::now() + std::chrono::seconds(1);
    }
    return sink.write(event.data(), event.size());
  });
}

}  // namespace

ViewerServerParams ParseServeAddress(const std::string& text, std::string_view flag) {
  ViewerServerParams params;
  const std::size_t colon = text.rfind(':');
  const std::string port_text = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos) params.host = text.substr(0, colon);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || end != port_text.c_str() + port_text.size() || port < 0 || port > 65535 || params.host.empty()) {
    throw Error(std::string(flag) + ": '" + text + "' is not an address; expected [HOST:]PORT with PORT in [0, 65535] (0: any free port)");
  }
  params.port = static_cast<int>(port);
  return params;
}

std::filesystem::path FindWebDir(const std::filesystem::path& built_in) {
  const char* env = std::getenv("TOUCHTRACK_WEB_DIR");
  const std::filesystem::path dir = env != nullptr && *env != '\0' ? std::filesystem::path(env) : built_in;
  if (!std::filesystem::is_regular_file(dir / "index.html")) {
    throw FileError(dir, "has no index.html; expected the viewer's web folder (set TOUCHTRACK_WEB_DIR)");
  }
  if (!std::filesystem::is_regular_file(dir / "node_modules/three/build/three.module.js")) {
    throw FileError(dir, "has no node_modules/three/build/three.module.js; expected three.js installed there (cd web && npm ci)");
  }
  return dir;
}

ViewerServer::ViewerServer(const ViewerServerParams& params) : state_(std::make_unique<State>()), host_(params.host) {
  std::signal(SIGPIPE, SIG_IGN);  // a page that goes away must not end the process
  State& s = *state_;
  s.send_period = std::chrono::duration<double>(1.0 / std::max(params.max_rate_hz, 0.1));
  if (!s.http.set_mount_point("/vendor", (params.web_dir / "node_modules/three/build").string()) ||
      !s.http.set_mount_point("/", params.web_dir.string())) {
    throw FileError(params.web_dir, "cannot be served; expected the viewer's web folder");
  }
  // The handlers run on the server's threads, which the destructor joins (listen_after_bind
  // returns only after httplib's worker pool has finished) before State goes: a plain pointer
  // is enough, where a shared_ptr held by State's own handlers would keep it alive for ever.
  State* const state = state_.get();
  const auto stats = [this] { return this->stats(); };
  s.http.Get("/api/events", [state, stats](const httplib::Request&, httplib::Response& res) { StreamSnapshots(state, stats, res); });
  s.http.Get("/api/stats", [stats](const httplib::Request&, httplib::Response& res) {
    res.set_content(StatsJson(stats()), "application/json");
  });
  s.http.Get(R"(/api/.*)", [state](const httplib::Request& req, httplib::Response& res) {
    std::shared_ptr<const std::string> doc;
    {
      const std::lock_guard<std::mutex> lock(state->docs_mutex);
      const auto found = state->docs.find(req.path);
      if (found != state->docs.end()) doc = found->second;
    }
    if (!doc) {
      res.status = 404;
      res.set_content(ErrorJson(req.path + ": no such document"), "application/json");
      return;
    }
    res.set_content(*doc, "application/json");
  });
  s.http.Post("/api/command", [state](const httplib::Request& req, httplib::Response& res) {
    try {
      ViewerCommand command = ParseViewerCommand(req.body);
      std::function<void(const ViewerCommand&)> check;
      {
        const std::lock_guard<std::mutex> lock(state->docs_mutex);
        check = state->check;
      }
      if (check) check(command);
      const std::string name(ViewerCommandName(command.type));
      {
        const std::lock_guard<std::mutex> lock(state->commands_mutex);
        state->commands.push_back(std::move(command));
      }
      state->n_commands.fetch_add(1);
      res.set_content(nlohmann::json{{"accepted", name}}.dump(), "application/json");
    } catch (const Error& e) {
      res.status = 400;
      res.set_content(ErrorJson(e.what()), "application/json");
    }
  });
  port_ = params.port == 0 ? s.http.bind_to_any_port(params.host) : (s.http.bind_to_port(params.host, params.port) ? params.port : -1);
  if (port_ <= 0) {
    throw Error("--serve: cannot listen on " + params.host + ":" + std::to_string(params.port) +
                " (in use, or not an address of this machine)");
  }
  s.thread = std::thread([state] { state->http.listen_after_bind(); });
}

ViewerServer::~ViewerServer() {
  state_->stopping.store(true);
  state_->snapshot_ready.notify_all();
  state_->http.stop();
  if (state_->thread.joinable()) state_->thread.join();
}

std::string ViewerServer::url() const { return "http://" + host_ + ":" + std::to_string(port_) + "/"; }

void ViewerServer::SetJson(const std::string& path, std::string json) {
  auto doc = std::make_shared<const std::string>(std::move(json));
  const std::lock_guard<std::mutex> lock(state_->docs_mutex);
  state_->docs[path] = std::move(doc);
}

void ViewerServer::SetCommandCheck(std::function<void(const ViewerCommand&)> check) {
  const std::lock_guard<std::mutex> lock(state_->docs_mutex);
  state_->check = std::move(check);
}

void ViewerServer::Publish(std::string snapshot_json) {
  auto message = std::make_shared<const std::string>(std::move(snapshot_json));
  {
    const std::lock_guard<std::mutex> lock(state_->snapshot_mutex);
    state_->latest = std::move(message);
    ++state_->sequence;
  }
  state_->snapshot_ready.notify_all();
}

std::vector<ViewerCommand> ViewerServer::DrainCommands() {
  std::vector<ViewerCommand> out;
  const std::lock_guard<std::mutex> lock(state_->commands_mutex);
  out.swap(state_->commands);
  return out;
}

ViewerStreamStats ViewerServer::stats() const {
  ViewerStreamStats s;
  {
    const std::lock_guard<std::mutex> lock(state_->snapshot_mutex);
    s.n_published = state_->sequence;
  }
  s.n_sent = state_->n_sent.load();
  s.n_dropped = state_->n_dropped.load();
  s.n_commands = state_->n_commands.load();
  return s;
}

}  // namespace touchtrack
