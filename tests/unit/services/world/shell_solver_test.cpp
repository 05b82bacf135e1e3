// The shell solver against mechanics: closed forms it must reach in its limits (flat plate,
// axisymmetric ring load), properties every linear elastic solution has (reciprocity,
// convergence), and the paper's ANSYS case.
#include "services/world/shell_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

constexpr double kPi = std::numbers::pi;

ShellParams Steel() { return ShellParams{}; }  // the paper's case: the defaults

double BendingStiffness(const ShellParams& p) {
  return p.youngs_modulus_pa * std::pow(p.thickness_m, 3) /
         (12.0 * (1.0 - p.poisson_ratio * p.poisson_ratio));
}

ShellLoad PointLoad(double x, double s, double force = 1.0) {
  return {.kind = ShellLoad::Kind::kPoint, .x_m = x, .s_m = s, .amplitude = force};
}

double Peak(const ShellGrid& grid) {
  double peak = 0.0;
  for (const double w : grid.w_m) peak = std::max(peak, std::abs(w));
  return peak;
}

TEST(ShellSolver, CondensedMushtariModesEqualDonnellsEighthOrderEquation) {
  ShellParams static_steel = Steel();
  static_steel.frequency_hz = 0.0;
  const ShellSolver solver(static_steel);
  for (const double alpha : {0.5, 3.0, 20.0, 150.0}) {
    for (const double beta : {0.0, 0.25, 2.0, 40.0, 300.0}) {
      const double mushtari = solver.ModalCompliance(alpha, beta);
      const double donnell = solver.DonnellCompliance(alpha, beta);
      EXPECT_NEAR(mushtari / donnell, 1.0, 1e-9) << "alpha " << alpha << " beta " << beta;
    }
  }
}

TEST(ShellSolver, FlatPlateLimitApproachesPointLoadOnWinklerPlate) {
  // A plate on a Winkler foundation under a point force: w0 = P / (8 sqrt(D k)). The periodic
  // panel (C = 6 m) keeps the circumference finite while the radius goes to infinity; its edges
  // are 15 bending lengths from the load, so the infinite-plate closed form applies.
  ShellParams plate = Steel();
  plate.circumference_m = 6.0;
  plate.frequency_hz = 0.0;  // the closed form is static
  const double closed_form =
      1.0 / (8.0 * std::sqrt(BendingStiffness(plate) * plate.foundation_npm3));
  std::vector<double> ratios;
  for (const double radius : {4.0, 40.0, 400.0, 4000.0, std::numeric_limits<double>::infinity()}) {
    plate.radius_m = radius;
    const ShellSolver solver(plate);
    ratios.push_back(Peak(solver.Solve({PointLoad(3.0, 3.0)}, 0.02, 3.0)) / closed_form);
    std::printf("R = %g m: w0 / (P / 8 sqrt(D k)) = %.5f\n", radius, ratios.back());
  }
  // Curvature only adds membrane stiffness, so the peak grows towards the plate's as R grows.
  for (std::size_t i = 1; i < ratios.size(); ++i) EXPECT_GT(ratios[i], ratios[i - 1]) << i;
  EXPECT_NEAR(ratios.back(), 1.0, 0.005) << "flat plate";
  EXPECT_LT(ratios.front(), 0.5) << "a 4 m radius must stiffen the panel well beyond the plate";
}

