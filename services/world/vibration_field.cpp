#include "services/world/vibration_field.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace swarmtwin {
namespace {


}  // namespace

// ----------------------------------------------------------------------------------------------
// GaussianVibrationField

GaussianVibrationField::GaussianVibrationField(const Surface& surface, GaussianFieldParams params)
    : surface_(surface), params_(std::move(params)) {
  const std::string where = "GaussianVibrationField: ";
  for (std::size_t i = 0; i < params_.sources.size(); ++i) {
    VibrationSource& source = params_.sources[i];
    const std::string name = where + "sources[" + std::to_string(i) + "].";
    if (!std::isfinite(source.uv_S.x()) || !std::isfinite(source.uv_S.y()) ||
        !surface_.Contains(source.uv_S)) {
      ThrowInvalidArgument(name + "uv_S = " + FormatVector(source.uv_S) + " is not a point of the patch [0, " +
                           FormatNumber(surface_.u_length_m()) + "] x [0, " + FormatNumber(surface_.v_length_m()) + "]");
    }
    source.uv_S = surface_.Normalize(source.uv_S);
    if (!std::isfinite(source.peak_mps2) || source.peak_mps2 < 0.0) {
      ThrowInvalidArgument(name + "peak_mps2 = " + FormatNumber(source.peak_mps2) +
                           " is not valid; expected a finite value >= 0");
    }
    if (!std::isfinite(source.sigma_u_m) || source.sigma_u_m <= 0.0) {
      ThrowInvalidArgument(name + "sigma_u_m = " + FormatNumber(source.sigma_u_m) +
                           " is not valid; expected a finite value > 0");
    }
    if (!std::isfinite(source.sigma_v_m) || source.sigma_v_m <= 0.0) {
      ThrowInvalidArgument(name + "sigma_v_m = " + FormatNumber(source.sigma_v_m) +
                           " is not valid; expected a finite value > 0");
    }
  }
  if (!std::isfinite(params_.background_mps2) || params_.background_mps2 < 0.0) {
    ThrowInvalidArgument(where + "background_mps2 = " + FormatNumber(params_.background_mps2) +
                         " is not valid; expected a finite value >= 0");
  }
  if (!(params_.obstacle_transmission >= 0.0 && params_.obstacle_transmission <= 1.0)) {
    ThrowInvalidArgument(where + "obstacle_transmission = " + FormatNumber(params_.obstacle_transmission) +
                         " is not valid; expected a value in [0, 1]");
  }
}

double GaussianVibrationField::AmplitudeAt(const Uv& uv_S) const {
  if (!std::isfinite(uv_S.x()) || !std::isfinite(uv_S.y())) {
    ThrowInvalidArgument("GaussianVibrationField::AmplitudeAt: uv_S = " + FormatVector(uv_S) +
                         " is not finite");
  }
  double amplitude = params_.background_mps2;
  for (const VibrationSource& source : params_.sources) {
    const Uv d = surface_.Displacement(source.uv_S, uv_S);
    const double eu = d.x() / source.sigma_u_m;
    const double ev = d.y() / source.sigma_v_m;
    double contribution = source.peak_mps2 * std::exp(-0.5 * (eu * eu + ev * ev));
    if (contribution == 0.0 || params_.obstacle_transmission == 1.0) {
      amplitude += contribution;
      continue;
    }
    const int crossed = surface_.ObstaclesCrossed(source.uv_S, uv_S);
    for (int i = 0; i < crossed; ++i) contribution *= params_.obstacle_transmission;
    amplitude += contribution;
  }
  return amplitude;
}

// ----------------------------------------------------------------------------------------------
// GriddedVibrationField

