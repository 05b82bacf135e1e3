#include "clients/gateway/web_server.hpp"

#include "services/common/error.hpp"

#include <civetweb.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <string_view>
#include <thread>
#include <vector>

namespace swarmtwin::gateway {

namespace {
constexpr std::size_t kMaxRequestBody = 64u << 10;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

HttpRequest RequestOf(const mg_connection* conn) {
  const mg_request_info* info = mg_get_request_info(conn);
  HttpRequest request;
  request.method = info->request_method ? info->request_method : "";
  request.path = info->local_uri ? info->local_uri : "";
  request.query = info->query_string ? info->query_string : "";
  for (int i = 0; i < info->num_headers; ++i) {
    request.headers[Lower(info->http_headers[i].name)] = info->http_headers[i].value;
  }
  return request;
}

// Appends one unmasked WebSocket frame (RFC 6455 §5.2: FIN, opcode, payload length) of a server.
void AppendWebSocketFrame(std::string& out, int opcode, std::string_view head, std::string_view payload) {
  const std::uint64_t length = head.size() + payload.size();
  out.push_back(static_cast<char>(0x80 | opcode));
  if (length < 126) {
    out.push_back(static_cast<char>(length));
  } else if (length <= 0xffff) {
    out.push_back(static_cast<char>(126));
    for (int shift = 8; shift >= 0; shift -= 8) out.push_back(static_cast<char>((length >> shift) & 0xff));
  } else {
    out.push_back(static_cast<char>(127));
    for (int shift = 56; shift >= 0; shift -= 8) out.push_back(static_cast<char>((length >> shift) & 0xff));
  }
  out.append(head);
  out.append(payload);
}

// A batch stops growing here (it is written at once).
constexpr std::size_t kMaxBatchBytes = 1u << 20;

// One open WebSocket: its session and the thread that writes the session's queue.
struct Connection {
  std::shared_ptr<Session> session;
  mg_connection* conn{nullptr};
  GatewayCore* core{nullptr};
  std::chrono::milliseconds batch_window{0};
  std::atomic<bool> stop{false};
  std::thread sender;

  // The frames queued within batch_window of the first go out in one write: civetweb's
  // mg_websocket_write makes two socket writes per frame, and a client of 1 000 robot states a
  // second would cost as many wake-ups and system calls. The frames are framed here, as civetweb
  // does, under its connection lock (so that its own pings and pongs do not interleave).
  void Send() {
    std::string batch;
    while (!stop) {
      auto frame = session->queue().Pop(std::chrono::milliseconds(200));
      if (session->overflowed()) {
        // Too slow for even the status: say why and stop writing (the close handler cleans up).
        static const char kWhy[] = "\x03\xf0send queue overflow";  // 1008 policy violation
        mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, kWhy, sizeof kWhy - 1);
        return;
      }
      if (!frame) continue;
      if (batch_window.count() > 0) std::this_thread::sleep_for(batch_window);
      batch.clear();
      std::size_t frames = 0;
      do {
        if (frame->frame_class == FrameClass::kControl) {
          AppendWebSocketFrame(batch, frame->binary ? MG_WEBSOCKET_OPCODE_BINARY : MG_WEBSOCKET_OPCODE_TEXT, {},
                               *frame->payload);
          ++frames;
          continue;
        }
        for (const std::uint32_t sub : session->SubscriptionsFor(frame->channel)) {
          AppendWebSocketFrame(batch, MG_WEBSOCKET_OPCODE_BINARY, MessageDataFrame(sub, frame->time_ns, {}),
                               *frame->payload);
          ++frames;
        }
      } while (batch.size() < kMaxBatchBytes && (frame = session->queue().Pop(std::chrono::milliseconds(0))));
      if (batch.empty()) continue;
      mg_lock_connection(conn);
      const int written = mg_write(conn, batch.data(), batch.size());
      mg_unlock_connection(conn);
      if (written != static_cast<int>(batch.size())) return;
      core->CountSent(frames);
    }
  }
};

int HttpHandler(mg_connection* conn, void* data) {
  auto* core = static_cast<GatewayCore*>(data);
  HttpRequest request = RequestOf(conn);
  const mg_request_info* info = mg_get_request_info(conn);
  HttpResponse response;
  if (info->content_length > static_cast<long long>(kMaxRequestBody)) {
    response = {.status = 413, .body = "{\"error\": \"request body of " + std::to_string(info->content_length) +
                                       " bytes; at most 65536\"}\n"};
  } else {
    char buffer[4096];
    int n = 0;
    while (request.body.size() < kMaxRequestBody && (n = mg_read(conn, buffer, sizeof buffer)) > 0) {
      request.body.append(buffer, static_cast<std::size_t>(n));
    }
    response = core->HandleHttp(request);
  }
  mg_response_header_start(conn, response.status);
  mg_response_header_add(conn, "Content-Type", response.content_type.c_str(), -1);
  mg_response_header_add(conn, "Content-Length", std::to_string(response.body.size()).c_str(), -1);
  for (const auto& [name, value] : response.headers) mg_response_header_add(conn, name.c_str(), value.c_str(), -1);
  mg_response_header_send(conn);
  if (request.method != "HEAD") mg_write(conn, response.body.data(), response.body.size());
  return response.status;
}

int WsConnect(const mg_connection* conn, void* data) {
  auto* core = static_cast<WebServer::Link*>(data)->core;
  std::string why;
  if (core->AcceptWebSocket(RequestOf(conn), &why)) return 0;
  std::fprintf(stderr, "swarmtwin-gateway: WebSocket refused: %s\n", why.c_str());
  return 1;
}

void WsReady(mg_connection* conn, void* data) {
  auto* core = static_cast<WebServer::Link*>(data)->core;
  auto* c = new Connection;
  const mg_request_info* info = mg_get_request_info(conn);
  c->session = core->OpenSession(info->acceptedWebSocketSubprotocol ? info->acceptedWebSocketSubprotocol : "");
  c->conn = conn;
  c->core = core;
  c->batch_window = static_cast<WebServer::Link*>(data)->batch_window;
  mg_set_user_connection_data(conn, c);
  c->sender = std::thread([c] { c->Send(); });
}

int WsData(mg_connection* conn, int bits, char* bytes, size_t length, void* data) {
  auto* core = static_cast<WebServer::Link*>(data)->core;
  auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
  if (c == nullptr) return 0;
  switch (bits & 0x0f) {
    case MG_WEBSOCKET_OPCODE_TEXT:
      return core->HandleClientText(*c->session, std::string_view(bytes, length)) ? 1 : 0;
    case MG_WEBSOCKET_OPCODE_BINARY:
      return core->HandleClientBinary(*c->session, std::string_view(bytes, length)) ? 1 : 0;
    case MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE:
      return 0;
    default:
      return 1;  // ping, pong, continuation
  }
}

void WsClose(const mg_connection* conn, void* data) {
  auto* core = static_cast<WebServer::Link*>(data)->core;
  auto* c = static_cast<Connection*>(mg_get_user_connection_data(conn));
  if (c == nullptr) return;
  c->stop = true;
  core->CloseSession(*c->session);  // wakes the sender's Pop
  if (c->sender.joinable()) c->sender.join();
  delete c;
}

int LogMessage(const mg_connection*, const char* message) {
  std::fprintf(stderr, "swarmtwin-gateway: civetweb: %s\n", message);
  return 1;
}
}  // namespace

