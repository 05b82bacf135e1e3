// Cross-check of the shell solver against an independent finite-element code: CalculiX (ccx, an
// executable; Debian package calculix-ccx). The paper's plain steel cylinder (R = 4 m, L = 6 m,
// h = 2 mm, k = 1e5 N/m^3, simply supported ends) under a static 1 N radial point force at
// mid-length, as a quarter model with symmetry planes through the load: S4 shells on a mesh graded
// from 1 cm at the load, the Winkler foundation as radial SPRING1 springs of k times each node's
// tributary area (a cylindrical *TRANSFORM makes DOF 1 radial). Compared: the displacement under
// the load and the 1/e reach along the axis and around the shell; and, with a rigid add-on, how
// much it changes the field at four probes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "services/world/shell_solver.hpp"

namespace swarmtwin {
namespace {

constexpr double kR = 4.0, kL = 6.0, kH = 0.002, kK = 1e5;

// Node coordinates from 0 to length: first step h0, growing by ratio up to h_max.
std::vector<double> Graded(double length, double h0, double ratio, double h_max) {
  std::vector<double> t{0.0};
  double h = h0;
  while (t.back() + h < length - 0.5 * h) {
    t.push_back(t.back() + h);
    h = std::min(h * ratio, h_max);
  }
  t.push_back(length);
  return t;
}

double TributaryHalfWidth(const std::vector<double>& t, std::size_t i) {
  const double left = i > 0 ? t[i] - t[i - 1] : 0.0;
  const double right = i + 1 < t.size() ? t[i + 1] - t[i] : 0.0;
  return 0.5 * (left + right);
}

// The 1/e reach of |w| along a line of (distance, w) points sorted by distance from the peak.
double Reach(const std::vector<std::pair<double, double>>& line) {
  const double peak = std::abs(line.front().second);
  double reach = 0.0;
  for (std::size_t n = 1; n < line.size(); ++n) {
    if (std::abs(line[n].second) >= peak * std::exp(-1.0)) {
      const double a = std::abs(line[n].second);
      const double b = n + 1 < line.size() ? std::abs(line[n + 1].second) : 0.0;
      const double t = a > b ? (a - peak * std::exp(-1.0)) / (a - b) : 0.0;
      const double next = n + 1 < line.size() ? line[n + 1].first : line[n].first;
      reach = line[n].first + std::clamp(t, 0.0, 1.0) * (next - line[n].first);
    }
  }
  return reach;
}

struct Footprint {
  double dz_min, dz_max, s_min, s_max;  // from the load: axial offset and arc length, metres
};

struct QuarterModel {
  std::vector<double> zs, ss;    // node offsets from the load along the axis and around
  std::map<int, double> radial;  // node id -> radial displacement, m
  int Id(std::size_t i, std::size_t j) const { return static_cast<int>(j * zs.size() + i + 1); }
  double At(std::size_t i, std::size_t j) const { return radial.at(Id(i, j)); }
};

// Writes and runs the quarter model; with a footprint, the nodes inside it form one *RIGID BODY.
QuarterModel RunQuarterModel(const std::string& name, const Footprint* rigid) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "swarmtwin_ccx_shell";
  std::filesystem::create_directories(dir);
  QuarterModel model;
  model.zs = Graded(kL / 2.0, 0.01, 1.08, 0.1);
  model.ss = Graded(std::numbers::pi * kR, 0.01, 1.08, 0.25);
  const std::vector<double>& zs = model.zs;
  const std::vector<double>& ss = model.ss;
  const std::size_t nz = zs.size(), ns = ss.size();
  auto id = [&](std::size_t i, std::size_t j) { return model.Id(i, j); };