GriddedVibrationField::GriddedVibrationField(double u0_m, double v0_m, double du_m, double dv_m,
                                             int nu, int nv, std::vector<double> values)
    : u0_m_(u0_m), v0_m_(v0_m), du_m_(du_m), dv_m_(dv_m), nu_(nu), nv_(nv),
      values_(std::move(values)) {
  const std::string where = "GriddedVibrationField: ";
  if (!std::isfinite(u0_m) || !std::isfinite(v0_m)) {
    ThrowInvalidArgument(where + "origin (" + FormatNumber(u0_m) + ", " + FormatNumber(v0_m) + ") is not finite");
  }
  if (!std::isfinite(du_m) || du_m <= 0.0 || !std::isfinite(dv_m) || dv_m <= 0.0) {
    ThrowInvalidArgument(where + "spacing (" + FormatNumber(du_m) + ", " + FormatNumber(dv_m) +
                         ") is not valid; expected finite values > 0");
  }
  if (nu < 1 || nv < 1) {
    ThrowInvalidArgument(where + "grid size " + std::to_string(nu) + " x " + std::to_string(nv) +
                         " is not valid; expected at least 1 x 1");
  }
  const std::size_t expected = static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv);
  if (values_.size() != expected) {
    ThrowInvalidArgument(where + "got " + std::to_string(values_.size()) + " values for a " +
                         std::to_string(nu) + " x " + std::to_string(nv) + " grid; expected " +
                         std::to_string(expected));
  }
  for (std::size_t i = 0; i < values_.size(); ++i) {
    if (!std::isfinite(values_[i]) || values_[i] < 0.0) {
      ThrowInvalidArgument(where + "values[" + std::to_string(i) + "] = " + FormatNumber(values_[i]) +
                           " is not valid; expected a finite amplitude >= 0");
    }
  }
}

double GriddedVibrationField::AmplitudeAt(const Uv& uv_S) const {
  if (!std::isfinite(uv_S.x()) || !std::isfinite(uv_S.y())) {
    ThrowInvalidArgument("GriddedVibrationField::AmplitudeAt: uv_S = " + FormatVector(uv_S) +
                         " is not finite");
  }
  // Cell index and fraction along one axis, clamped to the grid.
  auto locate = [](double x, double x0, double dx, int n, int& i0, int& i1, double& t) {
    const double f = std::clamp((x - x0) / dx, 0.0, static_cast<double>(n - 1));
    i0 = std::min(static_cast<int>(std::floor(f)), std::max(n - 2, 0));
    i1 = std::min(i0 + 1, n - 1);
    t = std::clamp(f - i0, 0.0, 1.0);
  };
  int iu0, iu1, iv0, iv1;
  double tu, tv;
  locate(uv_S.x(), u0_m_, du_m_, nu_, iu0, iu1, tu);
  locate(uv_S.y(), v0_m_, dv_m_, nv_, iv0, iv1, tv);
  auto at = [this](int iu, int iv) { return values_[static_cast<std::size_t>(iv) * nu_ + iu]; };
  const double low = (1.0 - tu) * at(iu0, iv0) + tu * at(iu1, iv0);
  const double high = (1.0 - tu) * at(iu0, iv1) + tu * at(iu1, iv1);
  return (1.0 - tv) * low + tv * high;
}

