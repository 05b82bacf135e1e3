#include "services/world/shell_solver.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <unsupported/Eigen/FFT>

#include "services/common/error.hpp"
#include "services/common/format.hpp"

// The mechanics, derived here once (SI units throughout).
//
// Shell: mid-surface coordinates x (axial) and s = R theta (arc), displacements u (axial),
// v (circumferential), w (radial, outward). Donnell–Mushtari (shallow-shell) kinematics keep the
// curvature 1/R only where it couples w into the hoop strain and drop the in-plane displacements
// from the curvature changes:
//   eps_x = u_x,   eps_s = v_s + w / R,   gamma = u_s + v_x,
//   kappa_x = -w_xx,   kappa_s = -w_ss,   kappa_xs = -w_xs.
// Strain energy per unit area, with C = E h / (1 - nu^2) and D = E h^3 / (12 (1 - nu^2)):
//   membrane  C/2 [eps_x^2 + eps_s^2 + 2 nu eps_x eps_s + (1 - nu)/2 gamma^2],
//   bending   D/2 [(w_xx + w_ss)^2 - 2 (1 - nu)(w_xx w_ss - w_xs^2)],
//   Winkler   k/2 w^2   (the foundation resists the normal displacement only, as ANSYS's
//             "elastic support" does);
// kinetic energy rho h / 2 (u_t^2 + v_t^2 + w_t^2); a normal pressure p does work p w.
//
// Navier modes. With simply supported (shear-diaphragm) ends, w = 0, M_x = 0 (w_xx = 0), v = 0 and
// N_x = 0 at x = 0 and x = L, the trial functions
//   u = U cos(alpha x) cos(beta s),  v = V sin(alpha x) sin(beta s),
//   w = W sin(alpha x) cos(beta s),
// with alpha = m pi / L and beta = 2 pi j / C, satisfy every end condition, and on a periodic s the
// modes do not couple (the operator has constant coefficients). Substituting, each strain is one
// amplitude times sin*cos or cos*sin, whose squares average to the same 1/4 over the shell, so per
// mode the energy is a quadratic form x^T K x / 2 in x = (U, V, W) with
//   e1 = eps_x amplitude = -alpha U,  e2 = eps_s amplitude = beta V + W / R,
//   g  = gamma amplitude = alpha V - beta U,
//   K_UU = C (alpha^2 + (1 - nu)/2 beta^2)     K_UV = -C (1 + nu)/2 alpha beta
//   K_VV = C (beta^2 + (1 - nu)/2 alpha^2)     K_UW = -C nu alpha / R
//   K_WW = C / R^2 + D lambda^4 + k            K_VW =  C beta / R,
// with lambda^2 = alpha^2 + beta^2.
// Harmonic motion at omega = 2 pi f subtracts mu = rho h omega^2 from the diagonal. The load enters
// the W equation only (a normal load), so the in-plane amplitudes condense out:
//   W / q = 1 / (K_WW - mu - k_c^T (K_in - mu I)^-1 k_c),  k_c = (K_UW, K_VW).
// At omega = 0 this equals Donnell's eighth-order equation
//   D del^8 w + (E h / R^2) w_xxxx + k del^4 w = del^4 p,
// whose mode compliance is 1 / (D lambda^4 + E h alpha^4 / (R^2 lambda^4) + k) — a test checks
// the two. The term E h alpha^4 / (R^2 lambda^4) is the membrane (hoop) stiffness: large for
// axially short waves (alpha >> beta), tiny for circumferentially short, axially long ones. That
// is why a point load's response reaches much farther along the axis than around the shell.
// For j = 0 (axisymmetric) v decouples and W / q = 1 / (E h / R^2 + D alpha^4 + k) at omega = 0: a
// beam on an elastic foundation of modulus E h / R^2 + k, i.e. beta_b^4 = 3 (1 - nu^2) / (R^2 h^2)
// when k << E h / R^2 (a test compares a ring load with that closed form).
// R = infinity removes every coupling: the plate on a Winkler foundation, 1 / (D lambda^4 + k).
//
// Loads. A point force P at (x0, s0) is the pressure P delta(x - x0) delta(s - s0) with
//   delta(x - x0) = (2 / L) sum_m sin(alpha_m x0) sin(alpha_m x),
//   delta(s - s0) = (1 / C) sum_j exp(i beta_j (s - s0)),
// and a ring line load Q (N/m) at x0 is Q delta(x - x0), the j = 0 term alone. The compliance
// depends on beta^2 only, so the complex exponentials share the real modes' W / q, and
//   w(x, s) = sum_m sum_j (W / q)(alpha_m, beta_j) q_mj sin(alpha_m x) exp(i beta_j s).
// The kernel sin(alpha x) sin(alpha x0) cos(beta (s - s0)) is symmetric in the two points, so
// w(a <- b) = w(b <- a) (Maxwell–Betti reciprocity; a test checks the implementation keeps it).
//
// Evaluation. On the nodes x_i = i L / Mg and s_k = s0 + k C / Ng the sum is a two-dimensional
// inverse DFT: sin(pi m i / Mg) = (e^{2 pi i m i / 2Mg} - e^{-2 pi i m i / 2Mg}) / 2i is an odd
// extension over 2Mg rows, exp(i beta_j s_k) = exp(i beta_j s0) e^{2 pi i j k / Ng}. Modes beyond
// the grid's Nyquist limit fold onto rows m mod 2Mg and columns j mod Ng, so the nodes carry the
// truncated series exactly, whatever the grid spacing.