WebServer::WebServer(GatewayCore& core, const WebServerOptions& options)
    : core_(core), link_{&core, options.batch_window} {
  if (mg_check_feature(16) == 0) {
    throw Error(ErrorCode::kInternal, "WebServer: this civetweb library was built without WebSocket support");
  }
  mg_init_library(0);
  const std::string threads = std::to_string(std::max(4, options.threads));
  const char* config[] = {"listening_ports", options.listen.c_str(),
                          "num_threads", threads.c_str(),
                          "request_timeout_ms", "10000",
                          // An idle WebSocket (a page only listening) is pinged, not closed.
                          "websocket_timeout_ms", "5000",
                          "enable_websocket_ping_pong", "yes",
                          "enable_keep_alive", "yes",
                          nullptr};
  mg_callbacks callbacks{};
  callbacks.log_message = LogMessage;
  mg_init_data init{};
  init.callbacks = &callbacks;
  init.configuration_options = config;
  mg_error_data error{};
  unsigned error_code = 0;
  error.code = &error_code;
  char error_text[256] = {0};
  error.text = error_text;
  error.text_buffer_size = sizeof error_text;
  context_ = mg_start2(&init, &error);
  if (context_ == nullptr) {
    mg_exit_library();
    throw Error(ErrorCode::kInvalidArgument, "WebServer: cannot listen on " + options.listen + ": " + error_text +
                                                 " (expected --listen ADDR:PORT on a free port of this host)");
  }
  mg_set_request_handler(context_, "/", HttpHandler, &core_);
  // civetweb keeps the pointer: the list lives as long as the program.
  static std::vector<const char*> protocols = [] {
    std::vector<const char*> out;
    for (const auto& p : GatewayCore::Subprotocols()) out.push_back(p.c_str());
    return out;
  }();
  static mg_websocket_subprotocols subprotocols{static_cast<int>(protocols.size()), protocols.data()};
  mg_set_websocket_handler_with_subprotocols(context_, "/", &subprotocols, WsConnect, WsReady, WsData, WsClose,
                                             &link_);
  mg_server_port ports[4]{};
  const int n = mg_get_server_ports(context_, 4, ports);
  port_ = n > 0 ? ports[0].port : 0;
  const auto colon = options.listen.rfind(':');
  host_ = colon == std::string::npos ? "127.0.0.1" : options.listen.substr(0, colon);
}

WebServer::~WebServer() {
  mg_stop(context_);
  mg_exit_library();
}

std::string WebServer::url() const { return "http://" + host_ + ":" + std::to_string(port_) + "/"; }

}  // namespace swarmtwin::gateway
