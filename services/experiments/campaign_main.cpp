// swarmtwin-campaign: the paper's experiments (§6, Fig. 6) as a campaign of in-process missions.
// See services/experiments/README.md.
#include "services/common/atomic_file.hpp"
#include "services/common/command_line.hpp"
#include "services/common/error.hpp"
#include "services/experiments/box_plot_svg.hpp"
#include "services/experiments/campaign.hpp"
#include "services/experiments/dds_check.hpp"
#include "services/experiments/report.hpp"
#include "services/experiments/scenario_generator.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarmtwin::experiments {
namespace {

struct Options {
  std::vector<std::string> scenarios;
  std::vector<std::string> strategies;
  std::vector<std::string> variants;  // NAME=JSON merge patch
  int generate{0};
  std::uint64_t generator_seed{1};
  CampaignOptions campaign;
  std::string out_dir{"campaign-out"};
  std::string dds_check_sim;
  double dds_check_timeout_s{600.0};
  bool quiet{false};
};

template <typename Write>
void WriteFile(const std::string& path, Write write) {
  std::ostringstream out;
  write(out);
  WriteFileAtomically(path, out.view());
}

int Run(const Options& options) {
  std::vector<CampaignScenario> scenarios;
  for (const std::string& path : options.scenarios) scenarios.push_back({path, LoadScenarioFile(path)});
  if (options.generate > 0) {
    // Every generated scenario is saved, so that any of them can be rerun with --scenario.
    const std::string generated_dir = options.out_dir + "/generated";
    std::filesystem::create_directories(generated_dir);
    for (int i = 0; i < options.generate; ++i) {
      const nlohmann::json doc = GenerateScenarioJson(options.generator_seed, i);
      const std::string path = generated_dir + "/" + doc.at("name").get<std::string>() + ".json";
      WriteFile(path, [&](std::ostream& out) { out << doc.dump(1) << "\n"; });
      scenarios.push_back({path, ParseScenarioText(doc.dump(), generated_dir)});
    }
  }
  std::vector<Strategy> strategies;
  for (const std::string& name : options.strategies) strategies.push_back(*StrategyFromString(name));
  // A variant is every scenario file's document with a JSON merge patch, as scenario/NAME.
  std::vector<CampaignScenario> variants;
  for (const std::string& variant : options.variants) {
    const std::size_t eq = variant.find('=');
    const std::string name = variant.substr(0, eq);
    const nlohmann::json patch = nlohmann::json::parse(variant.substr(eq + 1));
    for (const CampaignScenario& base : scenarios) {
      nlohmann::json doc = nlohmann::json::parse(std::ifstream(base.path));
      doc.merge_patch(patch);
      CampaignScenario copy{base.path, ParseScenarioText(
                                           doc.dump(), std::filesystem::path(base.path).parent_path().string())};
      copy.scenario.site.name += "/" + name;
      variants.push_back(std::move(copy));
    }
  }
  scenarios = WithStrategies(scenarios, strategies);
  scenarios.insert(scenarios.end(), variants.begin(), variants.end());
  std::fprintf(stderr, "swarmtwin-campaign: %zu scenario(s) x %d trials, seeds %llu..%llu\n",
               scenarios.size(), options.campaign.trials,
               static_cast<unsigned long long>(options.campaign.seed0),
               static_cast<unsigned long long>(options.campaign.seed0 +
                                               static_cast<std::uint64_t>(options.campaign.trials) - 1));
  const CampaignResult result = RunCampaign(
      scenarios, options.campaign, [&](const TrialMetrics& t, int done, int total) {
        if (options.quiet) return;
        std::fprintf(stderr,
                     "swarmtwin-campaign: [%d/%d] %s seed %llu: coverage time %s s, %s sources, "
                     "%d stuck\n",
                     done, total, t.scenario.c_str(), static_cast<unsigned long long>(t.seed),
                     t.time_to_threshold_s ? std::to_string(static_cast<int>(*t.time_to_threshold_s)).c_str() : "-",
                     t.all_sources_found() ? "all" : "NOT all", t.stuck_robots);
      });

  std::filesystem::create_directories(options.out_dir);
  const std::string dir = options.out_dir;
  WriteFile(dir + "/campaign.csv", [&](std::ostream& out) { WriteTrialsCsv(out, result); });
  WriteFile(dir + "/campaign_summary.csv", [&](std::ostream& out) { WriteSummaryCsv(out, result); });
  WriteFile(dir + "/campaign.json", [&](std::ostream& out) { out << ToJson(result, options.campaign).dump(1) << "\n"; });
  if (options.generate == 0) {
    WriteFile(dir + "/fig6.svg", [&](std::ostream& out) {
      WriteBoxPlotSvg(out, "swarmtwin campaign: paper Fig. 6 metrics", Fig6Rows(result));
    });
    PrintTables(stdout, result);
    PrintHeadline(stdout, result);
  }
  PrintStrategySummary(stdout, result);
  std::printf("\nwall %.1f s with %d worker(s): %.0f mission seconds, %.0fx real time overall\n",
              result.wall_s, result.jobs, result.simulated_s, result.simulated_s / std::max(result.wall_s, 1e-9));
  std::printf("wrote %s/campaign.csv, campaign_summary.csv, campaign.json (and fig6.svg unless generated)\n", dir.c_str());

  if (options.dds_check_sim.empty()) return kExitOk;
  int mismatches = 0;
  std::printf("\nDDS check: swarmtwin-sim (robots over Fast DDS) vs in process, first seed of each scenario\n");
  for (std::size_t s = 0; s < result.scenarios.size(); ++s) {
    const TrialMetrics& trial = result.scenarios[s].trials.front();
    const DdsCheckResult check = CheckAgainstDds(
        options.dds_check_sim, result.scenarios[s].path, trial, dir,
        std::chrono::seconds(static_cast<std::int64_t>(options.dds_check_timeout_s)));
    std::printf("  %s seed %llu: %s (time to threshold %s s, %zu sources compared, sim %.1f s wall)\n",
                check.scenario.c_str(), static_cast<unsigned long long>(check.seed),
                check.identical() ? "identical" : "DIFFERENT",
                trial.time_to_threshold_s ? std::to_string(*trial.time_to_threshold_s).c_str() : "-",
                trial.sources.size(), check.sim_wall_s);
    for (const std::string& d : check.differences) std::printf("    %s\n", d.c_str());
    if (!check.identical()) ++mismatches;
  }
  return mismatches == 0 ? kExitOk : kExitCheckFailed;
}

}  // namespace
}  // namespace swarmtwin::experiments

