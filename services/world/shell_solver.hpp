#pragma once
/// The radial vibration of a thin circular cylindrical shell on a Winkler (elastic) foundation
/// under harmonic normal loads: the Donnell–Mushtari shallow-shell equations with simply
/// supported (shear-diaphragm) ends, solved as a Navier double series
///   w(x, s) = sum_m sum_j W_mj sin(alpha_m x) exp(i beta_j s),
///   alpha_m = m pi / L (m = 1..M),  beta_j = 2 pi j / C (j = -N..N),
/// and evaluated on a regular grid by an inverse FFT (Eigen's unsupported/Eigen/FFT).
///
/// Frame: x is the axial coordinate in [0, L] (metres), s the arc length around the shell in
/// [0, C) (metres, periodic), w the radial displacement amplitude (metres, positive along the
/// load). The closed cylinder has C = 2 pi R; a periodic "panel" of any period C with the same
/// curvature 1/R is also allowed (R = +infinity: a flat plate), which is how the flat-plate limit
/// is reached without an infinite circumference.
///
/// Loads are in phase and harmonic at one frequency f; the model is undamped, so the response is
/// in phase too and w is a real amplitude (signed). The frequency must lie below the lowest natural
/// frequency of the truncated series (the solver reports it): above it an undamped model has
/// resonances that a real structure damps.
///
/// Pure C++, no DDS, no JSON. Immutable after construction; Solve may be called from several
/// threads at once.

#include <cstddef>
#include <vector>

namespace swarmtwin {

/// The shell, its material, its foundation and the excitation frequency (SI units).
/// Defaults: the paper's ANSYS case (2 mm steel, R = 4 m, L = 6 m, 1e-4 N/mm^3, 1 Hz) with ANSYS's
/// default structural steel.
struct ShellParams {
  double radius_m{4.0};             ///< R, > 0; +infinity gives a flat plate
  double length_m{6.0};             ///< L, axial length between the simply supported ends
  double circumference_m{0.0};      ///< C, the period in s; 0 = closed cylinder (2 pi R)
  double thickness_m{0.002};        ///< h
  double youngs_modulus_pa{200e9};  ///< E
  double poisson_ratio{0.3};        ///< nu, in (-1, 0.5)
  double density_kgpm3{7850.0};     ///< rho
  double foundation_npm3{1e5};      ///< k, Winkler modulus (pressure per radial displacement)
  double frequency_hz{1.0};         ///< f >= 0; 0 = static
};

/// Where the Navier series is cut off.
struct SeriesParams {
  /// Highest axial mode M (alpha_M = M pi / L). 0 = automatic (see cutoff_factor).
  int axial_modes{0};
  /// Highest circumferential wave number N (beta_N = 2 pi N / C). 0 = automatic.
  int circumferential_modes{0};
  /// Automatic cut-off: modes up to the wavenumber cutoff_factor / l_c, with l_c =
  /// (D / (k + E h / R^2))^(1/4) the shortest bending length of the shell on its foundation.
  double cutoff_factor{20.0};
};

/// A harmonic normal load (amplitude, in phase with every other load of a solve).
struct ShellLoad {
  enum class Kind { kPoint, kRing };
  Kind kind{Kind::kPoint};
  double x_m{0.0};  ///< axial position, in (0, L)
  double s_m{0.0};  ///< arc position (point loads), any finite value (periodic)
  /// Point load: force amplitude in N. Ring load: line load in N/m, uniform around the shell.
  double amplitude{1.0};
};

/// The radial displacement amplitude on the solver's grid: x_i = i dx (i = 0..nx-1, the last
/// node at x = L), s_k = s0 + k ds (k = 0..ns-1, periodic: s_ns = s0 + C).
struct ShellGrid {
  double dx_m{0.0};
  double ds_m{0.0};
  double s0_m{0.0};
  int nx{0};
  int ns{0};
  std::vector<double> w_m;  ///< row-major, s fastest: w_m[i * ns + k]
  double At(int i, int k) const { return w_m[static_cast<std::size_t>(i) * ns + k]; }
};

/// Summary numbers of a solver (for headers and reports).
struct ShellSolverInfo {
  double bending_stiffness_nm{0.0};  ///< D = E h^3 / (12 (1 - nu^2)), N m
  double bending_length_m{0.0};      ///< l_c = (D / (k + E h / R^2))^(1/4)
  /// Over the truncated series, in-plane inertia included.
  double lowest_natural_frequency_hz{0.0};
  int axial_modes{0};            ///< M used
  int circumferential_modes{0};  ///< N used
};

/// A rigid add-on (a ridge, a box) bonded to the shell over the footprint [x_min, x_max] x
/// [s_min, s_max] (shell coordinates, metres). It is the stiff limit of a stiffened strip: the
/// shell's normal displacement under it is that of a rigid plate,
/// w = a + b (x - x_c) + c (s - s_c), and, carrying no load and (at a quasi-static frequency) no
/// inertia, the add-on is in equilibrium: the normal forces it exerts on the shell have zero
/// resultant and zero moments.
/// In-plane bonding is not modelled (shallow-shell normal coupling only).
struct RigidPatch {
  double x_min_m{0.0};
  double x_max_m{0.0};
  double s_min_m{0.0};
  double s_max_m{0.0};
};

class ShellSolver {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) naming the field for a non-finite or
  /// out-of-range parameter (every length, E, rho > 0, k >= 0, nu in (-1, 0.5), f >= 0, mode counts
  /// >= 0 and at most 100000, cutoff_factor in [1, 1000]), for an infinite radius without a
  /// circumference, for a circumference above 2 pi R, and for a frequency at or above the lowest
  /// natural frequency of the truncated series.
  ShellSolver(const ShellParams& params, const SeriesParams& series = {});