TEST(ShellSolver, AxisymmetricRingLoadMatchesBeamOnElasticFoundation) {
  // A ring line load Q at mid-length: the beam on an elastic foundation of modulus
  // K = E h / R^2 + k and rigidity D, beta^4 = K / (4 D), w(x) = Q beta / (2 K)
  // exp(-beta |x|) (cos beta |x| + sin beta |x|).
  const ShellParams steel = Steel();
  const ShellSolver solver(steel);
  const double q = 1.0;
  const ShellGrid grid = solver.Solve(
      {{.kind = ShellLoad::Kind::kRing, .x_m = 3.0, .s_m = 0.0, .amplitude = q}}, 0.005);
  const double D = BendingStiffness(steel);
  const double hoop =
      steel.youngs_modulus_pa * steel.thickness_m / (steel.radius_m * steel.radius_m);
  const double K = hoop + steel.foundation_npm3;
  const double beta = std::pow(K / (4.0 * D), 0.25);
  const double nu = steel.poisson_ratio;
  const double beta_shell =
      std::pow(3.0 * (1.0 - nu * nu) / std::pow(steel.radius_m * steel.thickness_m, 2), 0.25);
  EXPECT_NEAR(beta / beta_shell, 1.0, 0.002) << "k is small beside E h / R^2 here";
  const double w0 = q * beta / (2.0 * K);
  int compared = 0;
  for (int i = 0; i < grid.nx; ++i) {
    const double d = std::abs(i * grid.dx_m - 3.0);
    if (d > 5.0 / beta) continue;
    const double expected = w0 * std::exp(-beta * d) * (std::cos(beta * d) + std::sin(beta * d));
    for (const int k : {0, grid.ns / 3}) {  // axisymmetric: any column
      EXPECT_NEAR(grid.At(i, k), expected, 0.005 * w0) << "x = " << i * grid.dx_m;
    }
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST(ShellSolver, PeakConvergesAsTheSeriesGrows) {
  const ShellParams steel = Steel();
  std::vector<double> peaks;
  for (const double cutoff : {5.0, 10.0, 20.0, 40.0}) {
    const ShellSolver solver(steel, {.cutoff_factor = cutoff});
    const ShellGrid grid = solver.Solve({PointLoad(3.0, 0.0)}, 0.01);
    peaks.push_back(grid.At(static_cast<int>(std::lround(3.0 / grid.dx_m)), 0));
  }
  const double best = peaks.back();
  for (std::size_t i = 1; i + 1 < peaks.size(); ++i) {
    EXPECT_LT(std::abs(peaks[i] - best), std::abs(peaks[i - 1] - best)) << i;
  }
  EXPECT_LT(std::abs(peaks[2] / best - 1.0), 0.005) << "the default cut-off (20) within 0.5 %";
  EXPECT_GT(std::abs(peaks[0] / best - 1.0), std::abs(peaks[2] / best - 1.0));
}

TEST(ShellSolver, DisplacementIsReciprocal) {
  // Maxwell–Betti: w at b due to a unit force at a equals w at a due to a unit force at b. Both
  // points are grid nodes (the grid's first column is put on a's arc position).
  const ShellSolver solver(Steel());
  const double spacing = 0.05;
  const ShellGrid probe = solver.Solve({PointLoad(1.0, 0.0)}, spacing);
  const int ia = 31, ib = 47, kb = 9;  // a = (x_ia, s0), b = (x_ib, s0 + kb ds)
  const double s0 = 1.3;
  const double xa = ia * probe.dx_m, xb = ib * probe.dx_m, sb = s0 + kb * probe.ds_m;
  const ShellGrid from_a = solver.Solve({PointLoad(xa, s0)}, spacing, s0);
  const ShellGrid from_b = solver.Solve({PointLoad(xb, sb)}, spacing, s0);
  const double w_b_from_a = from_a.At(ib, kb);
  const double w_a_from_b = from_b.At(ia, 0);
  EXPECT_GT(std::abs(w_b_from_a), 1e-3 * Peak(from_a)) << "the points must interact";
  EXPECT_NEAR(w_b_from_a, w_a_from_b, 1e-9 * Peak(from_a));
  // And the load point itself: same peak for a source mirrored about mid-length.
  const ShellGrid mirrored = solver.Solve({PointLoad(6.0 - xa, s0)}, spacing, s0);
  EXPECT_NEAR(mirrored.At(probe.nx - 1 - ia, 0), from_a.At(ia, 0), 1e-9 * Peak(from_a));
}

TEST(ShellSolver, PaperSteelCasePeakAndAxialBias) {
  // Paper section 3: 1 N at 1 Hz, 2 mm steel, R = 4 m, L = 6 m, k = 1e-4 N/mm^3; ANSYS reported a
  // deformation amplitude of 0.013 mm and propagation strongly biased along the length.
  const ShellSolver solver(Steel());
  const ShellGrid grid = solver.Solve({PointLoad(3.0, 0.0)}, 0.01);
  const DecayLengths e = MeasureDecayLengths(grid, std::exp(-1.0));
  const DecayLengths half = MeasureDecayLengths(grid, 0.5);
  std::printf(
      "steel case: peak %.4g mm, 1/e reach axial %.3f m circumferential %.3f m (ratio %.2f); "
      "1/2 reach %.3f / %.3f m (ratio %.2f); lowest natural frequency %.2f Hz; modes %d x %d\n",
      e.peak_m * 1e3, e.axial_m, e.circumferential_m, e.axial_m / e.circumferential_m, half.axial_m,
      half.circumferential_m, half.axial_m / half.circumferential_m,
      solver.info().lowest_natural_frequency_hz, solver.info().axial_modes,
      solver.info().circumferential_modes);
  EXPECT_GT(e.peak_m, 0.013e-3 / 1.5);
  EXPECT_LT(e.peak_m, 0.013e-3 * 1.5);
  EXPECT_NEAR(e.peak_i * grid.dx_m, 3.0, 1e-9) << "the peak is at the load";
  EXPECT_EQ(e.peak_k, 0);
  EXPECT_GE(e.axial_m / e.circumferential_m, 3.0);
}

TEST(ShellSolver, OneHertzIsQuasiStatic) {
  const ShellParams steel = Steel();
  const ShellSolver dynamic(steel);
  // The foundation alone puts every mode above sqrt(k / (rho h)) / 2 pi = 12.7 Hz.
  const double foundation_hz =
      std::sqrt(steel.foundation_npm3 / (steel.density_kgpm3 * steel.thickness_m)) / (2.0 * kPi);
  EXPECT_GT(dynamic.info().lowest_natural_frequency_hz, foundation_hz);
  EXPECT_GT(dynamic.info().lowest_natural_frequency_hz, 10.0 * steel.frequency_hz);
  ShellParams static_steel = steel;
  static_steel.frequency_hz = 0.0;
  const ShellSolver quasi_static(static_steel);
  const double p_dynamic = Peak(dynamic.Solve({PointLoad(3.0, 0.0)}, 0.02));
  const double p_static = Peak(quasi_static.Solve({PointLoad(3.0, 0.0)}, 0.02));
  EXPECT_GT(p_dynamic, p_static) << "below resonance inertia softens the response";
  EXPECT_LT(p_dynamic / p_static - 1.0, 0.01) << "rho h omega^2 is under 1 % of k at 1 Hz";
}

TEST(ShellSolver, RejectsAFrequencyAtOrAboveTheFirstResonance) {
  ShellParams steel = Steel();
  steel.frequency_hz = 40.0;
  try {
    ShellSolver solver(steel);
    FAIL() << "expected a throw";
  } catch (const Error& error) {
    EXPECT_EQ(error.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(error.what())
                  .find("frequency_hz = 40 is at or above the lowest natural frequency"),
              std::string::npos)
        << error.what();
  }
}

TEST(ShellSolver, RejectsBadParametersNamingThem) {
  ShellParams bad = Steel();
  bad.thickness_m = -0.002;
  EXPECT_THROW(
      {
        try {
          ShellSolver solver(bad);
        } catch (const Error& error) {
          EXPECT_STREQ(
              error.what(),
              "ShellSolver: thickness_m = -0.002 is not valid; expected a value in (0, 1000]");
          throw;
        }
      },
      Error);
  bad = Steel();
  bad.poisson_ratio = 0.5;
  EXPECT_THROW(ShellSolver{bad}, Error);
  bad = Steel();
  bad.radius_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ShellSolver{bad}, Error);
  bad = Steel();
  bad.circumference_m = 30.0;  // > 2 pi 4
  EXPECT_THROW(ShellSolver{bad}, Error);
}

TEST(ShellSolver, RejectsALoadOffTheShell) {
  const ShellSolver solver(Steel());
  try {
    solver.Solve({PointLoad(3.0, 0.0), PointLoad(6.0, 1.0)}, 0.1);
    FAIL() << "expected a throw";
  } catch (const Error& error) {
    EXPECT_STREQ(
        error.what(),
        "ShellSolver::Solve: loads[1].x_m = 6 is not on the shell; expected a value in (0, 6)");
  }
  EXPECT_THROW(solver.Solve({}, 0.1), Error);
  EXPECT_THROW(solver.Solve({PointLoad(3.0, 0.0)}, 0.0), Error);
}

}  // namespace
}  // namespace swarmtwin