int main(int argc, char** argv) {
  swarmtwin::experiments::Options options;
  CLI::App app{
      "swarmtwin-campaign: the paper's experiments. Runs M trials of each scenario (seeds seed0 ..\n"
      "seed0+M-1) in process on a thread pool, prints the Fig. 6 metrics per scenario and writes\n"
      "DIR/campaign.csv (one row per trial), campaign_summary.csv, campaign.json and fig6.svg."};
  app.add_option("--scenario", options.scenarios, "scenario JSON (repeat for several)")
      ->check(CLI::ExistingFile);
  app.add_option("--generate", options.generate,
                 "also run N generated scenarios (saved to DIR/generated/; one trial each unless "
                 "--trials is given; no per-scenario tables or fig6.svg)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--seed", options.generator_seed, "seed of the generated scenarios")
      ->capture_default_str();
  app.add_option("--strategy", options.strategies,
                 "controller.strategy to run every scenario with (repeat for side by side on the "
                 "same seeds: --strategy paper --strategy sweep); default: each scenario's own")
      ->check([](const std::string& name) {
        return swarmtwin::StrategyFromString(name)
                   ? std::string()
                   : "expected one of " + std::string(swarmtwin::kStrategyNames) + ", got \"" + name + "\"";
      });
  app.add_option("--variant", options.variants,
                 "NAME=JSON: also run every scenario with this JSON merge patch (RFC 7386) applied to its "
                 "file, as scenario/NAME (repeat for several), e.g. 'explain={\"controller\":{\"strategy\":"
                 "\"sweep\",\"sweep\":{\"explain_declared\":true}}}'")
      ->check([](const std::string& text) {
        const std::size_t eq = text.find('=');
        if (eq == std::string::npos || eq == 0) return std::string("expected NAME=JSON, got \"" + text + "\"");
        const nlohmann::json patch = nlohmann::json::parse(text.substr(eq + 1), nullptr, false);
        if (patch.is_discarded() || !patch.is_object()) {
          return "the patch of " + text.substr(0, eq) + " is not a JSON object: \"" + text.substr(eq + 1) + "\"";
        }
        return std::string();
      });
  app.add_option("--trials", options.campaign.trials, "trials per scenario")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--seed0", options.campaign.seed0, "seed of the first trial")->capture_default_str();
  app.add_option("--jobs", options.campaign.jobs, "worker threads (0: one per hardware thread)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--out", options.out_dir, "output folder")->capture_default_str();
  app.add_option("--stuck-ticks", options.campaign.stuck.still_ticks,
                 "a robot still for this many consecutive ticks (not PAUSED/DONE) is stuck")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--dds-check", options.dds_check_sim,
                 "path of swarmtwin-sim: rerun the first seed of each scenario over DDS and compare "
                 "(exit 5 if different); run inside tests/isolated.sh")
      ->check(CLI::ExistingFile);
  app.add_option("--dds-check-timeout", options.dds_check_timeout_s, "seconds per simulator run")
      ->check(CLI::Range(1.0, 86400.0))
      ->capture_default_str();
  app.add_flag("--quiet", options.quiet, "no line per finished trial");
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  if (options.scenarios.empty() && options.generate == 0) {
    std::fprintf(stderr, "swarmtwin-campaign: give --scenario FILE (repeatable) or --generate N\n");
    return swarmtwin::kExitBadArguments;
  }
  if (options.generate > 0 && app.count("--trials") == 0) options.campaign.trials = 1;
  if (!options.dds_check_sim.empty() && !options.strategies.empty()) {
    // The simulator reruns the scenario file as it is, with the file's own strategy.
    std::fprintf(stderr, "swarmtwin-campaign: --dds-check cannot be combined with --strategy; give a "
                         "scenario file whose controller.strategy is set instead\n");
    return swarmtwin::kExitBadArguments;
  }
  try {
    return swarmtwin::experiments::Run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-campaign: %s\n", e.what());
    return swarmtwin::ExitCodeFor(e);
  }
}
