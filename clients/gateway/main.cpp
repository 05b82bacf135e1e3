// swarmtwin-gateway: the mission operations dashboard's server. See clients/gateway/README.md.
#include "clients/gateway/dds_adapter.hpp"
#include "clients/gateway/gateway_core.hpp"
#include "clients/gateway/scene.hpp"
#include "clients/gateway/web_server.hpp"
#include "services/dds/shutdown.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <fstream>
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
    "Commands (POST /api/command/{pause,resume,abort}) need Authorization: Bearer <operator token>.";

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
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "swarmtwin-gateway"};
  std::string listen = "127.0.0.1:8080";
  std::string scenario_file;
  std::string token_file;
  std::vector<std::string> origins;
  std::string dashboard_dir = SWARMTWIN_DASHBOARD_DIR;
  std::size_t queue_bytes = 4u << 20;
  int threads = 64;
  double timeout_s = 5.0;
  std::string profile;
  int domain = -1;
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
  app.add_option("--client-queue-bytes", queue_bytes, "per-client send queue bound in bytes (default 4 MiB)")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  app.add_option("--threads", threads, "HTTP/WebSocket worker threads; bounds the concurrent clients (default 64)")
      ->check(CLI::Range(4, 1024));
  app.add_option("--timeout", timeout_s, "seconds to wait for the twin's reply to a query (default 5)")
      ->check(CLI::Range(0.1, 600.0));
  app.add_option("--profile", profile, "Fast DDS XML profile (default $SWARMTWIN_DDS_PROFILE or the loopback profile)");
  app.add_option("--domain", domain, "DDS domain id (default $SWARMTWIN_DOMAIN_ID or 0)")->check(CLI::Range(0, 232));
  CLI11_PARSE(app, argc, argv);

  ShutdownSignal::Install();
  try {
    GatewayOptions options;
    options.dashboard_dir = dashboard_dir;
    options.node_modules_dir = dashboard_dir + "/node_modules";
    options.allowed_origins = origins;
    options.client_queue_bytes = queue_bytes;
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
    cli::ConnectOptions connect;
    connect.profile_file = profile;
    connect.domain_id = domain;
    connect.timeout = std::chrono::milliseconds(static_cast<long>(std::lround(timeout_s * 1000.0)));

    DdsTwinAdapter twin(connect);
    GatewayCore core(options, twin);
    twin.Attach(core);
    WebServer server(core, {.listen = listen, .threads = threads});
    const std::string ws = "ws" + server.url().substr(4);
    std::cout << "swarmtwin-gateway: dashboard " << server.url() << "  (Foxglove: " << ws << ", metrics: "
              << server.url() << "metrics) on " << cli::DescribeConnection(connect) << std::endl;
    if (generated) std::cout << "swarmtwin-gateway: operator token " << options.operator_token << std::endl;
    while (!ShutdownSignal::WaitFor(std::chrono::seconds(1))) {
    }
    std::cout << "swarmtwin-gateway: stopping" << std::endl;
    twin.Detach();  // no callback into the core once the server is gone
    return 0;
  } catch (const Error& e) {
    std::cerr << "swarmtwin-gateway: " << e.what() << std::endl;
    return e.code() == ErrorCode::kInvalidArgument || e.code() == ErrorCode::kNotFound ? 2 : 1;
  } catch (const std::exception& e) {
    std::cerr << "swarmtwin-gateway: " << e.what() << std::endl;
    return 1;
  }
}
