#include "services/world/vibration_field.hpp"

#include "services/common/error.hpp"

#include "tests/support/error_message.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <unistd.h>

namespace swarmtwin {
namespace {

using test::ErrorMessage;

// A file in the test's temporary folder, removed when the test ends.
class TempFile {
 public:
  explicit TempFile(const std::string& contents) {
    path_ = (std::filesystem::temp_directory_path() /
             ("swarmtwin_field_" + std::to_string(::getpid()) + "_" +
              std::to_string(counter_++) + ".txt"))
                .string();
    std::ofstream(path_) << contents;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

GaussianFieldParams OneSource(const Uv& uv, double transmission = 0.3) {
  GaussianFieldParams params;
  params.sources.push_back(VibrationSource{uv});
  params.obstacle_transmission = transmission;
  return params;
}

TEST(GaussianVibrationFieldTest, DefaultsMatchThePaper) {
  const VibrationSource source;
  // (2 pi 1 Hz)^2 x 0.013 mm = 5.13e-4 m/s^2, rounded to 5e-4.
  EXPECT_NEAR(source.peak_mps2, std::pow(2 * std::numbers::pi * 1.0, 2) * 0.013e-3, 3e-5);
  EXPECT_GT(source.sigma_v_m, source.sigma_u_m);
  const GaussianFieldParams params;
  EXPECT_GT(params.background_mps2, 0.0);
  EXPECT_LT(params.background_mps2, source.peak_mps2);
}

TEST(GaussianVibrationFieldTest, PeakAtTheSourcePlusBackground) {
  const PlaneSurface s(4.0, 4.0);
  const GaussianVibrationField field(s, OneSource(Uv(2.0, 3.0)));
  EXPECT_DOUBLE_EQ(field.AmplitudeAt(Uv(2.0, 3.0)), 5e-4 + 2e-5);
}

TEST(GaussianVibrationFieldTest, SpreadsFurtherAlongTheAxisThanAround) {
  const PlaneSurface s(4.0, 4.0);
  const GaussianVibrationField field(s, OneSource(Uv(2.0, 2.0)));
  const double along_v = field.AmplitudeAt(Uv(2.0, 2.5));
  const double along_u = field.AmplitudeAt(Uv(2.5, 2.0));
  EXPECT_GT(along_v, along_u);
  // Exact anisotropic Gaussian: peak exp(-du^2 / 2 su^2 - dv^2 / 2 sv^2) + background.
  const double expected = 5e-4 * std::exp(-0.5 * (0.3 * 0.3 / (0.35 * 0.35) +
                                                   0.4 * 0.4 / (0.7 * 0.7))) + 2e-5;
  EXPECT_NEAR(field.AmplitudeAt(Uv(2.3, 2.4)), expected, 1e-15);
}

TEST(GaussianVibrationFieldTest, SumsSourcesAndFarFieldIsBackground) {
  const PlaneSurface s(10.0, 10.0);
  GaussianFieldParams params;
  params.sources = {VibrationSource{Uv(1.0, 1.0)}, VibrationSource{Uv(1.2, 1.0)}};
  const GaussianVibrationField field(s, params);
  const GaussianVibrationField first(s, OneSource(Uv(1.0, 1.0)));
  const GaussianVibrationField second(s, OneSource(Uv(1.2, 1.0)));
  EXPECT_NEAR(field.AmplitudeAt(Uv(1.1, 1.3)),
              first.AmplitudeAt(Uv(1.1, 1.3)) + second.AmplitudeAt(Uv(1.1, 1.3)) - 2e-5, 1e-15);
  EXPECT_NEAR(field.AmplitudeAt(Uv(9.0, 9.0)), 2e-5, 1e-12);
}

TEST(GaussianVibrationFieldTest, WrapsAroundAClosedCylinder) {
  const double circumference = 2 * std::numbers::pi * 4.0;
  const CylinderSurface s(4.0, circumference, 4.0);
  const GaussianVibrationField field(s, OneSource(Uv(0.1, 2.0)));
  // 0.2 m across the seam equals 0.2 m the other way.
  EXPECT_NEAR(field.AmplitudeAt(Uv(circumference - 0.1, 2.0)), field.AmplitudeAt(Uv(0.3, 2.0)),
              1e-15);
}

TEST(GaussianVibrationFieldTest, EachObstacleCrossedAttenuatesTheSource) {
  PlaneSurface s(6.0, 4.0);
  s.AddObstacle(RectUv{1.0, 1.2, 0.0, 4.0});
  s.AddObstacle(RectUv{1.6, 1.8, 0.0, 4.0});
  GaussianFieldParams params = OneSource(Uv(0.5, 2.0), 0.3);
  params.sources[0].sigma_u_m = 2.0;
  const GaussianVibrationField field(s, params);
  GaussianFieldParams open_params = params;
  open_params.obstacle_transmission = 1.0;
  const GaussianVibrationField open(s, open_params);
  auto signal = [](const GaussianVibrationField& f, const Uv& uv) {
    return f.AmplitudeAt(uv) - 2e-5;
  };
  // Before the first ridge: no effect. Between them: one crossing. Beyond both: two.
  EXPECT_NEAR(signal(field, Uv(0.9, 2.0)), signal(open, Uv(0.9, 2.0)), 1e-18);
  EXPECT_NEAR(signal(field, Uv(1.4, 2.0)), 0.3 * signal(open, Uv(1.4, 2.0)), 1e-18);
  EXPECT_NEAR(signal(field, Uv(2.5, 2.0)), 0.09 * signal(open, Uv(2.5, 2.0)), 1e-18);
  // A segment passing beside an obstacle is not attenuated.
  PlaneSurface side(6.0, 4.0);
  side.AddObstacle(RectUv{1.0, 1.2, 3.0, 4.0});
  const GaussianVibrationField beside(side, params);
  EXPECT_NEAR(signal(beside, Uv(2.5, 2.0)), signal(open, Uv(2.5, 2.0)), 1e-18);
}

TEST(GaussianVibrationFieldTest, ObstacleAcrossTheSeamAttenuates) {
  const double circumference = 2 * std::numbers::pi * 4.0;
  CylinderSurface s(4.0, circumference, 4.0);
  s.AddObstacle(RectUv{0.0, 0.1, 0.0, 4.0});
  const GaussianVibrationField field(s, OneSource(Uv(circumference - 0.2, 2.0), 0.5));
  CylinderSurface bare(4.0, circumference, 4.0);
  const GaussianVibrationField open(bare, OneSource(Uv(circumference - 0.2, 2.0), 0.5));
  EXPECT_NEAR(field.AmplitudeAt(Uv(0.3, 2.0)) - 2e-5, 0.5 * (open.AmplitudeAt(Uv(0.3, 2.0)) - 2e-5),
              1e-18);
}

TEST(GaussianVibrationFieldTest, RejectsInvalidParamsWithMessages) {
  const PlaneSurface s(4.0, 4.0);
  GaussianFieldParams bad_sigma = OneSource(Uv(1.0, 1.0));
  bad_sigma.sources[0].sigma_v_m = 0.0;
  EXPECT_NE(ErrorMessage([&] { GaussianVibrationField(s, bad_sigma); })
                .find("sources[0].sigma_v_m = 0 is not valid"),
            std::string::npos);
  GaussianFieldParams bad_peak = OneSource(Uv(1.0, 1.0));
  bad_peak.sources[0].peak_mps2 = -1.0;
  EXPECT_NE(ErrorMessage([&] { GaussianVibrationField(s, bad_peak); }).find("peak_mps2 = -1"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] { GaussianVibrationField(s, OneSource(Uv(1.0, 1.0), 1.5)); })
                .find("obstacle_transmission = 1.5 is not valid; expected a value in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] { GaussianVibrationField(s, OneSource(Uv(5.0, 1.0))); })
                .find("sources[0].uv_S = (5, 1) is not a point of the patch"),
            std::string::npos);
  GaussianFieldParams bad_background = OneSource(Uv(1.0, 1.0));
  bad_background.background_mps2 = NAN;
  EXPECT_NE(ErrorMessage([&] { GaussianVibrationField(s, bad_background); })
                .find("background_mps2 = nan"),
            std::string::npos);
  const GaussianVibrationField ok(s, OneSource(Uv(1.0, 1.0)));
  EXPECT_NE(ErrorMessage([&] { ok.AmplitudeAt(Uv(NAN, 0.0)); }).find("is not finite"),
            std::string::npos);
}

TEST(GriddedVibrationFieldTest, ReadsAGridInAnyOrderAndInterpolatesBilinearly) {
  const TempFile file(
      "# u v amplitude\n"
      "1 0 2e-4\n"
      "0 0 0\n"
      "\n"
      "0 1 4e-4   # comment after data\n"
      "1 1 6e-4\n"
      "0 2 0\n"
      "1 2 0\n");
  const GriddedVibrationField field = GriddedVibrationField::FromFile(file.path());
  EXPECT_DOUBLE_EQ(field.AmplitudeAt(Uv(0.0, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(field.AmplitudeAt(Uv(1.0, 1.0)), 6e-4);
  EXPECT_NEAR(field.AmplitudeAt(Uv(0.5, 0.5)), (0 + 2e-4 + 4e-4 + 6e-4) / 4, 1e-18);
  EXPECT_NEAR(field.AmplitudeAt(Uv(0.25, 1.0)), 0.75 * 4e-4 + 0.25 * 6e-4, 1e-18);
  // Outside: clamped to the edge.
  EXPECT_DOUBLE_EQ(field.AmplitudeAt(Uv(5.0, 1.0)), 6e-4);
  EXPECT_DOUBLE_EQ(field.AmplitudeAt(Uv(-3.0, -3.0)), 0.0);
}

TEST(GriddedVibrationFieldTest, MatchesTheGaussianFieldItWasSampledFrom) {
  const PlaneSurface s(4.0, 4.0);
  const GaussianVibrationField gaussian(s, OneSource(Uv(2.0, 2.0)));
  std::string text;
  for (int iv = 0; iv <= 80; ++iv) {
    for (int iu = 0; iu <= 80; ++iu) {
      const Uv uv(iu * 0.05, iv * 0.05);
      char line[96];
      std::snprintf(line, sizeof(line), "%.17g %.17g %.17g\n", uv.x(), uv.y(),
                    gaussian.AmplitudeAt(uv));
      text += line;
    }
  }
  const TempFile file(text);
  const GriddedVibrationField gridded = GriddedVibrationField::FromFile(file.path());
  for (const Uv& uv : {Uv(2.0, 2.0), Uv(1.52, 2.77), Uv(0.01, 3.99)}) {
    EXPECT_NEAR(gridded.AmplitudeAt(uv), gaussian.AmplitudeAt(uv), 2e-6) << uv.transpose();
  }
}

TEST(GriddedVibrationFieldTest, ErrorsNameTheLine) {
  const TempFile malformed("0 0 0\n1 0 0\n0 1 abc\n1 1 0\n");
  const std::string m1 = ErrorMessage([&] { GriddedVibrationField::FromFile(malformed.path()); });
  EXPECT_NE(m1.find("line 3: expected three finite numbers"), std::string::npos) << m1;
  const TempFile negative("0 0 0\n1 0 -1\n0 1 0\n1 1 0\n");
  const std::string m2 = ErrorMessage([&] { GriddedVibrationField::FromFile(negative.path()); });
  EXPECT_NE(m2.find("line 2: amplitude -1 is negative"), std::string::npos) << m2;
  const TempFile extra("0 0 0 7\n");
  EXPECT_NE(ErrorMessage([&] { GriddedVibrationField::FromFile(extra.path()); }).find("line 1:"),
            std::string::npos);
  const TempFile duplicate("0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n");
  const std::string m3 = ErrorMessage([&] { GriddedVibrationField::FromFile(duplicate.path()); });
  EXPECT_NE(m3.find("line 5: point (0, 0) repeats line 1"), std::string::npos) << m3;
  const TempFile missing("0 0 0\n1 0 0\n0 1 0\n");
  const std::string m4 = ErrorMessage([&] { GriddedVibrationField::FromFile(missing.path()); });
  EXPECT_NE(m4.find("no line gives the point (1, 1)"), std::string::npos) << m4;
  const TempFile irregular("0 0 0\n1 0 0\n3 0 0\n0 1 0\n1 1 0\n3 1 0\n");
  const std::string m5 = ErrorMessage([&] { GriddedVibrationField::FromFile(irregular.path()); });
  EXPECT_NE(m5.find("line 2: u = 1 breaks the uniform spacing"), std::string::npos) << m5;
  const std::string m6 = ErrorMessage(
      [] { GriddedVibrationField::FromFile("/nonexistent/field.txt"); }, ErrorCode::kNotFound);
  EXPECT_NE(m6.find("/nonexistent/field.txt"), std::string::npos) << m6;
}

TEST(GriddedVibrationFieldTest, ConstructorRejectsInconsistentGrids) {
  EXPECT_NE(ErrorMessage([] { GriddedVibrationField(0, 0, 1, 1, 2, 2, {0, 0, 0}); })
                .find("got 3 values for a 2 x 2 grid"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([] { GriddedVibrationField(0, 0, 0, 1, 2, 1, {0, 0}); })
                .find("spacing (0, 1)"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([] { GriddedVibrationField(0, 0, 1, 1, 2, 1, {0, -2}); })
                .find("values[1] = -2"),
            std::string::npos);
}

TEST(VibrationSensorTest, SameSeedGivesSameReadings) {
  const PlaneSurface s(4.0, 4.0);
  const GaussianVibrationField field(s, OneSource(Uv(2.0, 2.0)));
  VibrationSensor a(field, SensorParams{}, 42);
  VibrationSensor b(field, SensorParams{}, 42);
  VibrationSensor c(field, SensorParams{}, 43);
  bool any_difference = false;
  for (int i = 0; i < 100; ++i) {
    const Uv uv(0.04 * i, 2.0);
    const double ra = a.Read(uv);
    EXPECT_EQ(ra, b.Read(uv));
    any_difference = any_difference || ra != c.Read(uv);
    EXPECT_GE(ra, 0.0);
  }
  EXPECT_TRUE(any_difference);
}

TEST(VibrationSensorTest, NoiseHasTheConfiguredSpreadAndReadingsAreClampedAtZero) {
  const PlaneSurface s(4.0, 4.0);
  const GaussianVibrationField field(s, OneSource(Uv(2.0, 2.0)));
  VibrationSensor sensor(field, SensorParams{5e-6}, 7);
  const double truth = field.AmplitudeAt(Uv(2.0, 2.0));
  double sum = 0.0;
  double sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double e = sensor.Read(Uv(2.0, 2.0)) - truth;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(sum / n, 0.0, 2e-7);
  EXPECT_NEAR(std::sqrt(sum2 / n), 5e-6, 2e-7);

  GriddedVibrationField zero(0, 0, 1, 1, 1, 1, {0.0});
  VibrationSensor clamped(zero, SensorParams{1e-3}, 1);
  for (int i = 0; i < 100; ++i) EXPECT_GE(clamped.Read(Uv(0, 0)), 0.0);

  VibrationSensor exact(field, SensorParams{0.0}, 1);
  EXPECT_EQ(exact.Read(Uv(2.0, 2.0)), truth);
  EXPECT_NE(ErrorMessage([&] { VibrationSensor(field, SensorParams{-1.0}, 1); })
                .find("noise_sigma_mps2 = -1"),
            std::string::npos);
}

}  // namespace
}  // namespace swarmtwin
