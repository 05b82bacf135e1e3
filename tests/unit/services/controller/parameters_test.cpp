// The controller's parameter table (services/controller/parameters.hpp): every row's default in
// its range, every value outside it rejected by ControllerParams::Validate naming the key, the
// bounds that other values set, and the README's key list equal to the table.
#include "services/controller/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

std::string ValidationError(const ControllerParams& params) {
  try {
    params.Validate();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    return e.what();
  }
  return "";
}

TEST(ControllerParametersTest, EveryKeyIsUniqueAndEveryDefaultIsInItsRange) {
  const ControllerParams defaults;
  std::set<std::string_view> keys;
  for (const ControllerParameter& parameter : ControllerParameters()) {
    EXPECT_TRUE(keys.insert(parameter.key).second) << parameter.key;
    EXPECT_EQ(parameter.Check(defaults), "") << parameter.key;
    EXPECT_FALSE(parameter.meaning.empty()) << parameter.key;
    if (parameter.kind == ParameterKind::kInteger) {
      EXPECT_FALSE(parameter.range.min_open || parameter.range.max_open) << parameter.key << ": integer ranges are closed";
    }
  }
  EXPECT_EQ(ValidationError(defaults), "");
}

TEST(ControllerParametersTest, AValueJustOutsideItsRangeIsRejectedNamingTheKeyAndTheRange) {
  for (const ControllerParameter& parameter : ControllerParameters()) {
    if (parameter.kind == ParameterKind::kBool) continue;
    const double step = parameter.kind == ParameterKind::kInteger ? 1.0 : 1e-9 * std::max(1.0, std::abs(parameter.range.max));
    for (const double outside : {parameter.range.min - step, parameter.range.max + step}) {
      ControllerParams params;
      parameter.set(params, outside);
      const std::string error = ValidationError(params);
      EXPECT_EQ(error.rfind("controller." + std::string(parameter.key) + ": expected ", 0), 0u)
          << parameter.key << " = " << outside << ": " << error;
      EXPECT_NE(error.find(parameter.RangeIn(params).Text()), std::string::npos) << error;
    }
  }
}

TEST(ControllerParametersTest, NotANumberIsInNoRange) {
  ControllerParams params;
  params.sweep.declared_field.prior_weight = std::nan("");
  EXPECT_EQ(ValidationError(params), "controller.sweep.model_prior_weight: expected a number in (0, 1000000], got nan");
}

TEST(ControllerParametersTest, TheBoundsOtherValuesSetAreChecked) {
  ControllerParams levy;
  levy.levy.min_length_m = 0.5;
  levy.levy.max_length_m = 0.5;
  EXPECT_EQ(ValidationError(levy), "controller.levy.max_length_m: expected a number in (0.5, 1000], got 0.5");
  ControllerParams ring;
  ring.confirmation.bracket.probe_max_m = 0.01;
  EXPECT_EQ(ValidationError(ring), "controller.confirmation.probe_max_m: expected a number in (0.05, 100], got 0.01");
}

TEST(ControllerParametersTest, TheSetterReachesTheNamedMember) {
  ControllerParams params;
  for (const ControllerParameter& parameter : ControllerParameters()) {
    if (parameter.key == "sweep.right_of_way_cone_rad") parameter.set(params, 0.9);
    if (parameter.key == "confirmation.sectors") parameter.set(params, 12.0);
    if (parameter.key == "sweep.revisit") parameter.set(params, 0.0);
  }
  EXPECT_EQ(params.sweep.right_of_way.cone_rad, 0.9);
  EXPECT_EQ(params.confirmation.bracket.sectors, 12);
  EXPECT_FALSE(params.sweep.revisit);
}

TEST(ControllerParametersTest, NamesUnderAPrefixAreTheKeysNextSegmentsOnce) {
  const std::vector<std::string> collision = ControllerParameterNamesUnder("collision_avoidance.");
  EXPECT_EQ(collision, (std::vector<std::string>{"wall", "obstacle", "robot"}));
  const std::vector<std::string> top = ControllerParameterNamesUnder("");
  EXPECT_EQ(std::count(top.begin(), top.end(), "sweep"), 1);
  EXPECT_EQ(std::count(top.begin(), top.end(), "exclusion_radius_m"), 1);
}

TEST(ControllerParametersTest, TheReadmeListsExactlyTheTable) {
  std::ifstream file(std::string(SWARMTWIN_SOURCE_DIR) + "/services/controller/README.md");
  std::stringstream text;
  text << file.rdbuf();
  const std::string readme = text.str();
  const std::string begin = "<!-- parameters: begin -->\n";
  const std::string end = "<!-- parameters: end -->";
  const std::size_t from = readme.find(begin);
  const std::size_t to = readme.find(end);
  ASSERT_NE(from, std::string::npos) << "services/controller/README.md has no " << begin;
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(readme.substr(from + begin.size(), to - from - begin.size()), ControllerParametersMarkdown())
      << "the table to paste between the markers:\n" << ControllerParametersMarkdown();
}

}  // namespace
}  // namespace swarmtwin
