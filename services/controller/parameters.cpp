#include "services/controller/parameters.hpp"

#include <algorithm>
#include <concepts>
#include <type_traits>
#include <utility>

#include "services/common/format.hpp"

namespace swarmtwin {
namespace {

// The member that the chain of member pointers reaches from params: (params.*a).*b ...
template <auto... Members, typename Params>
auto& MemberOf(Params& params) {
  return (params.*....*Members);
}

// One row for the member ControllerParams::*Members...; its kind from the member's type.
template <auto... Members>
ControllerParameter Row(std::string_view key, Range range, std::string_view unit, std::string_view meaning,
                        Range (*bound)(const Range&, const ControllerParams&) = nullptr,
                        std::string_view bound_text = {}) {
  using T = std::remove_cvref_t<decltype(MemberOf<Members...>(std::declval<ControllerParams&>()))>;
  ParameterKind kind = ParameterKind::kNumber;
  if constexpr (std::same_as<T, bool>) {
    kind = ParameterKind::kBool;
  } else if constexpr (std::integral<T>) {
    kind = ParameterKind::kInteger;
  } else {
    static_assert(std::floating_point<T>, "a parameter is a number, an integer or a bool");
  }
  return ControllerParameter{
      key, kind, range, unit, meaning, bound, bound_text,
      [](const ControllerParams& params) { return static_cast<double>(MemberOf<Members...>(params)); },
      [](ControllerParams& params, double value) { MemberOf<Members...>(params) = static_cast<T>(value); }};
}

// The bounds that other values set. A range's closed bound becomes open where the relation is
// strict.
Range AboveLevyMinLength(const Range& range, const ControllerParams& params) {
  return Range{std::max(range.min, params.levy.min_length_m), range.max, true, range.max_open};
}
Range AboveProbeMin(const Range& range, const ControllerParams& params) {
  return Range{std::max(range.min, params.confirmation.bracket.probe_min_m), range.max, true, range.max_open};
}

const std::vector<ControllerParameter>& Table() {
  static const std::vector<ControllerParameter> table = {
      Row<&ControllerParams::levy, &LevyWalkParams::exponent_mu>("levy.exponent_mu", Range{1.0, 3.0, true, false}, "",
          "exponent μ of the Lévy walk's truncated power law p(L) ∝ L^-μ"),
      Row<&ControllerParams::levy, &LevyWalkParams::min_length_m>("levy.min_length_m", Positive(100.0), "m",
          "shortest Lévy walk"),
      Row<&ControllerParams::levy, &LevyWalkParams::max_length_m>("levy.max_length_m", Positive(1000.0), "m",
          "longest Lévy walk", AboveLevyMinLength, "above levy.min_length_m"),
      Row<&ControllerParams::cue, &CueParams::k_sigma>("cue.k_sigma", Positive(1000.0), "sigma",
          "a reading above the background by this many noise σ is a cue"),
      Row<&ControllerParams::cue, &CueParams::background_mps2>("cue.background_mps2", Closed(0.0, 100.0), "m/s^2",
          "the background the cue threshold starts from (default: the field's)"),
      Row<&ControllerParams::cue, &CueParams::noise_sigma_mps2>("cue.noise_sigma_mps2", Closed(0.0, 100.0), "m/s^2",
          "the noise σ the robot assumes (default: the sensor's)"),
      Row<&ControllerParams::pso, &PsoParams::inertia>("pso.inertia", Closed(0.0, 10.0), "",
          "ω of eq. 1"),
      Row<&ControllerParams::pso, &PsoParams::c1>("pso.c1", Closed(0.0, 10.0), "",
          "c1 of eq. 1: the pull to the robot's own best reading"),
      Row<&ControllerParams::pso, &PsoParams::c2>("pso.c2", Closed(0.0, 10.0), "",
          "c2 of eq. 1: the pull to the niche's best reading"),
      Row<&ControllerParams::pso, &PsoParams::min_step_m>("pso.min_step_m", Closed(0.0, 10.0), "m",
          "a PSO step shorter than this is a random step of this length (at most a gait step)"),
      Row<&ControllerParams::niche, &NicheParams::recruit_retry_steps>("niche.recruit_retry_steps", Closed(1.0, 1e6), "steps",
          "an unanswered recruit request is sent to the next free neighbour after this"),
      Row<&ControllerParams::niche, &NicheParams::approach_timeout_steps>("niche.approach_timeout_steps", Closed(1.0, 1e6), "steps",
          "a recruit still walking to its niche after this starts PSO where it is"),
      Row<&ControllerParams::niche, &NicheParams::approach_arrival_radius_m>("niche.approach_arrival_radius_m", Positive(10.0), "m",
          "a recruit this close to the niche's best starts PSO"),
      Row<&ControllerParams::niche, &NicheParams::max_pso_steps>("niche.max_pso_steps", Closed(1.0, 1e6), "steps",
          "a niche not confirmed within this is abandoned"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::radius_m>("confirmation.radius_m", Positive(10.0), "m",
          "the members' best readings lie within this of each other to confirm"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::bracket, &PeakBracketParams::sectors>("confirmation.sectors", Closed(3.0, 32.0), "",
          "sectors around the best reading that each need a lower reading"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::bracket, &PeakBracketParams::probe_min_m>("confirmation.probe_min_m", Positive(10.0), "m",
          "inner radius of the ring of readings that bracket the best"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::bracket, &PeakBracketParams::probe_max_m>("confirmation.probe_max_m", Positive(100.0), "m",
          "outer radius of that ring", AboveProbeMin, "above confirmation.probe_min_m"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::bracket, &PeakBracketParams::improvement_margin_mps2>("confirmation.improvement_margin_mps2", Closed(0.0, 100.0), "m/s^2",
          "a reading beating the best by more than this resets the sectors"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::bracket, &PeakBracketParams::lower_margin_mps2>("confirmation.lower_margin_mps2", Closed(0.0, 100.0), "m/s^2",
          "a sector counts only a reading lower than the best by more than this"),
      Row<&ControllerParams::confirmation, &ConfirmationParams::bracket, &PeakBracketParams::blocked_clearance_m>("confirmation.blocked_clearance_m", Closed(0.0, 10.0), "m",
          "a sector whose probe point is this near a wall counts as bracketed"),
      Row<&ControllerParams::exclusion_radius_m>("exclusion_radius_m", Closed(0.0, 100.0), "m",
          "cues this near a declared source or a niche are ignored; the niche's radius"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::window_m>("directed_walk.window_m", Positive(100.0), "m",
          "side of the windows ranked by how uncovered they are"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::stride_m>("directed_walk.stride_m", Positive(100.0), "m",
          "distance between neighbouring windows"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::candidate_windows>("directed_walk.candidate_windows", Closed(1.0, 1e6), "",
          "the least covered windows that take part in the roulette"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::odds_exponent>("directed_walk.odds_exponent", Positive(10.0), "",
          "a window's odds are (1 - covered fraction) to this power"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::arrival_radius_m>("directed_walk.arrival_radius_m", Positive(10.0), "m",
          "the walk ends this near its goal"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::goal_clearance_m>("directed_walk.goal_clearance_m", Closed(0.0, 10.0), "m",
          "goals keep this distance from walls and obstacles"),
      Row<&ControllerParams::directed_walk, &DirectedWalkParams::timeout_factor>("directed_walk.timeout_factor", Positive(100.0), "",
          "the walk gives up after this times its straight-line steps, plus 10"),
      Row<&ControllerParams::planner, &PathPlannerParams::cell_m>("planner.cell_m", Positive(10.0), "m",
          "cell of the wavefront planner's grid"),
      Row<&ControllerParams::planner, &PathPlannerParams::clearance_m>("planner.clearance_m", Closed(0.0, 10.0), "m",
          "planned paths keep this distance from walls and obstacles"),
      Row<&ControllerParams::planner, &PathPlannerParams::lookahead_m>("planner.lookahead_m", Positive(10.0), "m",
          "the robot aims at the path point this far ahead"),
      Row<&ControllerParams::collision, &CollisionAvoidanceParams::wall, &RepulsionParams::weight>("collision_avoidance.wall.weight", Closed(0.0, 1.0), "",
          "c_weight of eq. 2 for the repulsion of a wall"),
      Row<&ControllerParams::collision, &CollisionAvoidanceParams::wall, &RepulsionParams::threshold_m>("collision_avoidance.wall.threshold_m", Positive(10.0), "m",
          "a wall nearer than this repels (the CA state)"),
      Row<&ControllerParams::collision, &CollisionAvoidanceParams::obstacle, &RepulsionParams::weight>("collision_avoidance.obstacle.weight", Closed(0.0, 1.0), "",
          "c_weight of eq. 2 for the repulsion of an obstacle"),
      Row<&ControllerParams::collision, &CollisionAvoidanceParams::obstacle, &RepulsionParams::threshold_m>("collision_avoidance.obstacle.threshold_m", Positive(10.0), "m",
          "an obstacle nearer than this repels (the CA state)"),
      Row<&ControllerParams::collision, &CollisionAvoidanceParams::robot, &RepulsionParams::weight>("collision_avoidance.robot.weight", Closed(0.0, 1.0), "",
          "c_weight of eq. 2 for the repulsion of a robot"),
      Row<&ControllerParams::collision, &CollisionAvoidanceParams::robot, &RepulsionParams::threshold_m>("collision_avoidance.robot.threshold_m", Positive(10.0), "m",
          "a robot nearer than this repels (the CA state)"),
      Row<&ControllerParams::wait_for_start>("wait_for_start", Closed(0.0, 1.0), "",
          "start paused until the operator's start command"),
      Row<&ControllerParams::sweep, &SweepParams::plan, &SweepPlanParams::lane_spacing_m>("sweep.lane_spacing_m", Positive(10.0), "m",
          "distance between the sweep's lanes"),
      Row<&ControllerParams::sweep, &SweepParams::plan, &SweepPlanParams::side_clearance_m>("sweep.side_clearance_m", Positive(10.0), "m",
          "lanes keep this distance from side walls and obstacles"),
      Row<&ControllerParams::sweep, &SweepParams::plan, &SweepPlanParams::end_clearance_m>("sweep.end_clearance_m", Positive(10.0), "m",
          "lanes end this far from end walls and obstacles"),
      Row<&ControllerParams::sweep, &SweepParams::plan, &SweepPlanParams::point_spacing_m>("sweep.point_spacing_m", Positive(10.0), "m",
          "distance between a lane's waypoints"),
      Row<&ControllerParams::sweep, &SweepParams::right_of_way, &RightOfWayParams::distance_m>("sweep.right_of_way_distance_m", Positive(10.0), "m",
          "a robot ahead within this has right of way"),
      Row<&ControllerParams::sweep, &SweepParams::right_of_way, &RightOfWayParams::cone_rad>("sweep.right_of_way_cone_rad", Positive(1.5707963267948966), "rad",
          "half-angle of the cone ahead in which a robot has right of way"),
      Row<&ControllerParams::sweep, &SweepParams::right_of_way, &RightOfWayParams::max_wait_steps>("sweep.max_wait_steps", Closed(0.0, 1000.0), "steps",
          "a robot waits at most this long for another's right of way"),
      Row<&ControllerParams::sweep, &SweepParams::arrival_radius_m>("sweep.arrival_radius_m", Positive(10.0), "m",
          "a lane's waypoint is reached this near it"),
      Row<&ControllerParams::sweep, &SweepParams::direct_m>("sweep.direct_m", Positive(10.0), "m",
          "a waypoint nearer than this is walked to directly, not planned"),
      Row<&ControllerParams::sweep, &SweepParams::point_timeout_steps>("sweep.point_timeout_steps", Closed(1.0, 1e6), "steps",
          "a waypoint not reached within this is skipped"),
      Row<&ControllerParams::sweep, &SweepParams::cue_fall_sigmas>("sweep.cue_fall_sigmas", Positive(1000.0), "sigma",
          "a cue followed along a lane starts PSO once a reading falls this far below its best"),
      Row<&ControllerParams::sweep, &SweepParams::track_steps>("sweep.track_steps", Closed(1.0, 1e6), "steps",
          "or after following it this long"),
      Row<&ControllerParams::sweep, &SweepParams::exclusion_radius_m>("sweep.exclusion_radius_m", Positive(100.0), "m",
          "exclusion_radius_m under the sweep"),
      Row<&ControllerParams::sweep, &SweepParams::declared_exclusion_m>("sweep.declared_exclusion_m", Positive(100.0), "m",
          "the exclusion radius around declared sources under the sweep"),
      Row<&ControllerParams::sweep, &SweepParams::recruit_delay_steps>("sweep.recruit_delay_steps", Closed(0.0, 1e6), "steps",
          "a niche's initiator recruits after this many PSO steps"),
      Row<&ControllerParams::sweep, &SweepParams::peak_band_sigmas>("sweep.peak_band_sigmas", Positive(1000.0), "sigma",
          "the declared position is the centroid of the readings within this of the best"),
      Row<&ControllerParams::sweep, &SweepParams::explain_declared>("sweep.explain_declared", Closed(0.0, 1.0), "",
          "readings are taken minus what the declared sources' models explain"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::model_uncertainty>("sweep.model_uncertainty", Closed(0.0, 100.0), "",
          "a cue near a declared source stands this fraction of the model above the threshold"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::radius_m>("sweep.model_radius_m", Positive(100.0), "m",
          "readings within this of a declared source are fitted to its model"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::floor_sigmas>("sweep.model_floor_sigmas", Positive(1000.0), "sigma",
          "only readings this far above the background are fitted"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::prior_sigma_u_m>("sweep.model_prior_sigma_u_m", Positive(100.0), "m",
          "the model's prior width along u"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::prior_sigma_v_m>("sweep.model_prior_sigma_v_m", Positive(100.0), "m",
          "the model's prior width along v"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::prior_weight>("sweep.model_prior_weight", Positive(1e6), "",
          "the prior is worth this many readings"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::trim_sigmas>("sweep.model_trim_sigmas", Positive(1000.0), "sigma",
          "a reading this far above the model belongs to something else"),
      Row<&ControllerParams::sweep, &SweepParams::declared_field, &DeclaredFieldParams::max_readings>("sweep.model_max_readings", Closed(1.0, 1e7), "",
          "readings kept for the fits at most"),
      Row<&ControllerParams::sweep, &SweepParams::joint_fit>("sweep.joint_fit", Closed(0.0, 1.0), "",
          "a peak near a declared source is declared only if a joint fit needs a source there"),
      Row<&ControllerParams::sweep, &SweepParams::joint_min_chi2_drop>("sweep.joint_min_chi2_drop", Closed(0.0, 1e12), "",
          "the chi2 a fit's added source must remove"),
      Row<&ControllerParams::sweep, &SweepParams::joint, &JointFitParams::max_shift_m>("sweep.joint_max_shift_m", Positive(100.0), "m",
          "a fitted centre moves at most this far from where it started"),
      Row<&ControllerParams::sweep, &SweepParams::joint, &JointFitParams::adequate_chi2>("sweep.joint_adequate_chi2", Positive(1e12), "",
          "a fit with chi2 at most this per reading explains the readings"),
      Row<&ControllerParams::sweep, &SweepParams::joint, &JointFitParams::max_extra_sources>("sweep.joint_max_extra_sources", Closed(0.0, 100.0), "",
          "undeclared sources a joint fit may add"),
      Row<&ControllerParams::sweep, &SweepParams::joint, &JointFitParams::split_radius_m>("sweep.joint_split_radius_m", Positive(100.0), "m",
          "readings within this of a peak are fitted as one source and as two"),
      Row<&ControllerParams::sweep, &SweepParams::revisit>("sweep.revisit", Closed(0.0, 1.0), "",
          "a robot done with its lanes walks back to readings the models leave unexplained"),
      Row<&ControllerParams::sweep, &SweepParams::revisit_radius_m>("sweep.revisit_radius_m", Positive(100.0), "m",
          "a revisit goes farther than this from every earlier one"),
      Row<&ControllerParams::sweep, &SweepParams::max_revisits>("sweep.max_revisits", Closed(0.0, 1000.0), "",
          "revisits per robot at most"),
      Row<&ControllerParams::sweep, &SweepParams::split_peaks>("sweep.split_peaks", Closed(0.0, 1.0), "",
          "a peak about to be declared is fitted as one source and as two"),
      Row<&ControllerParams::sweep, &SweepParams::refine_declarations>("sweep.refine_declarations", Closed(0.0, 1.0), "",
          "a robot done with its lanes refits its declarations and declares them again where they moved"),
      Row<&ControllerParams::sweep, &SweepParams::refine_min_shift_m>("sweep.refine_min_shift_m", Positive(10.0), "m",
          "a refinement moves a declaration at least this far"),
      Row<&ControllerParams::sweep, &SweepParams::declare_fitted>("sweep.declare_fitted", Closed(0.0, 1.0), "",
          "a neighbour that a refinement's fit needs is declared at its fitted centre"),
      Row<&ControllerParams::sweep, &SweepParams::refit_period_steps>("sweep.refit_period_steps", Closed(1.0, 1e6), "steps",
          "the models are refitted at most once per this"),
  };
  return table;
}

std::string KindText(ParameterKind kind) {
  switch (kind) {
    case ParameterKind::kNumber: return "number";
    case ParameterKind::kInteger: return "integer";
    case ParameterKind::kBool: return "bool";
  }
  return "?";
}

}  // namespace

std::string ControllerParameter::Check(const ControllerParams& params) const {
  const double value = get(params);
  const Range allowed = RangeIn(params);
  if (kind == ParameterKind::kBool || allowed.Contains(value)) return {};
  return ExpectedText(allowed, value, kind == ParameterKind::kInteger);
}

std::span<const ControllerParameter> ControllerParameters() { return Table(); }

std::vector<std::string> ControllerParameterNamesUnder(std::string_view prefix) {
  std::vector<std::string> names;
  for (const ControllerParameter& parameter : Table()) {
    if (!parameter.key.starts_with(prefix)) continue;
    const std::string_view rest = parameter.key.substr(prefix.size());
    std::string name(rest.substr(0, rest.find('.')));
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(std::move(name));
  }
  return names;
}

std::string ControllerParametersMarkdown() {
  const ControllerParams defaults;
  std::string text = "| key | kind | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const ControllerParameter& parameter : Table()) {
    const double value = parameter.get(defaults);
    const std::string shown = parameter.kind == ParameterKind::kBool ? (value != 0.0 ? "true" : "false")
                                                                    : FormatNumber(value);
    std::string range;
    if (parameter.kind != ParameterKind::kBool) {
      range = parameter.range.Text();
      if (range.starts_with("in ")) range.erase(0, 3);
    }
    if (!parameter.bound_text.empty()) range += ", " + std::string(parameter.bound_text);
    text += "| `" + std::string(parameter.key) + "` | " + KindText(parameter.kind) + " | " + shown + " | " +
            range + " | " + std::string(parameter.unit) + " | " + std::string(parameter.meaning) + " |\n";
  }
  return text;
}

}  // namespace swarmtwin