  std::ofstream inp(dir / (name + ".inp"));
  inp << "*NODE, NSET=NALL\n";
  for (std::size_t j = 0; j < ns; ++j) {
    const double theta = ss[j] / kR;
    for (std::size_t i = 0; i < nz; ++i) {
      char line[128];
      std::snprintf(line, sizeof(line), "%d, %.12g, %.12g, %.12g\n", id(i, j), kR * std::cos(theta),
                    kR * std::sin(theta), kL / 2.0 + zs[i]);
      inp << line;
    }
  }
  // Outward normal: (theta, z) ordering around each element.
  inp << "*ELEMENT, TYPE=S4, ELSET=ESHELL\n";
  int element = 1;
  for (std::size_t j = 0; j + 1 < ns; ++j) {
    for (std::size_t i = 0; i + 1 < nz; ++i) {
      inp << element++ << ", " << id(i, j) << ", " << id(i, j + 1) << ", " << id(i + 1, j + 1)
          << ", " << id(i + 1, j) << "\n";
    }
  }
  const int first_spring = element;
  for (std::size_t j = 0; j < ns; ++j) {
    for (std::size_t i = 0; i < nz; ++i) {
      inp << "*ELEMENT, TYPE=SPRING1, ELSET=K" << element << "\n"
          << element << ", " << id(i, j) << "\n";
      ++element;
    }
  }
  inp << "*MATERIAL, NAME=STEEL\n*ELASTIC\n200e9, 0.3\n";
  inp << "*SHELL SECTION, ELSET=ESHELL, MATERIAL=STEEL\n" << kH << "\n";
  element = first_spring;
  for (std::size_t j = 0; j < ns; ++j) {
    for (std::size_t i = 0; i < nz; ++i) {
      const double area = TributaryHalfWidth(zs, i) * TributaryHalfWidth(ss, j);
      char stiffness[32];  // always with a decimal point: ccx rejected "50"
      std::snprintf(stiffness, sizeof(stiffness), "%.9e", kK * area);
      inp << "*SPRING, ELSET=K" << element++ << "\n1\n" << stiffness << "\n";
    }
  }
  inp << "*TRANSFORM, NSET=NALL, TYPE=C\n0., 0., 0., 0., 0., 1.\n";
  auto set = [&](const char* set_name, auto pick) {
    inp << "*NSET, NSET=" << set_name << "\n";
    for (std::size_t j = 0; j < ns; ++j) {
      for (std::size_t i = 0; i < nz; ++i) {
        if (pick(i, j)) inp << id(i, j) << ",\n";
      }
    }
  };
  set("NSYMZ", [&](std::size_t i, std::size_t) { return i == 0; });
  set("NSYMT", [&](std::size_t, std::size_t j) { return j == 0 || j + 1 == ns; });
  set("NEND", [&](std::size_t i, std::size_t) { return i + 1 == nz; });
  if (rigid != nullptr) {
    set("NRIGID", [&](std::size_t i, std::size_t j) {
      return zs[i] >= rigid->dz_min && zs[i] <= rigid->dz_max && ss[j] >= rigid->s_min &&
             ss[j] <= rigid->s_max;
    });
    inp << "*RIGID BODY, NSET=NRIGID\n";
  }
  inp << "*BOUNDARY\nNSYMZ, 3, 3\nNSYMZ, 4, 5\nNSYMT, 2, 2\nNSYMT, 4, 4\nNSYMT, 6, 6\nNEND, 1, 2\n";
  inp << "*STEP\n*STATIC\n*CLOAD\n" << id(0, 0) << ", 1, 0.25\n";
  inp << "*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
  inp.close();

  const std::string command =
      "cd '" + dir.string() + "' && OMP_NUM_THREADS=1 ccx -i " + name + " > " + name + ".log 2>&1";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << "ccx failed; see " << (dir / (name + ".log")).string();
    return model;
  }

  // Parse "node ux uy uz" lines of the .dat file; radial = (ux x + uy y) / R.
  std::ifstream dat(dir / (name + ".dat"));
  for (std::string line; std::getline(dat, line);) {
    std::istringstream words(line);
    int node;
    double ux, uy, uz;
    if (!(words >> node >> ux >> uy >> uz)) continue;
    const std::size_t j = static_cast<std::size_t>(node - 1) / nz;
    const double theta = ss[j] / kR;
    if (node < 1 || node > static_cast<int>(nz * ns)) continue;  // ccx's own rigid-body nodes
    model.radial[node] = ux * std::cos(theta) + uy * std::sin(theta);
  }
  return model;
}

TEST(CalculixCrossCheck, PlainCylinderPeakAndReachAgreeWithTheShellSolver) {
  const QuarterModel fem = RunQuarterModel("plain", nullptr);
  const std::map<int, double>& radial = fem.radial;
  const std::size_t nz = fem.zs.size(), ns = fem.ss.size();
  const std::vector<double>& zs = fem.zs;
  const std::vector<double>& ss = fem.ss;
  auto id = [&](std::size_t i, std::size_t j) { return fem.Id(i, j); };
  ASSERT_FALSE(radial.empty()) << "no displacements in ccx's plain.dat";
  std::vector<std::pair<double, double>> fem_axial, fem_around;
  for (std::size_t i = 0; i < nz; ++i) fem_axial.emplace_back(zs[i], radial.at(id(i, 0)));
  for (std::size_t j = 0; j < ns; ++j) fem_around.emplace_back(ss[j], radial.at(id(0, j)));

  ShellParams steel;
  steel.frequency_hz = 0.0;  // ccx solves the static problem
  const ShellSolver solver(steel);
  const ShellGrid grid = solver.Solve(
      {{.kind = ShellLoad::Kind::kPoint, .x_m = 3.0, .s_m = 0.0, .amplitude = 1.0}}, 0.005);
  const int i0 = static_cast<int>(std::lround(3.0 / grid.dx_m));
  std::vector<std::pair<double, double>> axial, around;
  for (int i = i0; i < grid.nx; ++i) axial.emplace_back((i - i0) * grid.dx_m, grid.At(i, 0));
  for (int k = 0; k <= grid.ns / 2; ++k) around.emplace_back(k * grid.ds_m, grid.At(i0, k));

  const double fem_peak = fem_axial.front().second, peak = axial.front().second;
  std::printf(
      "ccx (%zu x %zu nodes, quarter model) vs shell solver: peak %.4g / %.4g um, "
      "1/e reach along the axis %.3f / %.3f m, around %.3f / %.3f m\n",
      nz, ns, fem_peak * 1e6, peak * 1e6, Reach(fem_axial), Reach(axial), Reach(fem_around),
      Reach(around));
  EXPECT_NEAR(fem_peak / peak, 1.0, 0.05);
  EXPECT_NEAR(Reach(fem_axial) / Reach(axial), 1.0, 0.05);
  EXPECT_NEAR(Reach(fem_around) / Reach(around), 1.0, 0.05);
}

