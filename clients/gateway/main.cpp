// swarmtwin-gateway: the mission operations dashboard's server. See clients/gateway/README.md.
#include "clients/gateway/dds_adapter.hpp"
#include "clients/gateway/gateway_core.hpp"
#include "clients/gateway/playback.hpp"
#include "clients/gateway/scene.hpp"
#include "clients/gateway/web_server.hpp"
#include "services/common/command_line.hpp"
#include "services/dds/shutdown.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

using namespace swarmtwin;
using namespace swarmtwin::gateway;

namespace {
constexpr const char* kDescription =
    "swarmtwin-gateway: the mission operations dashboard. A DDS client of the twin that serves, on\n"
    "one port: the dashboard page at /, live updates over the Foxglove WebSocket protocol\n"
    "(Foxglove Studio and Lichtblick connect to ws://ADDR:PORT), /metrics for Prometheus, and REST\n"
    "reads (/api/status, /api/robots, /api/sources, /api/map.ot) in the CLI's --json shapes.\n"
    "Commands (POST /api/command/{pause,resume,abort}) need Authorization: Bearer <operator token>.\n"
    "With --history FILE (the recording the live mission is writing) the page gets a timeline; with\n"
    "--recording FILE it serves that recording alone (no DDS), and Foxglove's timeline plays it.";

std::string ReadToken(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error(ErrorCode::kNotFound, "--operator-token-file " + file + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.front()))) token.erase(0, 1);
  if (token.size() < 16 || token.find_first_of(" \t\r\n") != std::string::npos) {
    throw Error(ErrorCode::kInvalidArgument, "--operator-token-file " + file + ": a token of " +
                                                 std::to_string(token.size()) +
                                                 " characters; expected one word of at least 16 characters");
  }
  return token;
}
struct ServeOptions {
  std::string listen;
  int threads{512};
  std::chrono::milliseconds batch_window{20};
  bool token_generated{false};
};