namespace swarmtwin {
namespace {

using Complex = std::complex<double>;

void RequireRange(const char* name, double value, double min, bool min_open, double max,
                  bool max_open) {
  const bool ok = std::isfinite(value) && (min_open ? value > min : value >= min) &&
                  (max_open ? value < max : value <= max);
  if (!ok) {
    ThrowInvalidArgument(std::string("ShellSolver: ") + name + " = " + FormatNumber(value) +
                         " is not valid; expected a value in " + (min_open ? "(" : "[") + FormatNumber(min) + ", " +
                         FormatNumber(max) + (max_open ? ")" : "]"));
  }
}

/// The smallest n' >= n whose prime factors are 2, 3 and 5 (fast FFT lengths).
int SmoothAtLeast(int n) {
  for (int candidate = std::max(n, 1);; ++candidate) {
    int rest = candidate;
    for (const int p : {2, 3, 5}) {
      while (rest % p == 0) rest /= p;
    }
    if (rest == 1) return candidate;
  }
}

/// Per-mode stiffness terms (see the derivation above).
struct ModeTerms {
  double c_membrane;  // C = E h / (1 - nu^2)
  double d_bending;   // D
  double curvature;   // 1 / R (0 for a plate)
  double nu;
  double k;
  double mu;  // rho h omega^2

  /// The 3 x 3 stiffness of mode (alpha, beta), inertia not subtracted.
  Eigen::Matrix3d Stiffness(double alpha, double beta) const {
    const double a2 = alpha * alpha;
    const double b2 = beta * beta;
    const double lambda2 = a2 + b2;
    Eigen::Matrix3d K;
    K(0, 0) = c_membrane * (a2 + 0.5 * (1.0 - nu) * b2);
    K(1, 1) = c_membrane * (b2 + 0.5 * (1.0 - nu) * a2);
    K(2, 2) = c_membrane * curvature * curvature + d_bending * lambda2 * lambda2 + k;
    K(0, 1) = K(1, 0) = -c_membrane * 0.5 * (1.0 + nu) * alpha * beta;
    K(0, 2) = K(2, 0) = -c_membrane * nu * alpha * curvature;
    K(1, 2) = K(2, 1) = c_membrane * beta * curvature;
    return K;
  }