// A rigid add-on beside the load: ccx's *RIGID BODY (every DOF of its nodes, in-plane included)
// against the solver's RigidPatch (normal displacement only). The quarter model's add-on at
// 0.3-0.8 m along the axis and 0.15-0.35 m around is, by symmetry, four add-ons on the cylinder.
TEST(CalculixCrossCheck, RigidAddOnAgreesWithTheShellSolversRigidPatch) {
  const Footprint footprint{.dz_min = 0.3, .dz_max = 0.8, .s_min = 0.15, .s_max = 0.35};
  const QuarterModel plain = RunQuarterModel("plain", nullptr);
  const QuarterModel ridged = RunQuarterModel("ridged", &footprint);
  ASSERT_FALSE(plain.radial.empty());
  ASSERT_FALSE(ridged.radial.empty());

  ShellParams steel;
  steel.frequency_hz = 0.0;
  const ShellSolver solver(steel);
  std::vector<RigidPatch> patches;
  for (const double sign_x : {1.0, -1.0}) {
    for (const double sign_s : {1.0, -1.0}) {
      const double x1 = 3.0 + sign_x * footprint.dz_min, x2 = 3.0 + sign_x * footprint.dz_max;
      const double s1 = sign_s * footprint.s_min, s2 = sign_s * footprint.s_max;
      patches.push_back({.x_min_m = std::min(x1, x2),
                         .x_max_m = std::max(x1, x2),
                         .s_min_m = std::min(s1, s2),
                         .s_max_m = std::max(s1, s2)});
    }
  }
  const ShellLoad load{.kind = ShellLoad::Kind::kPoint, .x_m = 3.0, .s_m = 0.0, .amplitude = 1.0};
  const double spacing = 0.01;
  const ShellGrid free_grid = solver.Solve({load}, spacing);
  const ShellGrid grid = solver.SolveWithRigidPatches({load}, patches, spacing).grid;
  const int i0 = static_cast<int>(std::lround(3.0 / grid.dx_m));

  // Probes (offset along the axis, arc length): the load, under the add-on, beyond it around the
  // shell, beyond it along the axis. Each code at its node nearest the probe.
  struct Probe {
    const char* name;
    double dz, s;
  };
  const Probe probes[] = {{"load", 0.0, 0.0},
                          {"under the add-on", 0.55, 0.25},
                          {"beyond it around", 0.55, 0.55},
                          {"beyond it along", 1.1, 0.25}};
  auto nearest = [](const std::vector<double>& t, double x) {
    std::size_t best = 0;
    for (std::size_t n = 0; n < t.size(); ++n) {
      if (std::abs(t[n] - x) < std::abs(t[best] - x)) best = n;
    }
    return best;
  };
  for (const Probe& p : probes) {
    const std::size_t i = nearest(ridged.zs, p.dz), j = nearest(ridged.ss, p.s);
    const double fem_ratio = ridged.At(i, j) / plain.At(i, j);
    const int gi = i0 + static_cast<int>(std::lround(ridged.zs[i] / grid.dx_m));
    const int gk = static_cast<int>(std::lround(ridged.ss[j] / grid.ds_m));
    const double ratio = grid.At(gi, gk) / free_grid.At(gi, gk);
    std::printf("%-18s (%.3f, %.3f): ccx %.4g um (x%.3f of plain), solver %.4g um (x%.3f)\n",
                p.name, ridged.zs[i], ridged.ss[j], ridged.At(i, j) * 1e6, fem_ratio,
                grid.At(gi, gk) * 1e6, ratio);
    // Without the in-plane bonding the solver's add-on is a little softer (seen: up to 0.05).
    EXPECT_NEAR(ratio, fem_ratio, 0.07) << p.name;
  }
}

}  // namespace
}  // namespace swarmtwin
