#include "services/controller/peak_bracket.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

Uv Around(const Uv& centre, double radius, double angle) {
  return centre + radius * Uv(std::cos(angle), std::sin(angle));
}

double Peak(const Uv& uv) { return 5e-4 * std::exp(-(uv - Uv(2.0, 2.0)).squaredNorm() / 0.02); }

constexpr int kSectors = PeakBracketParams{}.sectors;  // 8: 45° each

// The direction of the middle of a sector.
double MidSector(int sector) { return (sector + 0.5) * 2.0 * std::numbers::pi / kSectors; }

TEST(PeakBracketTest, PeakIsCompleteOnceEverySectorHasALowerReading) {
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});
  bracket.Add(surface, Uv(2.0, 2.0), Peak(Uv(2.0, 2.0)));
  for (int sector = 0; sector < kSectors; ++sector) {
    EXPECT_FALSE(bracket.Complete(surface)) << sector;
    const Uv uv = Around(Uv(2.0, 2.0), 0.2, MidSector(sector));
    bracket.Add(surface, uv, Peak(uv));
  }
  EXPECT_TRUE(bracket.Complete(surface));
  EXPECT_EQ(bracket.sector_mask(), (1u << kSectors) - 1u);
  EXPECT_EQ(*bracket.best_uv_S(), Uv(2.0, 2.0));
}

TEST(PeakBracketTest, SlopeIsNeverComplete) {
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});
  const auto slope = [](const Uv& uv) { return 1e-4 + 1e-3 * uv.x(); };
  bracket.Add(surface, Uv(2.0, 2.0), slope(Uv(2.0, 2.0)));
  for (int round = 0; round < 3; ++round) {
    for (int sector = 0; sector < kSectors; ++sector) {
      const Uv uv = Around(*bracket.best_uv_S(), 0.1, MidSector(sector));
      bracket.Add(surface, uv, slope(uv));
    }
  }
  EXPECT_FALSE(bracket.Complete(surface));
  EXPECT_GT(bracket.best_uv_S()->x(), 2.1);  // the best moved uphill
}

TEST(PeakBracketTest, ReadingsWithinTheLowerMarginDoNotCount) {
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});  // lower margin 1e-5
  bracket.Add(surface, Uv(2.0, 2.0), 1e-4);
  bracket.Add(surface, Uv(2.1, 2.0), 1e-4 - 5e-6);
  EXPECT_EQ(bracket.sector_mask(), 0u);
  bracket.Add(surface, Uv(2.1, 2.0), 1e-4 - 2e-5);
  EXPECT_EQ(bracket.sector_mask(), 1u);
}

TEST(PeakBracketTest, ReadingsOutsideTheRingDoNotCount) {
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});  // ring [0.05, 0.4] m
  bracket.Add(surface, Uv(2.0, 2.0), 1e-4);
  bracket.Add(surface, Uv(2.02, 2.0), 1e-5);
  bracket.Add(surface, Uv(2.5, 2.0), 1e-5);
  EXPECT_EQ(bracket.sector_mask(), 0u);
}

TEST(PeakBracketTest, ClearImprovementResetsTheSectors) {
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});
  bracket.Add(surface, Uv(2.0, 2.0), 1e-4);
  bracket.Add(surface, Uv(2.1, 2.0), 5e-5);
  ASSERT_NE(bracket.sector_mask(), 0u);
  bracket.Add(surface, Uv(1.9, 2.0), 2e-4);
  EXPECT_EQ(bracket.sector_mask(), 0u);
  EXPECT_EQ(*bracket.best_uv_S(), Uv(1.9, 2.0));
}

TEST(PeakBracketTest, SectorsBlockedByAWallCountButHalfMustBeProbed) {
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});
  const Uv best(2.0, 0.05);  // 5 cm from the v = 0 wall: the four lower sectors are blocked
  bracket.Add(surface, best, 1e-4);
  for (int sector = 0; sector < 3; ++sector) bracket.Add(surface, Around(best, 0.2, MidSector(sector)), 5e-5);
  EXPECT_FALSE(bracket.Complete(surface));
  bracket.Add(surface, Around(best, 0.2, MidSector(3)), 5e-5);
  EXPECT_TRUE(bracket.Complete(surface));
}

TEST(PeakBracketTest, AnObstacleBesideTheBestDoesNotBlockASector) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{0.5, 1.7, 1.9, 2.1});
  PeakBracket bracket(PeakBracketParams{});
  const Uv best(1.2, 1.82);  // 8 cm below the ridge: the upper sectors' probe points are in it
  bracket.Add(surface, best, 1e-4);
  for (int sector = 4; sector < kSectors; ++sector) bracket.Add(surface, Around(best, 0.2, MidSector(sector)), 5e-5);
  bracket.Add(surface, best + Uv(0.1, 0.03), 5e-5);   // sector 0
  bracket.Add(surface, best + Uv(-0.1, 0.03), 5e-5);  // sector 3
  EXPECT_FALSE(bracket.Complete(surface));  // could be a shadow edge: nothing lower towards it
  bracket.Add(surface, best + Uv(0.03, 0.06), 5e-5);  // 2 cm from the ridge, where a body fits
  EXPECT_FALSE(bracket.Complete(surface));            // sector 2 still open
  bracket.Add(surface, best + Uv(-0.03, 0.06), 5e-5);
  EXPECT_TRUE(bracket.Complete(surface));
}

TEST(PeakBracketTest, AnUphillDirectionBesideALowerReadingInItsSectorKeepsThePeakOpen) {
  // The best sits on a narrow ridge rising at 30° (a shadow edge's kind of field): a lower
  // reading at 5° and 60° would have closed a 60° sector [0°, 60°); in 45° sectors the
  // direction at 30° falls in [0°, 45°) with the 5° reading, and [45°, 90°) gets the 60° one,
  // so the peak closes only where a reading was taken on each side of the ridge's direction.
  const PlaneSurface surface(4.0, 4.0);
  PeakBracket bracket(PeakBracketParams{});
  const Uv best(2.0, 2.0);
  bracket.Add(surface, best, 1e-4);
  for (int sector = 2; sector < kSectors; ++sector) bracket.Add(surface, Around(best, 0.2, MidSector(sector)), 5e-5);
  bracket.Add(surface, Around(best, 0.2, 5.0 * std::numbers::pi / 180.0), 5e-5);
  EXPECT_FALSE(bracket.Complete(surface));
  bracket.Add(surface, Around(best, 0.2, 60.0 * std::numbers::pi / 180.0), 5e-5);
  EXPECT_TRUE(bracket.Complete(surface));
  PeakBracketParams six;
  six.sectors = 6;
  PeakBracket coarse(six);
  coarse.Add(surface, best, 1e-4);
  for (int sector = 1; sector < 6; ++sector) {
    coarse.Add(surface, Around(best, 0.2, (sector + 0.5) * std::numbers::pi / 3.0), 5e-5);
  }
  coarse.Add(surface, Around(best, 0.2, 5.0 * std::numbers::pi / 180.0), 5e-5);
  EXPECT_TRUE(coarse.Complete(surface));  // 60° sectors: the 5° reading closed the ridge's sector
}

}  // namespace
}  // namespace swarmtwin