  double Compliance(double alpha, double beta) const {
    const Eigen::Matrix3d K = Stiffness(alpha, beta);
    double condensed = K(2, 2) - mu;
    if (curvature != 0.0) {
      if (beta == 0.0) {
        condensed -= K(0, 2) * K(0, 2) / (K(0, 0) - mu);  // v decouples (torsion is not loaded)
      } else {
        const double a = K(0, 0) - mu;
        const double b = K(0, 1);
        const double d = K(1, 1) - mu;
        const double det = a * d - b * b;
        const double p = K(0, 2);
        const double q = K(1, 2);
        condensed -= (d * p * p - 2.0 * b * p * q + a * q * q) / det;
      }
    }
    return 1.0 / condensed;
  }
};

ModeTerms TermsOf(const ShellParams& p) {
  const double one_minus_nu2 = 1.0 - p.poisson_ratio * p.poisson_ratio;
  const double omega = 2.0 * std::numbers::pi * p.frequency_hz;
  return ModeTerms{
      .c_membrane = p.youngs_modulus_pa * p.thickness_m / one_minus_nu2,
      .d_bending = p.youngs_modulus_pa * std::pow(p.thickness_m, 3) / (12.0 * one_minus_nu2),
      .curvature = std::isinf(p.radius_m) ? 0.0 : 1.0 / p.radius_m,
      .nu = p.poisson_ratio,
      .k = p.foundation_npm3,
      .mu = p.density_kgpm3 * p.thickness_m * omega * omega,
  };
}

}  // namespace

ShellSolver::ShellSolver(const ShellParams& params, const SeriesParams& series) : params_(params) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!(params.radius_m > 0.0) || std::isnan(params.radius_m)) {
    ThrowInvalidArgument("ShellSolver: radius_m = " + FormatNumber(params.radius_m) +
                         " is not valid; expected a value > 0 (+infinity for a flat plate)");
  }
  RequireRange("length_m", params.length_m, 0.0, true, 1e6, false);
  RequireRange("circumference_m", params.circumference_m, 0.0, false, 1e6, false);
  RequireRange("thickness_m", params.thickness_m, 0.0, true, 1e3, false);
  RequireRange("youngs_modulus_pa", params.youngs_modulus_pa, 0.0, true, 1e15, false);
  RequireRange("poisson_ratio", params.poisson_ratio, -1.0, true, 0.5, true);
  RequireRange("density_kgpm3", params.density_kgpm3, 0.0, true, 1e6, false);
  RequireRange("foundation_npm3", params.foundation_npm3, 0.0, false, 1e15, false);
  RequireRange("frequency_hz", params.frequency_hz, 0.0, false, 1e9, false);
  RequireRange("series.cutoff_factor", series.cutoff_factor, 1.0, false, 1000.0, false);
  if (series.axial_modes < 0 || series.axial_modes > 100000 || series.circumferential_modes < 0 ||
      series.circumferential_modes > 100000) {
    ThrowInvalidArgument("ShellSolver: series mode counts (" + std::to_string(series.axial_modes) + ", " +
                         std::to_string(series.circumferential_modes) +
                         ") are not valid; expected integers in [0, 100000] (0 = automatic)");
  }
  if (params.circumference_m == 0.0) {
    if (std::isinf(params.radius_m)) {
      ThrowInvalidArgument(
          "ShellSolver: a flat plate (radius_m = inf) needs a circumference_m > 0 "
          "(its period in s)");
    }
    circumference_m_ = 2.0 * std::numbers::pi * params.radius_m;
  } else {
    if (params.circumference_m > 2.0 * std::numbers::pi * params.radius_m * (1.0 + 1e-12)) {
      ThrowInvalidArgument("ShellSolver: circumference_m = " + FormatNumber(params.circumference_m) +
                           " exceeds the closed cylinder's 2 pi R = " +
                           FormatNumber(2.0 * std::numbers::pi * params.radius_m) + "; expected a value in (0, " +
                           FormatNumber(2.0 * std::numbers::pi * params.radius_m) + "]");
    }
    circumference_m_ = params.circumference_m;
  }

  const ModeTerms t = TermsOf(params_);
  info_.bending_stiffness_nm = t.d_bending;
  const double hoop = t.c_membrane * (1.0 - t.nu * t.nu) * t.curvature * t.curvature;  // E h / R^2
  info_.bending_length_m = std::pow(t.d_bending / (t.k + hoop), 0.25);
  if (!std::isfinite(info_.bending_length_m)) {
    ThrowInvalidArgument(
        "ShellSolver: a flat plate with foundation_npm3 = 0 has no bending length; "
        "give the series mode counts explicitly or a foundation_npm3 > 0");
  }
  const double cutoff = series.cutoff_factor / info_.bending_length_m;
  auto automatic = [](double count) {
    return static_cast<int>(std::min(100000.0, std::ceil(count)));
  };
  info_.axial_modes = series.axial_modes > 0
                          ? series.axial_modes
                          : automatic(cutoff * params_.length_m / std::numbers::pi);
  info_.circumferential_modes =
      series.circumferential_modes > 0
          ? series.circumferential_modes
          : automatic(cutoff * circumference_m_ / (2.0 * std::numbers::pi));

  // The lowest natural frequency: the smallest eigenvalue of K / (rho h) over every mode of the
  // truncated series that a normal load excites (j = 0: the (U, W) pair; torsion is not loaded).
  const double rho_h = params_.density_kgpm3 * params_.thickness_m;
  double lowest = inf;
  for (int j = 0; j <= info_.circumferential_modes; ++j) {
    const double beta = 2.0 * std::numbers::pi * j / circumference_m_;
    for (int m = 1; m <= info_.axial_modes; ++m) {
      const double alpha = m * std::numbers::pi / params_.length_m;
      const Eigen::Matrix3d K = t.Stiffness(alpha, beta);
      double eigenvalue;
      if (j == 0) {
        Eigen::Matrix2d k2;
        k2 << K(0, 0), K(0, 2), K(2, 0), K(2, 2);
        eigenvalue =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>().computeDirect(k2).eigenvalues()(0);
      } else {
        eigenvalue =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>().computeDirect(K).eigenvalues()(0);
      }
      lowest = std::min(lowest, eigenvalue);
    }
  }
  compliance_.resize(static_cast<std::size_t>(info_.axial_modes) *
                     (info_.circumferential_modes + 1));
  for (int m = 1; m <= info_.axial_modes; ++m) {
    const double alpha = m * std::numbers::pi / params_.length_m;
    for (int j = 0; j <= info_.circumferential_modes; ++j) {
      compliance_[static_cast<std::size_t>(m - 1) * (info_.circumferential_modes + 1) + j] =
          t.Compliance(alpha, 2.0 * std::numbers::pi * j / circumference_m_);
    }
  }
  info_.lowest_natural_frequency_hz =
      std::sqrt(std::max(lowest, 0.0) / rho_h) / (2.0 * std::numbers::pi);
  if (params_.frequency_hz >= info_.lowest_natural_frequency_hz) {
    ThrowInvalidArgument("ShellSolver: frequency_hz = " + FormatNumber(params_.frequency_hz) +
                         " is at or above the lowest natural frequency " +
                         FormatNumber(info_.lowest_natural_frequency_hz) +
                         " Hz of this undamped shell; expected a frequency below it");
  }
}