// Serves the page, the WebSocket and the REST reads of `twin` until SIGINT or SIGTERM.
int Serve(const ServeOptions& serve, const GatewayOptions& options, TwinPort& twin,
          const std::function<void(GatewayCore&)>& attach, const std::function<void()>& detach,
          const std::string& what) {
  GatewayCore core(options, twin);
  attach(core);
  WebServer server(core, {.listen = serve.listen, .threads = serve.threads, .batch_window = serve.batch_window});
  const std::string ws = "ws" + server.url().substr(4);
  std::cout << "swarmtwin-gateway: dashboard " << server.url() << "  (Foxglove: " << ws << ", metrics: " << server.url()
            << "metrics) on " << what << std::endl;
  std::cout << "swarmtwin-gateway: Open MCT " << server.url() << "openmct/" << std::endl;
  if (serve.token_generated) std::cout << "swarmtwin-gateway: operator token " << options.operator_token << std::endl;
  while (!ShutdownSignal::WaitFor(std::chrono::seconds(1))) {
  }
  std::cout << "swarmtwin-gateway: stopping" << std::endl;
  detach();  // no callback into the core once the server is gone
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "swarmtwin-gateway"};
  std::string listen = "127.0.0.1:8080";
  std::string scenario_file;
  std::string token_file;
  std::vector<std::string> origins;
  std::string dashboard_dir = SWARMTWIN_DASHBOARD_DIR;
  std::string openmct_dir = SWARMTWIN_OPENMCT_DIR;
  std::size_t queue_bytes = 4u << 20;
  int threads = 512;
  int batch_ms = 20;
  int robot_states_ms = 500;
  double timeout_s = 5.0;
  std::string profile;
  int domain = -1;
  std::string history_file;
  std::string recording_file;
  std::size_t timeline_mib = 2048;
  app.add_option("--listen", listen, "ADDR:PORT to serve on (default 127.0.0.1:8080; port 0: any free port)");
  app.add_option("--scenario", scenario_file, "the mission's scenario file: the page draws its surface, obstacles "
                                              "and true sources (without it: the tiles on a plane)")
      ->check(CLI::ExistingFile);
  app.add_option("--operator-token-file", token_file,
                 "file holding the operator token for commands (default: a token generated now and printed once)")
      ->check(CLI::ExistingFile);
  app.add_option("--allow-origin", origins,
                 "another web origin that may open a WebSocket or send commands (e.g. https://app.foxglove.dev)");
  app.add_option("--dashboard-dir", dashboard_dir, "the page's files and its node_modules (default: the source tree's)");
  app.add_option("--openmct-dir", openmct_dir, "the Open MCT plugin's files, served at /openmct/ (default: the source tree's)");
  app.add_option("--client-queue-bytes", queue_bytes, "per-client send queue bound in bytes (default 4 MiB)")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  app.add_option("--threads", threads,
                 "HTTP/WebSocket worker threads; each open WebSocket holds one (default 512)")
      ->check(CLI::Range(4, 4096));
  app.add_option("--client-batch-ms", batch_ms,
                 "a client's frames queued within this many ms go out in one write (default 20; 0: no wait)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--robot-states-ms", robot_states_ms,
                 "the swarmtwin/robot/states channel (all robots in one message) at most this often (default 500)")
      ->check(CLI::Range(10, 60000));
  app.add_option("--timeout", timeout_s, "seconds to wait for the twin's reply to a query (default 5)")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--profile", profile, "Fast DDS XML profile (default $SWARMTWIN_DDS_PROFILE or the loopback profile)");
  app.add_option("--domain", domain, "DDS domain id (default $SWARMTWIN_DOMAIN_ID or 0)")->check(CLI::Range(0, 232));
  auto* history_opt =
      app.add_option("--history", history_file,
                     "the recording the live mission is writing (swarmtwin-recorder's FILE): the page's timeline "
                     "scrubs back through it");
  app.add_option("--recording", recording_file,
                 "serve this recording instead of a live twin (no DDS): the page's timeline, and Foxglove's "
                 "playback control (seek, play, pause, speed) over the WebSocket")
      ->excludes(history_opt);
  app.add_option("--max-timeline-mib", timeline_mib,
                 "memory bound of the timeline's index of a recording, MiB (default 2048)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  if (const auto code = ParseCommandLine(app, argc, argv)) return *code;

  ShutdownSignal::Install();
  try {
    GatewayOptions options;
    options.dashboard_dir = dashboard_dir;
    options.node_modules_dir = dashboard_dir + "/node_modules";
    options.openmct_dir = openmct_dir;
    options.allowed_origins = origins;
    options.client_queue_bytes = queue_bytes;
    options.robot_states_period = std::chrono::milliseconds(robot_states_ms);
    const bool generated = token_file.empty();
    options.operator_token = generated ? GenerateToken() : ReadToken(token_file);
    if (!scenario_file.empty()) {
      const MissionSite site = LoadMissionSiteFile(scenario_file);
      options.scene = SceneJson(&site);
      std::shared_ptr<const Surface> surface = BuildSurface(site);
      options.point_at = [surface](double u_m, double v_m) {
        const Eigen::Vector3d p = surface->PointAt(Uv(u_m, v_m));
        return std::array<double, 3>{p.x(), p.y(), p.z()};
      };
    } else {
      options.scene = SceneJson(nullptr);
    }
    // Foxglove's SceneUpdate and Grid schemas, exported from @foxglove/schemas by install-deps.
    const std::string schemas_file = options.node_modules_dir + "/.swarmtwin-foxglove-schemas.json";
    if (std::ifstream schemas(schemas_file); schemas) {
      options.foxglove_schemas = nlohmann::json::parse(schemas);
    } else {
      std::cerr << "swarmtwin-gateway: no " << schemas_file
                << " (run scripts/install-deps): the foxglove.SceneUpdate and foxglove.Grid channels are off\n";
    }
    const std::string& timeline_file = recording_file.empty() ? history_file : recording_file;
    std::unique_ptr<RecordingIndex> index;
    std::unique_ptr<RecordingTimeline> timeline;
    if (!timeline_file.empty()) {
      index = std::make_unique<RecordingIndex>(timeline_file, timeline_mib << 20);
      // A recording served alone must open; the live mission's may not be there yet.
      if (!recording_file.empty()) index->Refresh();
      timeline = std::make_unique<RecordingTimeline>(*index, recording_file.empty());
      options.timeline = timeline.get();
      options.telemetry = timeline.get();
    }
    const ServeOptions serve{listen, threads, std::chrono::milliseconds(batch_ms), generated};
    if (!recording_file.empty()) {
      RecordingPlayback playback(*index);
      options.playback = &playback;
      const RecordingRange range = index->range();
      return Serve(serve, options, playback, [&](GatewayCore& core) { playback.Attach(core); },
                   [&] { playback.Detach(); },
                   "recording " + recording_file + " (mission " + std::to_string(range.mission_id) + ", " +
                       std::to_string(range.messages) + " messages, mission time " +
                       std::to_string(static_cast<long>(range.start_s)) + "-" +
                       std::to_string(static_cast<long>(range.end_s)) + " s)");
    }
    cli::ConnectOptions connect;
    connect.profile_file = profile;
    connect.domain_id = domain;
    connect.timeout = std::chrono::milliseconds(static_cast<long>(std::lround(timeout_s * 1000.0)));
    DdsTwinAdapter twin(connect);
    return Serve(serve, options, twin, [&](GatewayCore& core) { twin.Attach(core); }, [&] { twin.Detach(); },
                 cli::DescribeConnection(connect) + (history_file.empty() ? "" : ", timeline " + history_file));
  } catch (const Error& e) {
    std::cerr << "swarmtwin-gateway: " << e.what() << std::endl;
    return ExitCodeFor(e);
  } catch (const std::exception& e) {
    std::cerr << "swarmtwin-gateway: " << e.what() << std::endl;
    return kExitFailed;
  }
}
