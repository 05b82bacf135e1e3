// Fuzz harness: a scenario file's text through both loaders — the mission site (what the twin and
// the clients read, services/scenario) and the simulator's whole scenario (services/sim/scenario)
// — then, for a document both accept, the surface and (for the Gaussian model) the vibration field
// built from it, probed at the patch's corners. Every rejection must be a swarmtwin::Error whose
// message names the problem.
#include "services/scenario/site.hpp"
#include "services/sim/scenario.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
constexpr std::string_view kHarness = "scenario";

bool ShellField(std::string_view text) {
  const auto document = nlohmann::json::parse(text, nullptr, false);
  if (!document.is_object()) return false;
  const auto field = document.find("field");
  return field != document.end() && field->is_object() && field->contains("model") &&
         (*field)["model"] == "shell";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmtwin;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  bool site_ok = false;
  try {
    const MissionSite site = ParseMissionSiteText(text);
    site_ok = true;
    const auto surface = BuildSurface(site);
    fuzz::Demand(kHarness, surface->u_length_m() > 0.0 && surface->v_length_m() > 0.0,
                 "an accepted site has a surface of non-positive size");
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
  }
  // The simulator's loader checks a "shell" field by constructing the shell solver (seconds at a
  // large cutoff_factor, by design): that is physics, not parsing, and is left out here.
  if (ShellField(text)) return 0;
  try {
    // The base dir is never read: a gridded field's path is only resolved, not opened, here.
    const Scenario scenario = ParseScenarioText(text, "/nonexistent-base");
    // The site part of a whole scenario is the same parser: it must have accepted it too.
    fuzz::Demand(kHarness, site_ok, "ParseScenarioText accepted a document ParseMissionSiteText refused");
    const auto surface = BuildSurface(scenario.site);
    if (!scenario.shell_field && !scenario.grid_field_path) {
      const auto field = BuildField(scenario, *surface);
      for (const Uv& uv : {Uv(0.0, 0.0), Uv(surface->u_length_m(), surface->v_length_m()),
                          Uv(0.5 * surface->u_length_m(), 0.5 * surface->v_length_m())}) {
        const double a = field->AmplitudeAt(uv);
        fuzz::Demand(kHarness, std::isfinite(a) && a >= 0.0, "the field has a negative or non-finite amplitude");
      }
    }
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
  }
  return 0;
}