double ShellSolver::ModalCompliance(double alpha_per_m, double beta_per_m) const {
  return TermsOf(params_).Compliance(alpha_per_m, beta_per_m);
}

double ShellSolver::DonnellCompliance(double alpha_per_m, double beta_per_m) const {
  const ModeTerms t = TermsOf(params_);
  const double lambda2 = alpha_per_m * alpha_per_m + beta_per_m * beta_per_m;
  const double hoop = t.c_membrane * (1.0 - t.nu * t.nu) * t.curvature * t.curvature;
  const double a4 = std::pow(alpha_per_m, 4);
  return 1.0 / (t.d_bending * lambda2 * lambda2 + hoop * a4 / (lambda2 * lambda2) + t.k - t.mu);
}

ShellGrid ShellSolver::Solve(const std::vector<ShellLoad>& loads, double spacing_m,
                             double s0_m) const {
  if (loads.empty()) ThrowInvalidArgument("ShellSolver::Solve: no loads; expected at least one");
  const double length = params_.length_m;
  const double circumference = circumference_m_;
  for (std::size_t l = 0; l < loads.size(); ++l) {
    const ShellLoad& load = loads[l];
    const std::string name = "ShellSolver::Solve: loads[" + std::to_string(l) + "].";
    if (!(load.x_m > 0.0 && load.x_m < length)) {
      ThrowInvalidArgument(name + "x_m = " + FormatNumber(load.x_m) +
                           " is not on the shell; expected a value in (0, " + FormatNumber(length) + ")");
    }
    if (!std::isfinite(load.s_m)) ThrowInvalidArgument(name + "s_m = " + FormatNumber(load.s_m) + " is not finite");
    if (!std::isfinite(load.amplitude)) {
      ThrowInvalidArgument(name + "amplitude = " + FormatNumber(load.amplitude) + " is not finite");
    }
  }
  if (!std::isfinite(s0_m))
    ThrowInvalidArgument("ShellSolver::Solve: s0_m = " + FormatNumber(s0_m) + " is not finite");
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0) ||
      (length / spacing_m) * (circumference / spacing_m) > 2e7) {
    ThrowInvalidArgument("ShellSolver::Solve: spacing_m = " + FormatNumber(spacing_m) +
                         " is not valid; expected a finite value > 0 giving at most 2e7 nodes (>= " +
                         FormatNumber(std::sqrt(length * circumference / 2e7)) + " m here)");
  }

  const int mg = SmoothAtLeast(static_cast<int>(std::ceil(length / spacing_m - 1e-9)));
  const int ng = SmoothAtLeast(static_cast<int>(std::ceil(circumference / spacing_m - 1e-9)));
  const int rows = 2 * mg;
  const int m_max = info_.axial_modes;
  const int n_max = info_.circumferential_modes;

  // Per load: the axial factor (2 / L) amplitude sin(alpha_m x_l) and, for point loads, the phase
  // of each wave number relative to the grid's first column, exp(i beta_j (s0 - s_l)) / C.
  std::vector<std::vector<double>> axial(loads.size(), std::vector<double>(m_max + 1));
  for (std::size_t l = 0; l < loads.size(); ++l) {
    for (int m = 1; m <= m_max; ++m) {
      axial[l][m] = 2.0 / length * loads[l].amplitude *
                    std::sin(m * std::numbers::pi * loads[l].x_m / length);
    }
  }
  std::vector<Complex> around(loads.size() * (2 * n_max + 1));  // [l][j + n_max]
  for (std::size_t l = 0; l < loads.size(); ++l) {
    for (int j = -n_max; j <= n_max; ++j) {
      Complex value = 0.0;
      if (loads[l].kind == ShellLoad::Kind::kRing) {
        value = j == 0 ? 1.0 : 0.0;
      } else {
        const double beta = 2.0 * std::numbers::pi * j / circumference;
        value = std::polar(1.0 / circumference, beta * (s0_m - loads[l].s_m));
      }
      around[l * (2 * n_max + 1) + (j + n_max)] = value;
    }
  }

  // Spectrum on the folded (2 mg) x ng index set; row-major, column (s) fastest.
  std::vector<Complex> spectrum(static_cast<std::size_t>(rows) * ng, Complex(0.0, 0.0));
  const Complex half_over_i(0.0, -0.5);  // 1 / (2 i)
  for (int m = 1; m <= m_max; ++m) {
    const int row_plus = m % rows;
    const int row_minus = (rows - row_plus) % rows;
    for (int j = -n_max; j <= n_max; ++j) {
      Complex load_coefficient = 0.0;
      for (std::size_t l = 0; l < loads.size(); ++l) {
        load_coefficient += axial[l][m] * around[l * (2 * n_max + 1) + (j + n_max)];
      }
      if (load_coefficient == Complex(0.0, 0.0)) continue;
      const Complex a = CompliancePerMode(m, std::abs(j)) * load_coefficient * half_over_i;
      const int column = ((j % ng) + ng) % ng;
      spectrum[static_cast<std::size_t>(row_plus) * ng + column] += a;
      spectrum[static_cast<std::size_t>(row_minus) * ng + column] -= a;
    }
  }

  // Inverse DFT along s (each row), then along x (each column), unscaled: plain sums.
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<Complex> in(std::max(rows, ng));
  std::vector<Complex> out(std::max(rows, ng));
  for (int r = 0; r < rows; ++r) {
    Complex* row = &spectrum[static_cast<std::size_t>(r) * ng];
    if (std::all_of(row, row + ng, [](const Complex& c) { return c == Complex(0.0, 0.0); }))
      continue;
    fft.inv(out.data(), row, ng);
    std::copy(out.begin(), out.begin() + ng, row);
  }
  ShellGrid grid;
  grid.dx_m = length / mg;
  grid.ds_m = circumference / ng;
  grid.s0_m = s0_m;
  grid.nx = mg + 1;
  grid.ns = ng;
  grid.w_m.assign(static_cast<std::size_t>(grid.nx) * ng, 0.0);
  for (int k = 0; k < ng; ++k) {
    for (int r = 0; r < rows; ++r) in[r] = spectrum[static_cast<std::size_t>(r) * ng + k];
    fft.inv(out.data(), in.data(), rows);
    for (int i = 0; i < grid.nx; ++i)
      grid.w_m[static_cast<std::size_t>(i) * ng + k] = out[i].real();
  }
  // The ends are nodes of every sine: exactly zero there.
  for (int k = 0; k < ng; ++k) {
    grid.w_m[k] = 0.0;
    grid.w_m[static_cast<std::size_t>(mg) * ng + k] = 0.0;
  }
  return grid;
}

