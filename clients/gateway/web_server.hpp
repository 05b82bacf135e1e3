#pragma once
/// The gateway's one port: civetweb serving GatewayCore's HTTP routes and the Foxglove WebSocket
/// protocol (subprotocols foxglove.websocket.v1 and foxglove.sdk.v1, on any path). civetweb frames
/// WebSocket messages; this layer only moves bytes between civetweb and the core.
///
/// Threads: civetweb's worker threads call the handlers (one worker per open WebSocket, so
/// `threads` bounds the concurrent clients); each WebSocket also gets a sender thread of its own
/// that drains the session's bounded queue, so a stuck client blocks only its own sender. The
/// sender writes what queued within `batch_window` of a frame in one socket write.

#include "clients/gateway/gateway_core.hpp"

#include <chrono>
#include <memory>
#include <string>

struct mg_context;

namespace swarmtwin::gateway {

struct WebServerOptions {
  /// "ADDR:PORT" (civetweb's listening_ports syntax; "[::1]:8080" for IPv6). Port 0: any free port.
  std::string listen{"127.0.0.1:8080"};
  /// civetweb worker threads (HTTP requests and open WebSockets together).
  int threads{512};
  /// A client's sender waits this long after a frame for more, then writes them all at once
  /// (0: it writes what is queued at once). It bounds the latency it adds.
  std::chrono::milliseconds batch_window{20};
};

class WebServer {
 public:
  /// Starts listening. @throws swarmtwin::Error (kInvalidArgument) if civetweb cannot listen on
  /// options.listen (its message is included), (kInternal) if it lacks WebSocket support.
  WebServer(GatewayCore& core, const WebServerOptions& options);
  /// Stops: closes every connection (close handlers join the sender threads).
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const { return port_; }
  /// What the WebSocket handlers get from civetweb.
  struct Link {
    GatewayCore* core;
    std::chrono::milliseconds batch_window;
  };
  /// "http://127.0.0.1:8080/".
  std::string url() const;

 private:
  GatewayCore& core_;
  Link link_;
  std::string host_;
  int port_{0};
  mg_context* context_{nullptr};
};

}  // namespace swarmtwin::gateway