  const ShellParams& params() const { return params_; }
  const ShellSolverInfo& info() const { return info_; }
  /// C: the period in s (2 pi R for a closed cylinder).
  double circumference_m() const { return circumference_m_; }

  /// Radial displacement per unit modal pressure of the mode sin(alpha x) cos(beta s), m/Pa:
  /// the 3 x 3 Donnell–Mushtari mode equations with the in-plane displacements condensed out
  /// (in-plane and radial inertia included).
  double ModalCompliance(double alpha_per_m, double beta_per_m) const;
  /// The same from Donnell's single eighth-order equation (radial inertia only):
  /// 1 / (D lambda^4 + E h alpha^4 / (R^2 lambda^4) + k - rho h omega^2),
  /// lambda^2 = alpha^2 + beta^2.
  double DonnellCompliance(double alpha_per_m, double beta_per_m) const;

  /// The radial displacement amplitude over the whole shell under the sum of the loads, on a grid
  /// whose spacing along each axis is at most spacing_m (rounded down to an FFT-friendly node
  /// count) with s0_m the arc position of its first column. Exact values of the truncated series
  /// at the nodes (modes above the grid's Nyquist limit are folded, not dropped).
  /// @throws swarmtwin::Error (kInvalidArgument) for no loads, a load off the shell (x not in
  /// (0, L), non-finite s or amplitude), a spacing that is not finite, <= 0 or gives more than
  /// 2e7 nodes.
  ShellGrid Solve(const std::vector<ShellLoad>& loads, double spacing_m, double s0_m = 0.0) const;

  /// As Solve, with rigid add-ons bonded to the shell (see RigidPatch). Returns the grid and the
  /// normal forces the add-ons exert on the shell at their collocation nodes.
  /// @throws swarmtwin::Error (kInvalidArgument) as Solve, and for a patch that is not finite,
  /// has x_min >= x_max or s_min >= s_max, lies off (0, L) in x, covers no grid node, or for a
  /// collocation_spacing_m not in (0, 1] m (below the grid step: every node).
  struct RigidSolution {
    ShellGrid grid;
    std::vector<double> reaction_n;           ///< per collocation node, patch by patch
    std::vector<int> reaction_i, reaction_k;  ///< the nodes' grid indices
  };
  RigidSolution SolveWithRigidPatches(const std::vector<ShellLoad>& loads,
                                      const std::vector<RigidPatch>& patches, double spacing_m,
                                      double s0_m = 0.0, double collocation_spacing_m = 0.04) const;

 private:
  /// Radial displacement per unit modal pressure, [m - 1][j] for m = 1..M, j = 0..N.
  double CompliancePerMode(int m, int j) const {
    return compliance_[static_cast<std::size_t>(m - 1) * (info_.circumferential_modes + 1) + j];
  }

  ShellParams params_;
  double circumference_m_{0.0};
  ShellSolverInfo info_;
  std::vector<double> compliance_;
};

/// The distance from the peak of |w| along +x and along +s (wrapping) beyond which |w| stays below
/// fraction * peak. Used to state how anisotropic a field is.
struct DecayLengths {
  double peak_m{0.0};  ///< max |w| on the grid
  int peak_i{0};
  int peak_k{0};
  double axial_m{0.0};
  double circumferential_m{0.0};
};
/// @throws swarmtwin::Error (kInvalidArgument) for an empty grid or a fraction not in (0, 1).
DecayLengths MeasureDecayLengths(const ShellGrid& grid, double fraction);

}  // namespace swarmtwin
