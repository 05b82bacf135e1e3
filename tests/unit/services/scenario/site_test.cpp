#include "services/scenario/site.hpp"

#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swarmtwin {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/" + name;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseMissionSiteText(text);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    return e.what();
  }
  ADD_FAILURE() << "expected an Error for " << text;
  return "";
}

TEST(MissionSiteTest, ReadsWhatTheTwinNeedsFromScenarioTwo) {
  const MissionSite site = LoadMissionSiteFile(ScenarioPath("scenario-2.json"));
  EXPECT_EQ(site.name, "scenario-2");
  EXPECT_EQ(site.surface.kind, "cylinder");
  EXPECT_EQ(site.obstacles.size(), 3u);
  ASSERT_EQ(site.ground_truth_uv_S.size(), 3u);
  EXPECT_EQ(site.ground_truth_uv_S[0], Uv(2.0, 3.0));
  EXPECT_DOUBLE_EQ(site.completion_coverage, 0.8);
  EXPECT_DOUBLE_EQ(site.coverage.resolution_m, 0.1);
  const auto surface = BuildSurface(site);
  EXPECT_FALSE(surface->IsInspectable(Uv(2.8, 2.0)));  // inside the axial ridge
}

TEST(MissionSiteTest, LeavesTheSimulatorsKeysToTheSimulator) {
  // A typo inside the robots' section is the simulator's error to report, not the twin's.
  const MissionSite site = ParseMissionSiteText(
      R"({"name": "s", "robots": {"cout": 3}, "controller": {"coverage_threshold": 0.6, "levy": {}}})");
  EXPECT_DOUBLE_EQ(site.completion_coverage, 0.6);
}

TEST(MissionSiteTest, RejectsUnknownTopLevelKeysWithTheValidOnes) {
  const std::string message = ErrorOf(R"({"name": "s", "surfce": {}})");
  EXPECT_NE(message.find("/surfce: unknown key (expected one of: name, description, surface"),
            std::string::npos)
      << message;
}

TEST(MissionSiteTest, RejectsACompletionCoverageOutsideZeroToOne) {
  EXPECT_EQ(ErrorOf(R"({"name": "s", "controller": {"coverage_threshold": 1.5}})"),
            "/controller/coverage_threshold: expected a number in (0, 1], got 1.5");
}

TEST(MissionSiteTest, RejectsASourceOffThePatch) {
  EXPECT_EQ(ErrorOf(R"({"name": "s", "sources": [{"uv_m": [5, 1]}]})"),
            "/sources/0/uv_m: expected a point of the patch [0, 4] x [0, 4], got [5,1]");
}

TEST(MissionSiteTest, RejectsANumberTooLargeForADoubleAsInvalidJson) {
  // Found by fuzzing: nlohmann's out_of_range (406) escaped the loader instead of an Error.
  const std::string message = ErrorOf(R"({"name": "x", "coverage": {"resolution_m": 5e888}})");
  EXPECT_EQ(message.rfind("/: invalid JSON: ", 0), 0u) << message;
  EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
}

TEST(MissionSiteTest, NamesTheFileThatCannotBeRead) {
  try {
    LoadMissionSiteFile("/nonexistent/s.json");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_STREQ(e.what(), "LoadMissionSiteFile: cannot read scenario file '/nonexistent/s.json'");
  }
}

}  // namespace
}  // namespace swarmtwin
