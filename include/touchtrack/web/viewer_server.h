// The web viewer's HTTP server (issue 8, docs/viewer.md): serves the page (web/) and
// three.js (web/node_modules, installed at set-up time; nothing is fetched at run time),
// JSON endpoints set once (the model's mesh and zones, results), a server-sent-event stream
// of the frame loop's latest snapshot, and commands from the page (POST /api/command).
//
// The frame loop never waits for the browser: Publish replaces the latest snapshot under a
// mutex (no I/O), and each stream's sender sends at most max_rate_hz, skipping (counting as
// dropped) the snapshots published in between. Commands are queued; the frame loop drains
// them at the start of each frame.
//
//   ViewerServer server({.port = 0, .web_dir = dir});
//   server.SetJson("/api/model", ModelJson(...));
//   std::puts(server.url().c_str());
//   while (...) { for (auto& c : server.DrainCommands()) Apply(c); server.Publish(SnapshotJson(...)); }
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "touchtrack/web/viewer_messages.h"

namespace touchtrack {

struct ViewerServerParams {
  std::string host = "127.0.0.1";  // loopback unless asked otherwise
  int port = 0;                    // 0: a free port, chosen by the system
  std::filesystem::path web_dir;   // web/: index.html, *.js, *.css, node_modules/three/build
  double max_rate_hz = 30.0;       // snapshots a stream sends per second at most
  std::string page = "index.html"; // what "/" serves
};

// "HOST:PORT" or "PORT" (host 127.0.0.1); throws Error naming `flag` otherwise.
[[nodiscard]] ViewerServerParams ParseServeAddress(const std::string& text, std::string_view flag);

// The web folder: $TOUCHTRACK_WEB_DIR when set, else `built_in` (CMake's source web/).
// Throws Error naming the folder when it has no index.html or no three.js.
[[nodiscard]] std::filesystem::path FindWebDir(const std::filesystem::path& built_in);

struct ViewerStreamStats {
  std::uint64_t n_published = 0;  // snapshots the frame loop published
  std::uint64_t n_sent = 0;       // snapshot messages sent, over all streams
  std::uint64_t n_dropped = 0;    // snapshots a stream skipped (published while it waited)
  std::uint64_t n_commands = 0;   // commands accepted
};

class ViewerServer {
 public:
  // Binds and starts serving on its own threads. Throws Error when the address cannot be bound
  // or the web folder lacks the page.
  explicit ViewerServer(const ViewerServerParams& params);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  [[nodiscard]] int port() const { return port_; }
  // "http://HOST:PORT/"
  [[nodiscard]] std::string url() const;

  // A JSON document served at `path` (GET) from now on (e.g. "/api/model").
  void SetJson(const std::string& path, std::string json);
  // Checks a parsed command before it is queued (e.g. that parameter settings apply);
  // throwing Error answers 400 with its message. Called on the server's threads.
  void SetCommandCheck(std::function<void(const ViewerCommand&)> check);

  // The latest snapshot (a JSON object); never waits for a stream.
  void Publish(std::string snapshot_json);
  // The commands queued since the last call, oldest first.
  [[nodiscard]] std::vector<ViewerCommand> DrainCommands();
  [[nodiscard]] ViewerStreamStats stats() const;

  struct State;  // opaque: the HTTP server, the latest snapshot, the queue

 private:
  std::unique_ptr<State> state_;
  int port_ = 0;
  std::string host_;
};

}  // namespace touchtrack