// Rigid add-ons, by collocation with the exact Green's function of the plain shell. Unknowns: the
// normal forces f_q the add-ons exert on the shell at collocation nodes q (grid nodes under each
// footprint, about collocation_spacing apart, edges included) and each add-on's rigid motion
// (a, b, c). Equations: at every node p of add-on P the shell moves with it,
//   sum_q G(p, q) f_q + w_0(p) = a_P + b_P (x_p - x_P) + c_P (s_p - s_P),
// and the add-on is a free body: sum f_q = 0, sum f_q (x_q - x_P) = 0, sum f_q (s_q - s_P) = 0
// over its nodes. G(p, q) = w at p from a unit force at q comes from one solve per distinct
// collocation row x_q: the operator is invariant along s, so a force at (x_q, s_0 + k_q ds) gives
// the same grid shifted by k_q columns. G is symmetric (reciprocity) and the system is the
// saddle-point form of minimum energy under the rigid constraints. With a node spacing at or below
// the bending length (about 5 cm for the paper's shell) the skin cannot bulge between nodes.
ShellSolver::RigidSolution ShellSolver::SolveWithRigidPatches(
    const std::vector<ShellLoad>& loads, const std::vector<RigidPatch>& patches, double spacing_m,
    double s0_m, double collocation_spacing_m) const {
  RigidSolution solution;
  solution.grid = Solve(loads, spacing_m, s0_m);
  if (patches.empty()) return solution;
  ShellGrid& grid = solution.grid;
  if (!(std::isfinite(collocation_spacing_m) && collocation_spacing_m > 0.0 &&
        collocation_spacing_m <= 1.0)) {
    ThrowInvalidArgument("ShellSolver::SolveWithRigidPatches: collocation_spacing_m = " +
                         FormatNumber(collocation_spacing_m) + " is not valid; expected a value in (0, 1]");
  }
  const int step_i =
      std::max(1, static_cast<int>(std::floor(collocation_spacing_m / grid.dx_m + 1e-9)));
  const int step_k =
      std::max(1, static_cast<int>(std::floor(collocation_spacing_m / grid.ds_m + 1e-9)));
  auto indices = [](int low, int high, int step) {
    std::vector<int> out;
    for (int i = low; i <= high; i += step) out.push_back(i);
    if (!out.empty() && out.back() != high) out.push_back(high);
    return out;
  };

  struct Node {
    int i, k_unwrapped, patch;
  };
  std::vector<Node> nodes;
  std::vector<std::pair<std::size_t, std::size_t>> patch_nodes;  // [begin, end) per patch
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const RigidPatch& r = patches[p];
    const std::string name =
        "ShellSolver::SolveWithRigidPatches: patches[" + std::to_string(p) + "] ";
    if (!(std::isfinite(r.x_min_m) && std::isfinite(r.x_max_m) && std::isfinite(r.s_min_m) &&
          std::isfinite(r.s_max_m) && r.x_min_m < r.x_max_m && r.s_min_m < r.s_max_m &&
          r.x_min_m > 0.0 && r.x_max_m < params_.length_m &&
          r.s_max_m - r.s_min_m < circumference_m_)) {
      ThrowInvalidArgument(name + "[" + FormatNumber(r.x_min_m) + ", " + FormatNumber(r.x_max_m) + "] x [" + FormatNumber(r.s_min_m) +
                           ", " + FormatNumber(r.s_max_m) + "] is not valid; expected x_min < x_max inside (0, " +
                           FormatNumber(params_.length_m) + ") and s_min < s_max spanning less than " +
                           FormatNumber(circumference_m_));
    }
    const int i_low = static_cast<int>(std::ceil(r.x_min_m / grid.dx_m - 1e-9));
    const int i_high = static_cast<int>(std::floor(r.x_max_m / grid.dx_m + 1e-9));
    const int k_low = static_cast<int>(std::ceil((r.s_min_m - s0_m) / grid.ds_m - 1e-9));
    const int k_high = static_cast<int>(std::floor((r.s_max_m - s0_m) / grid.ds_m + 1e-9));
    if (i_low > i_high || k_low > k_high) {
      ThrowInvalidArgument(name + "covers no grid node; expected a footprint larger than the grid step (" +
                           FormatNumber(grid.dx_m) + " x " + FormatNumber(grid.ds_m) + " m)");
    }
    const std::size_t begin = nodes.size();
    for (const int i : indices(i_low, i_high, step_i)) {
      for (const int k : indices(k_low, k_high, step_k))
        nodes.push_back({i, k, static_cast<int>(p)});
    }
    patch_nodes.emplace_back(begin, nodes.size());
  }

  // One plain solve per distinct collocation row: a unit force at (x_i, s0).
  std::vector<int> rows;
  for (const Node& n : nodes) rows.push_back(n.i);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  std::vector<ShellGrid> unit(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    unit[r] = Solve({{.kind = ShellLoad::Kind::kPoint,
                      .x_m = rows[r] * grid.dx_m,
                      .s_m = s0_m,
                      .amplitude = 1.0}},
                    spacing_m, s0_m);
  }
  auto row_of = [&](int i) {
    return static_cast<std::size_t>(std::lower_bound(rows.begin(), rows.end(), i) - rows.begin());
  };
  const int ns = grid.ns;
  auto wrap = [ns](int k) { return ((k % ns) + ns) % ns; };

  // Rigid modes per patch: 1, x - x_c (if the nodes span more than one row), s - s_c (if more
  // than one column).
  struct Mode {
    int patch;
    int kind;  // 0: translation, 1: rotation about s, 2: rotation about x
    double centre;
  };
  std::vector<Mode> modes;
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const auto [begin, end] = patch_nodes[p];
    double xc = 0.0, sc = 0.0;
    bool several_i = false, several_k = false;
    for (std::size_t q = begin; q < end; ++q) {
      xc += nodes[q].i * grid.dx_m;
      sc += nodes[q].k_unwrapped * grid.ds_m;
      several_i = several_i || nodes[q].i != nodes[begin].i;
      several_k = several_k || nodes[q].k_unwrapped != nodes[begin].k_unwrapped;
    }
    xc /= static_cast<double>(end - begin);
    sc /= static_cast<double>(end - begin);
    modes.push_back({static_cast<int>(p), 0, 0.0});
    if (several_i) modes.push_back({static_cast<int>(p), 1, xc});
    if (several_k) modes.push_back({static_cast<int>(p), 2, sc});
  }
  auto mode_value = [&](const Mode& mode, const Node& n) {
    if (n.patch != mode.patch) return 0.0;
    if (mode.kind == 0) return 1.0;
    if (mode.kind == 1) return n.i * grid.dx_m - mode.centre;
    return n.k_unwrapped * grid.ds_m - mode.centre;
  };

  const int nc = static_cast<int>(nodes.size());
  const int size = nc + static_cast<int>(modes.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
  for (int p = 0; p < nc; ++p) {
    for (int q = 0; q < nc; ++q) {
      A(p, q) = unit[row_of(nodes[q].i)].At(nodes[p].i,
                                            wrap(nodes[p].k_unwrapped - nodes[q].k_unwrapped));
    }
    rhs(p) = -grid.At(nodes[p].i, wrap(nodes[p].k_unwrapped));
    for (std::size_t r = 0; r < modes.size(); ++r) {
      const double phi = mode_value(modes[r], nodes[p]);
      A(p, nc + static_cast<int>(r)) = -phi;
      A(nc + static_cast<int>(r), p) = phi;
    }
  }
  const Eigen::VectorXd unknowns = A.partialPivLu().solve(rhs);

  for (int q = 0; q < nc; ++q) {
    const double f = unknowns(q);
    solution.reaction_n.push_back(f);
    solution.reaction_i.push_back(nodes[q].i);
    solution.reaction_k.push_back(wrap(nodes[q].k_unwrapped));
    const ShellGrid& g = unit[row_of(nodes[q].i)];
    const int shift = wrap(nodes[q].k_unwrapped);
    for (int i = 0; i < grid.nx; ++i) {
      double* out = &grid.w_m[static_cast<std::size_t>(i) * ns];
      const double* in = &g.w_m[static_cast<std::size_t>(i) * ns];
      // out[k] += f in[(k - shift) mod ns], in two runs without a modulo per node.
      for (int k = shift; k < ns; ++k) out[k] += f * in[k - shift];
      for (int k = 0; k < shift; ++k) out[k] += f * in[k - shift + ns];
    }
  }
  return solution;
}

