#pragma once
/// The vibration field of failure sources on a cylindrical patch, from the shell solver: each
/// source is a harmonic normal point force on a simply supported cylinder on a Winkler foundation
/// (services/world/shell_solver.hpp), all in phase; the cue is the peak acceleration amplitude
/// background + omega^2 |w| (m/s^2) sampled on a regular (u, v) grid, the format
/// GriddedVibrationField reads.
///
/// Patch frame: the scenario's surface coordinates uv_S (u = arc length, v = axial position,
/// metres) sit on the shell at s = arc_offset_m + u, x = axial_offset_m + v. The shell's radius is
/// the surface's. Pure C++, no DDS, no JSON. Functions are thread-safe (no shared state).

#include <string>
#include <vector>

#include "services/world/shell_solver.hpp"
#include "services/geometry/surface.hpp"
#include "services/world/vibration_field.hpp"

namespace swarmtwin {

struct ShellFieldParams {
  /// Shell, material, foundation, frequency. radius_m and circumference_m are ignored: the shell
  /// is the closed cylinder of the surface's radius.
  ShellParams shell;
  SeriesParams series;
  double load_n{1.0};            ///< force amplitude of every source, N (paper: 1 N)
  double axial_offset_m{-1.0};   ///< x of the patch's v = 0; < 0 = centred: (L - v_length) / 2
  double arc_offset_m{0.0};      ///< s of the patch's u = 0
  double resolution_m{0.02};     ///< grid spacing upper bound (the solver rounds it down)
  double background_mps2{2e-5};  ///< endemic background added everywhere (as the Gaussian model)
  /// The surface's obstacles on the shell: kRigid = rigid add-ons bonded to it (RigidPatch, the
  /// stiff limit of a stiffened strip), kNone = not part of the structure.
  enum class Obstacles { kRigid, kNone };
  Obstacles obstacles{Obstacles::kRigid};
  double collocation_spacing_m{0.04};  ///< rigid add-ons: node spacing (<= the bending length)
};

/// A field on a regular patch grid, plus where it came from.
struct ShellPatchField {
  double u0_m{0.0}, v0_m{0.0}, du_m{0.0}, dv_m{0.0};
  int nu{0}, nv{0};
  std::vector<double> amplitude_mps2;  ///< row-major, u fastest: [iv * nu + iu]
  double peak_displacement_m{0.0};     ///< max |w| on the patch grid
  double peak_amplitude_mps2{0.0};     ///< max amplitude on the patch grid (background included)
  double axial_offset_m{0.0};          ///< the offset used (after centring)
  ShellSolverInfo solver;
  std::vector<std::string> header;  ///< "key = value" lines describing every input
};

/// Solves the shell for the sources (patch coordinates) and samples the patch.
/// @throws swarmtwin::Error (kInvalidArgument) if the surface is not a cylinder, the patch does
/// not fit on the shell (axial_offset_m + v_length > L), a source is off the patch or on an end of
/// the shell, there are no sources, load_n, resolution_m or background_mps2 is not finite and
/// positive (background >= 0), or as ShellSolver.
ShellPatchField SolveShellField(const Surface& surface, const std::vector<Uv>& sources_uv_S,
                                const ShellFieldParams& params);

/// The field as the simulator reads it.
GriddedVibrationField ToGriddedField(const ShellPatchField& field);

/// Writes the field as a gridded field file: '#' header lines (the parameters), then one
/// "u v amplitude" line per node. @throws swarmtwin::Error (kNotFound) if the file cannot be
/// written.
void WriteGriddedFieldFile(const std::string& path, const ShellPatchField& field);

}  // namespace swarmtwin
