// Rigid add-ons on the shell (the stiff limit of a stiffened strip), solved by collocation with
// the plain shell's Green's function: the constraint, the free-body equilibrium, reciprocity,
// convergence in the collocation spacing, and what a ridge does to the load point and beyond.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "services/common/error.hpp"
#include "services/world/shell_solver.hpp"

namespace swarmtwin {
namespace {

ShellLoad PointLoad(double x, double s) {
  return {.kind = ShellLoad::Kind::kPoint, .x_m = x, .s_m = s, .amplitude = 1.0};
}

// An axial ridge 0.2 m wide and 1 m long, 0.3 m around the shell from a load at (3, 0).
const RigidPatch kRidge{.x_min_m = 2.5, .x_max_m = 3.5, .s_min_m = 0.3, .s_max_m = 0.5};

TEST(ShellRigidPatch, ShellUnderTheAddOnMovesAsARigidPlateAndTheAddOnIsInEquilibrium) {
  const ShellSolver solver(ShellParams{});
  const auto solution = solver.SolveWithRigidPatches({PointLoad(3.0, 0.0)}, {kRidge}, 0.02);
  const ShellGrid& g = solution.grid;
  // Free body: zero resultant and zero moments of the forces on the shell.
  double force = 0.0, moment_x = 0.0, moment_s = 0.0, scale = 0.0;
  for (std::size_t q = 0; q < solution.reaction_n.size(); ++q) {
    force += solution.reaction_n[q];
    moment_x += solution.reaction_n[q] * (solution.reaction_i[q] * g.dx_m - 3.0);
    moment_s += solution.reaction_n[q] * (solution.reaction_k[q] * g.ds_m - 0.4);
    scale += std::abs(solution.reaction_n[q]);
  }
  ASSERT_GT(scale, 1e-3) << "the add-on must carry forces";
  EXPECT_NEAR(force, 0.0, 1e-9 * scale);
  EXPECT_NEAR(moment_x, 0.0, 1e-9 * scale);
  EXPECT_NEAR(moment_s, 0.0, 1e-9 * scale);
  // Every grid node under the footprint (collocation nodes and those between them) lies on one
  // plane, to a small fraction of how much the plain shell moved there.
  const ShellGrid plain = solver.Solve({PointLoad(3.0, 0.0)}, 0.02);
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> w, w_plain;
  for (int i = 0; i < g.nx; ++i) {
    for (int k = 0; k < g.ns / 2; ++k) {
      const double x = i * g.dx_m, s = k * g.ds_m;
      if (x < kRidge.x_min_m || x > kRidge.x_max_m || s < kRidge.s_min_m || s > kRidge.s_max_m)
        continue;
      rows.emplace_back(1.0, x - 3.0, s - 0.4);
      w.push_back(g.At(i, k));
      w_plain.push_back(plain.At(i, k));
    }
  }
  Eigen::MatrixXd A(rows.size(), 3);
  Eigen::VectorXd b(rows.size());
  double plain_max = 0.0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    A.row(r) = rows[r].transpose();
    b(r) = w[r];
    plain_max = std::max(plain_max, std::abs(w_plain[r]));
  }
  const Eigen::VectorXd plane = A.colPivHouseholderQr().solve(b);
  const double residual = (A * plane - b).cwiseAbs().maxCoeff();
  std::printf("ridge: %zu nodes under it, plane residual %.3g of the plain shell's %.3g m there\n",
              rows.size(), residual, plain_max);
  EXPECT_LT(residual, 0.02 * plain_max);
}

TEST(ShellRigidPatch, DisplacementStaysReciprocalWithAnAddOn) {
  const ShellSolver solver(ShellParams{});
  const double spacing = 0.04;
  const ShellGrid probe = solver.Solve({PointLoad(3.0, 0.0)}, spacing);
  const int ia = 70, ib = 80, kb = 20;  // a = (x_ia, 0), b = (x_ib, kb ds): the ridge between
  const auto from_a =
      solver.SolveWithRigidPatches({PointLoad(ia * probe.dx_m, 0.0)}, {kRidge}, spacing);
  const auto from_b = solver.SolveWithRigidPatches({PointLoad(ib * probe.dx_m, kb * probe.ds_m)},
                                                   {kRidge}, spacing);
  const double w_ba = from_a.grid.At(ib, kb);
  const double w_ab = from_b.grid.At(ia, 0);
  EXPECT_GT(std::abs(w_ba), 1e-8);
  EXPECT_NEAR(w_ba, w_ab, 1e-6 * std::abs(w_ba));
}

TEST(ShellRigidPatch, FieldConvergesAsCollocationNodesGetDenser) {
  const ShellSolver solver(ShellParams{});
  std::vector<double> behind;
  for (const double collocation : {0.08, 0.04, 0.02}) {
    const auto solution =
        solver.SolveWithRigidPatches({PointLoad(3.0, 0.0)}, {kRidge}, 0.02, 0.0, collocation);
    const ShellGrid& g = solution.grid;
    behind.push_back(g.At(static_cast<int>(std::lround(3.0 / g.dx_m)),
                          static_cast<int>(std::lround(0.7 / g.ds_m))));
    std::printf("collocation %.2f m: w behind the ridge %.5g m\n", collocation, behind.back());
  }
  EXPECT_LT(std::abs(behind[2] - behind[1]), std::abs(behind[1] - behind[0]));
  EXPECT_LT(std::abs(behind[2] - behind[1]), 0.1 * std::abs(behind[2]));
}

TEST(ShellRigidPatch, AnAddOnStiffensTheLoadPointButDoesNotShadowTheFieldBeyondIt) {
  // A constraint can only lower the displacement work-conjugate to the load (Rayleigh: the
  // constrained system's compliance is smaller), so the load point moves less with the ridge.
  // A free rigid ridge is no barrier, though: it moves with the shell and passes the motion on.
  const ShellSolver solver(ShellParams{});
  const ShellGrid plain = solver.Solve({PointLoad(3.0, 0.0)}, 0.02);
  const ShellGrid ridged = solver.SolveWithRigidPatches({PointLoad(3.0, 0.0)}, {kRidge}, 0.02).grid;
  const int i0 = static_cast<int>(std::lround(3.0 / plain.dx_m));
  EXPECT_LT(ridged.At(i0, 0), 0.99 * plain.At(i0, 0));
  EXPECT_GT(ridged.At(i0, 0), 0.5 * plain.At(i0, 0));
  double plain_beyond = 0.0, ridged_beyond = 0.0;
  for (int k = 0; k < plain.ns / 2; ++k) {
    const double s = k * plain.ds_m;
    for (int i = i0 - 10; i <= i0 + 10; ++i) {
      if (s > 0.55 && s < 1.2) {
        plain_beyond = std::max(plain_beyond, std::abs(plain.At(i, k)));
        ridged_beyond = std::max(ridged_beyond, std::abs(ridged.At(i, k)));
      }
    }
  }
  std::printf(
      "load point: %.4g m plain, %.4g m with the ridge; beyond the ridge: max |w| %.4g m "
      "plain, %.4g m with it (x %.3f)\n",
      plain.At(i0, 0), ridged.At(i0, 0), plain_beyond, ridged_beyond, ridged_beyond / plain_beyond);
  EXPECT_GT(ridged_beyond, 0.7 * plain_beyond);
}

TEST(ShellRigidPatch, RejectsAPatchOffTheShell) {
  const ShellSolver solver(ShellParams{});
  try {
    solver.SolveWithRigidPatches({PointLoad(3.0, 0.0)},
                                 {{.x_min_m = 5.5, .x_max_m = 6.5, .s_min_m = 0.0, .s_max_m = 0.2}},
                                 0.05);
    FAIL() << "expected a throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("patches[0] [5.5, 6.5] x [0, 0.2] is not valid"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace swarmtwin