DecayLengths MeasureDecayLengths(const ShellGrid& grid, double fraction) {
  if (grid.nx < 1 || grid.ns < 1 || grid.w_m.empty()) {
    ThrowInvalidArgument("MeasureDecayLengths: the grid is empty");
  }
  if (!(fraction > 0.0 && fraction < 1.0)) {
    ThrowInvalidArgument("MeasureDecayLengths: fraction = " + FormatNumber(fraction) + " is not in (0, 1)");
  }
  DecayLengths result;
  for (int i = 0; i < grid.nx; ++i) {
    for (int k = 0; k < grid.ns; ++k) {
      if (std::abs(grid.At(i, k)) > result.peak_m) {
        result.peak_m = std::abs(grid.At(i, k));
        result.peak_i = i;
        result.peak_k = k;
      }
    }
  }
  const double level = fraction * result.peak_m;
  // The farthest node still at or above the level, then linear interpolation to the crossing
  // with the next node.
  auto reach = [&](auto value_at, int count, double step) {
    int last = 0;
    for (int d = 1; d < count; ++d) {
      if (value_at(d) >= level) last = d;
    }
    if (last + 1 >= count) return last * step;
    const double a = value_at(last);
    const double b = value_at(last + 1);
    const double t = a > b ? (a - level) / (a - b) : 0.0;
    return (last + std::clamp(t, 0.0, 1.0)) * step;
  };
  result.axial_m = reach([&](int d) { return std::abs(grid.At(result.peak_i + d, result.peak_k)); },
                         grid.nx - result.peak_i, grid.dx_m);
  result.circumferential_m =
      reach([&](int d) { return std::abs(grid.At(result.peak_i, (result.peak_k + d) % grid.ns)); },
            grid.ns / 2 + 1, grid.ds_m);
  return result;
}

}  // namespace swarmtwin
