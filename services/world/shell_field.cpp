#include "services/world/shell_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "services/common/error.hpp"
#include "services/common/format.hpp"

namespace swarmtwin {
ShellPatchField SolveShellField(const Surface& surface, const std::vector<Uv>& sources_uv_S,
                                const ShellFieldParams& params) {
  const std::string where = "SolveShellField: ";
  const auto* cylinder = dynamic_cast<const CylinderSurface*>(&surface);
  if (cylinder == nullptr) {
    ThrowInvalidArgument(where + "the surface is a " + surface.kind() + "; expected a cylinder");
  }
  if (sources_uv_S.empty()) ThrowInvalidArgument(where + "no sources; expected at least one");
  if (!(std::isfinite(params.load_n) && params.load_n > 0.0)) {
    ThrowInvalidArgument(where + "load_n = " + FormatNumber(params.load_n) +
                         " is not valid; expected a finite value > 0");
  }
  if (!(std::isfinite(params.resolution_m) && params.resolution_m > 0.0)) {
    ThrowInvalidArgument(where + "resolution_m = " + FormatNumber(params.resolution_m) +
                         " is not valid; expected a finite value > 0");
  }
  if (!(std::isfinite(params.background_mps2) && params.background_mps2 >= 0.0)) {
    ThrowInvalidArgument(where + "background_mps2 = " + FormatNumber(params.background_mps2) +
                         " is not valid; expected a finite value >= 0");
  }
  if (!std::isfinite(params.axial_offset_m) || !std::isfinite(params.arc_offset_m)) {
    ThrowInvalidArgument(where + "offsets (" + FormatNumber(params.arc_offset_m) + ", " +
                         FormatNumber(params.axial_offset_m) + ") are not finite");
  }

  ShellParams shell = params.shell;
  shell.radius_m = cylinder->radius_m();
  shell.circumference_m = 0.0;
  const ShellSolver solver(shell, params.series);  // validates the shell
  const double length = shell.length_m;
  const double v_length = surface.v_length_m();
  const double offset =
      params.axial_offset_m < 0.0 ? 0.5 * (length - v_length) : params.axial_offset_m;
  if (offset < 0.0 || offset + v_length > length * (1.0 + 1e-12)) {
    ThrowInvalidArgument(where + "the patch's axial span [" + FormatNumber(offset) + ", " + FormatNumber(offset + v_length) +
                         "] m does not fit on the shell [0, " + FormatNumber(length) +
                         "] m; expected axial_offset_m in [0, " + FormatNumber(length - v_length) +
                         "] and a shell length_m >= the patch's axial length " + FormatNumber(v_length));
  }

  std::vector<ShellLoad> loads;
  for (std::size_t i = 0; i < sources_uv_S.size(); ++i) {
    const Uv& uv = sources_uv_S[i];
    if (!surface.Contains(uv)) {
      ThrowInvalidArgument(where + "sources[" + std::to_string(i) + "] = (" + FormatNumber(uv.x()) + ", " +
                           FormatNumber(uv.y()) + ") is not on the patch [0, " + FormatNumber(surface.u_length_m()) +
                           "] x [0, " + FormatNumber(v_length) + "]");
    }
    const double x = offset + uv.y();
    if (!(x > 0.0 && x < length)) {
      ThrowInvalidArgument(where + "sources[" + std::to_string(i) + "] sits on an end of the shell (x = " +
                           FormatNumber(x) + " m); expected x in (0, " + FormatNumber(length) + ")");
    }
    loads.push_back({.kind = ShellLoad::Kind::kPoint,
                     .x_m = x,
                     .s_m = params.arc_offset_m + uv.x(),
                     .amplitude = params.load_n});
  }

  std::vector<RigidPatch> patches;
  if (params.obstacles == ShellFieldParams::Obstacles::kRigid) {
    for (const RectUv& obstacle : surface.obstacles()) {
      patches.push_back({.x_min_m = offset + obstacle.v_min_m,
                         .x_max_m = offset + obstacle.v_max_m,
                         .s_min_m = params.arc_offset_m + obstacle.u_min_m,
                         .s_max_m = params.arc_offset_m + obstacle.u_max_m});
    }
  }
  const ShellGrid grid =
      solver
          .SolveWithRigidPatches(loads, patches, params.resolution_m, params.arc_offset_m,
                                 params.collocation_spacing_m)
          .grid;
  const double omega = 2.0 * std::numbers::pi * shell.frequency_hz;

  // Patch nodes: columns k = 0.. cover u in [0, u_length] (u_k = k ds, wrapping), rows cover
  // v in [v0, v_length] with v0 <= 0 the last solver node at or before the patch's start.
  ShellPatchField field;
  field.solver = solver.info();
  field.axial_offset_m = offset;
  field.du_m = grid.ds_m;
  field.dv_m = grid.dx_m;
  field.nu = static_cast<int>(std::ceil(surface.u_length_m() / grid.ds_m - 1e-9)) + 1;
  const int i_first = static_cast<int>(std::floor(offset / grid.dx_m + 1e-9));
  const int i_last =
      std::min(grid.nx - 1, static_cast<int>(std::ceil((offset + v_length) / grid.dx_m - 1e-9)));
  field.nv = i_last - i_first + 1;
  field.u0_m = 0.0;
  field.v0_m = i_first * grid.dx_m - offset;
  field.amplitude_mps2.resize(static_cast<std::size_t>(field.nu) * field.nv);
  for (int iv = 0; iv < field.nv; ++iv) {
    for (int iu = 0; iu < field.nu; ++iu) {
      const double w = grid.At(i_first + iv, iu % grid.ns);
      field.peak_displacement_m = std::max(field.peak_displacement_m, std::abs(w));
      const double amplitude = params.background_mps2 + omega * omega * std::abs(w);
      field.amplitude_mps2[static_cast<std::size_t>(iv) * field.nu + iu] = amplitude;
      field.peak_amplitude_mps2 = std::max(field.peak_amplitude_mps2, amplitude);
    }
  }

  auto& h = field.header;
  h.push_back(
      "model = shell (Donnell-Mushtari cylinder on a Winkler foundation, simply supported "
      "ends, Navier series; services/world/shell_solver.hpp)");
  h.push_back(
      "amplitude = background_mps2 + (2 pi frequency_hz)^2 |w|, m/s^2; all sources in phase");
  h.push_back("radius_m = " + FormatNumber(shell.radius_m) + ", length_m = " + FormatNumber(length) +
              ", thickness_m = " + FormatNumber(shell.thickness_m));
  h.push_back("youngs_modulus_pa = " + FormatNumber(shell.youngs_modulus_pa) + ", poisson_ratio = " +
              FormatNumber(shell.poisson_ratio) + ", density_kgpm3 = " + FormatNumber(shell.density_kgpm3));
  h.push_back("foundation_npm3 = " + FormatNumber(shell.foundation_npm3) +
              ", frequency_hz = " + FormatNumber(shell.frequency_hz) + ", load_n = " + FormatNumber(params.load_n) +
              ", background_mps2 = " + FormatNumber(params.background_mps2));
  std::string obstacles = "obstacles = ";
  if (surface.obstacles().empty()) {
    obstacles += "none on the surface";
  } else if (patches.empty()) {
    obstacles += "not part of the structure (" + std::to_string(surface.obstacles().size()) +
                 " on the surface)";
  } else {
    obstacles +=
        "rigid add-ons, collocation_spacing_m = " + FormatNumber(params.collocation_spacing_m) + ":";
    for (const RectUv& o : surface.obstacles()) {
      obstacles += " u [" + FormatNumber(o.u_min_m) + ", " + FormatNumber(o.u_max_m) + "] v [" + FormatNumber(o.v_min_m) +
                   ", " + FormatNumber(o.v_max_m) + "]";
    }
  }
  h.push_back(obstacles);
  std::string sources = "sources_uv_m =";
  for (const Uv& uv : sources_uv_S) sources += " (" + FormatNumber(uv.x()) + ", " + FormatNumber(uv.y()) + ")";
  h.push_back(sources);
  h.push_back("patch: s = " + FormatNumber(params.arc_offset_m) + " + u, x = " + FormatNumber(offset) +
              " + v; grid du = " + FormatNumber(field.du_m) + " m, dv = " + FormatNumber(field.dv_m) + " m, " +
              std::to_string(field.nu) + " x " + std::to_string(field.nv) + " nodes");
  h.push_back("series: axial_modes = " + std::to_string(field.solver.axial_modes) +
              ", circumferential_modes = " + std::to_string(field.solver.circumferential_modes) +
              ", bending_length_m = " + FormatNumber(field.solver.bending_length_m));
  h.push_back("lowest_natural_frequency_hz = " + FormatNumber(field.solver.lowest_natural_frequency_hz) +
              ", peak_displacement_m = " + FormatNumber(field.peak_displacement_m) +
              ", peak_amplitude_mps2 = " + FormatNumber(field.peak_amplitude_mps2));
  return field;
}

GriddedVibrationField ToGriddedField(const ShellPatchField& field) {
  return GriddedVibrationField(field.u0_m, field.v0_m, field.du_m, field.dv_m, field.nu, field.nv,
                               field.amplitude_mps2);
}

void WriteGriddedFieldFile(const std::string& path, const ShellPatchField& field) {
  std::ofstream out(path);
  if (!out) {
    throw Error(ErrorCode::kNotFound,
                "WriteGriddedFieldFile: cannot open " + path + " for writing");
  }
  out << "# swarmtwin gridded vibration field: u_m v_m amplitude_mps2\n";
  for (const std::string& line : field.header) out << "# " << line << "\n";
  char buffer[96];
  for (int iv = 0; iv < field.nv; ++iv) {
    for (int iu = 0; iu < field.nu; ++iu) {
      std::snprintf(buffer, sizeof(buffer), "%.9g %.9g %.9g\n", field.u0_m + iu * field.du_m,
                    field.v0_m + iv * field.dv_m,
                    field.amplitude_mps2[static_cast<std::size_t>(iv) * field.nu + iu]);
      out << buffer;
    }
  }
  out.close();
  if (!out) throw Error(ErrorCode::kNotFound, "WriteGriddedFieldFile: writing " + path + " failed");
}

}  // namespace swarmtwin