GriddedVibrationField GriddedVibrationField::FromFile(const std::string& path) {
  const std::string where = "GriddedVibrationField::FromFile(" + path + "): ";
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kNotFound, where + "cannot open the file for reading");

  struct Point {
    double u, v, amplitude;
    int line;
  };
  std::vector<Point> points;
  std::string text;
  for (int line_number = 1; std::getline(in, text); ++line_number) {
    const std::string content = text.substr(0, text.find('#'));
    std::istringstream tokens(content);
    std::vector<std::string> words;
    for (std::string word; tokens >> word;) words.push_back(word);
    if (words.empty()) continue;
    const std::string line = where + "line " + std::to_string(line_number) + ": ";
    double value[3];
    bool ok = words.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) {
      std::size_t used = 0;
      try {
        value[i] = std::stod(words[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      ok = used == words[i].size() && std::isfinite(value[i]);
    }
    if (!ok) {
      ThrowInvalidArgument(line + "expected three finite numbers \"u v amplitude\", got \"" + text + "\"");
    }
    if (value[2] < 0.0) {
      ThrowInvalidArgument(line + "amplitude " + words[2] + " is negative; expected a value >= 0 m/s^2");
    }
    points.push_back({value[0], value[1], value[2], line_number});
  }
  if (points.empty()) ThrowInvalidArgument(where + "no data lines; expected \"u v amplitude\" lines");

  // The grid: distinct coordinates per axis, a uniform spacing, every node exactly once.
  auto axis = [&](auto coordinate, const char* name, double& x0, double& dx, int& n) {
    std::vector<double> xs;
    for (const Point& p : points) xs.push_back(coordinate(p));
    std::sort(xs.begin(), xs.end());
    const double span = xs.back() - xs.front();
    const double merge = 1e-9 * std::max(1.0, std::abs(span));
    std::vector<double> distinct;
    for (const double x : xs) {
      if (distinct.empty() || x - distinct.back() > merge) distinct.push_back(x);
    }
    if (distinct.size() < 2) {
      ThrowInvalidArgument(where + "all points share " + name + " = " + FormatNumber(distinct.front()) +
                           "; expected a grid with at least 2 distinct " + name + " values");
    }
    x0 = distinct.front();
    n = static_cast<int>(distinct.size());
    dx = span / (n - 1);
    for (std::size_t i = 1; i < distinct.size(); ++i) {
      const double gap = distinct[i] - distinct[i - 1];
      if (std::abs(gap - dx) > 1e-6 * dx) {
        for (const Point& p : points) {
          if (std::abs(coordinate(p) - distinct[i]) <= merge) {
            ThrowInvalidArgument(where + "line " + std::to_string(p.line) + ": " + name + " = " +
                                 FormatNumber(distinct[i]) + " breaks the uniform spacing (gap " + FormatNumber(gap) +
                                 ", expected " + FormatNumber(dx) + " from " + FormatNumber(x0) + " to " +
                                 FormatNumber(xs.back()) + " in " + std::to_string(n - 1) + " steps)");
          }
        }
      }
    }
  };
  double u0, du, v0, dv;
  int nu, nv;
  axis([](const Point& p) { return p.u; }, "u", u0, du, nu);
  axis([](const Point& p) { return p.v; }, "v", v0, dv, nv);

  std::vector<double> values(static_cast<std::size_t>(nu) * nv, 0.0);
  std::vector<int> line_of(values.size(), 0);
  for (const Point& p : points) {
    const int iu = static_cast<int>(std::lround((p.u - u0) / du));
    const int iv = static_cast<int>(std::lround((p.v - v0) / dv));
    const std::size_t index = static_cast<std::size_t>(iv) * nu + iu;
    if (line_of[index] != 0) {
      ThrowInvalidArgument(where + "line " + std::to_string(p.line) + ": point (" + FormatNumber(p.u) + ", " +
                           FormatNumber(p.v) + ") repeats line " + std::to_string(line_of[index]));
    }
    line_of[index] = p.line;
    values[index] = p.amplitude;
  }
  for (std::size_t index = 0; index < values.size(); ++index) {
    if (line_of[index] == 0) {
      const double u = u0 + du * static_cast<double>(index % nu);
      const double v = v0 + dv * static_cast<double>(index / nu);
      ThrowInvalidArgument(where + "the points do not form a full " + std::to_string(nu) + " x " +
                           std::to_string(nv) + " grid: no line gives the point (" + FormatNumber(u) + ", " +
                           FormatNumber(v) + ")");
    }
  }
  return GriddedVibrationField(u0, v0, du, dv, nu, nv, std::move(values));
}

// ----------------------------------------------------------------------------------------------
// VibrationSensor

VibrationSensor::VibrationSensor(const VibrationField& field, SensorParams params,
                                 std::uint64_t seed)
    : field_(field), params_(params), rng_(seed),
      // std::normal_distribution needs sigma > 0; a noise-free sensor never draws from it.
      noise_(0.0, params.noise_sigma_mps2 > 0.0 ? params.noise_sigma_mps2 : 1.0) {
  if (!std::isfinite(params_.noise_sigma_mps2) || params_.noise_sigma_mps2 < 0.0) {
    ThrowInvalidArgument("VibrationSensor: noise_sigma_mps2 = " + FormatNumber(params_.noise_sigma_mps2) +
                         " is not valid; expected a finite value >= 0");
  }
}

double VibrationSensor::Read(const Uv& uv_S) {
  const double clean = field_.AmplitudeAt(uv_S);
  if (params_.noise_sigma_mps2 == 0.0) return clean;
  return std::max(0.0, clean + noise_(rng_));
}

}  // namespace swarmtwin
