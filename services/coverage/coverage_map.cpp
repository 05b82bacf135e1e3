#include "services/coverage/coverage_map_impl.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace swarmtwin {
using namespace coverage_internal;

namespace {

void ValidateParams(const CoverageMapParams& params) {
  const std::string where = "CoverageMap: params.";
  if (!std::isfinite(params.resolution_m) || params.resolution_m <= 0.0) {
    ThrowInvalidArgument(where + "resolution_m = " + FormatNumber(params.resolution_m) +
                         " is not valid; expected a finite value > 0");
  }
  if (!(params.covered_threshold > 0.0 && params.covered_threshold <= 1.0)) {
    ThrowInvalidArgument(where + "covered_threshold = " + FormatNumber(params.covered_threshold) +
                         " is not valid; expected a value in (0, 1]");
  }
  if (!std::isfinite(params.sensor.sigma_m) || params.sensor.sigma_m <= 0.0) {
    ThrowInvalidArgument(where + "sensor.sigma_m = " + FormatNumber(params.sensor.sigma_m) +
                         " is not valid; expected a finite value > 0");
  }
  if (!(params.sensor.peak_certainty > 0.0 && params.sensor.peak_certainty <= 1.0)) {
    ThrowInvalidArgument(where + "sensor.peak_certainty = " + FormatNumber(params.sensor.peak_certainty) +
                         " is not valid; expected a value in (0, 1]");
  }
  if (!std::isfinite(params.sensor.cutoff_sigmas) || params.sensor.cutoff_sigmas <= 0.0) {
    ThrowInvalidArgument(where + "sensor.cutoff_sigmas = " + FormatNumber(params.sensor.cutoff_sigmas) +
                         " is not valid; expected a finite value > 0");
  }
  ValidateShard(params.shard, where + "shard");
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// SensorModelParams

double SensorModelParams::CertaintyAt(double distance_m) const {
  const double d = std::abs(distance_m);
  if (!(d <= cutoff_m())) return 0.0;  // also NaN
  return peak_certainty * std::exp(-d * d / (2.0 * sigma_m * sigma_m));
}

double SensorModelParams::SweepWidth(double threshold) const {
  if (threshold > peak_certainty) return 0.0;
  if (threshold <= 0.0) return 2.0 * cutoff_m();
  // Beyond the cutoff nothing is raised, so the strip is never wider than 2 cutoffs.
  return std::min(2.0 * sigma_m * std::sqrt(2.0 * std::log(peak_certainty / threshold)),
                  2.0 * cutoff_m());
}

// ----------------------------------------------------------------------------------------------
// CoverageMap

CoverageMap::CoverageMap(const Surface& surface, const CoverageMapParams& params)
    : surface_(&surface), params_(params) {
  ValidateParams(params_);
  impl_ = std::make_unique<Impl>(surface, params_);
}

CoverageMap::CoverageMap(const Surface* surface, const CoverageMapParams& params,
                         std::unique_ptr<Impl> impl, Totals totals)
    : surface_(surface), params_(params), impl_(std::move(impl)), totals_(totals) {}

CoverageMap::~CoverageMap() = default;
CoverageMap::CoverageMap(CoverageMap&&) noexcept = default;
CoverageMap& CoverageMap::operator=(CoverageMap&&) noexcept = default;

CoverageMap CoverageMap::Clone() const {
  auto copy = std::make_unique<Impl>(*impl_);
  copy->CacheNodes();
  return CoverageMap(surface_, params_, std::move(copy), totals_);
}

std::size_t CoverageMap::Observe(const Uv& uv_S) {
  if (!std::isfinite(uv_S.x()) || !std::isfinite(uv_S.y())) {
    ThrowInvalidArgument("CoverageMap::Observe: uv_S = " + FormatVector(uv_S) + " is not finite");
  }
  if (!surface_->IsInspectable(uv_S)) {
    std::string why = "outside the patch [0, " + FormatNumber(surface_->u_length_m()) + "] x [0, " +
                      FormatNumber(surface_->v_length_m()) + "]";
    if (surface_->Contains(uv_S)) why = "inside an obstacle";
    ThrowInvalidArgument("CoverageMap::Observe: uv_S = " + FormatVector(uv_S) + " is not inspectable (" + why +
                         "); expected a point of the inspectable surface");
  }
  Impl& m = *impl_;
  const Uv n = surface_->Normalize(uv_S);
  const bool wraps = surface_->wraps_u();
  const double u_length = surface_->u_length_m();
  // The short way round a cylinder: d_u = min(d_u, wrap - d_u), no branch.
  const double wrap = wraps ? u_length : std::numeric_limits<double>::infinity();
  const double inv_two_sigma2 = 1.0 / (2.0 * params_.sensor.sigma_m * params_.sensor.sigma_m);
  const double peak = params_.sensor.peak_certainty;
  const double threshold = params_.covered_threshold;
  const int bu = m.BucketU(n.x());
  const int bv = m.BucketV(n.y());
  // The squared distance from the sample to a neighbouring bucket's rectangle: one bucket width
  // minus the sample's offset in its own bucket, per axis (0 for its own row or column). Around a
  // cylinder of fewer than 3 buckets a neighbour is also reached the other way: no gap along u.
  const double in_u = n.x() - bu * m.bucket_u_m;
  const double in_v = n.y() - bv * m.bucket_v_m;
  const bool gap_u_valid = !wraps || m.buckets_u >= 3;
  const auto gap = [](int d, double in, double width) {
    return d < 0 ? std::max(0.0, in) : d > 0 ? std::max(0.0, width - in) : 0.0;
  };
  std::size_t raised = 0;
  for (int jv = std::max(bv - 1, 0); jv <= std::min(bv + 1, m.buckets_v - 1); ++jv) {
    const double gap_v = gap(jv - bv, in_v, m.bucket_v_m);
    for (int du = -1; du <= 1; ++du) {
      int ju = bu + du;
      if (wraps) {
        // With fewer than 3 buckets a bucket is visited twice: harmless, raising is idempotent.
        ju = (ju + m.buckets_u) % m.buckets_u;
      } else if (ju < 0 || ju >= m.buckets_u) {
        continue;
      }
      const std::size_t b = static_cast<std::size_t>(jv) * m.buckets_u + ju;
      const double gap_u = gap_u_valid ? gap(du, in_u, m.bucket_u_m) : 0.0;
      if (gap_u * gap_u + gap_v * gap_v >= m.bucket_max_raise_d2[b]) continue;
      const std::uint32_t end = m.bucket_begin[b + 1];
      const std::size_t raised_before = raised;
      for (std::uint32_t slot = m.bucket_begin[b]; slot < end; ++slot) {
        const double d_u0 = std::abs(m.bucket_cell_u[slot] - n.x());
        const double d_u = std::min(d_u0, wrap - d_u0);
        const double d_v = m.bucket_cell_v[slot] - n.y();
        const double d2 = d_u * d_u + d_v * d_v;
        if (!(d2 < m.bucket_raise_d2[slot])) continue;
        const double value = peak * std::exp(-d2 * inv_two_sigma2);
        if (m.Raise(m.bucket_cell[slot], value, threshold, totals_)) {
          ++raised;
        }
      }
      if (raised != raised_before) m.RefreshBucketMax(b);
    }
  }
  return raised;
}

bool CoverageMap::Raise(std::size_t cell, double certainty) {
  if (cell >= impl_->cells.size()) {
    ThrowInvalidArgument("CoverageMap::Raise: cell " + std::to_string(cell) +
                         " does not exist; expected an index below " +
                         std::to_string(impl_->cells.size()));
  }
  if (!(certainty >= 0.0 && certainty <= 1.0)) {
    ThrowInvalidArgument("CoverageMap::Raise: certainty " + FormatNumber(certainty) + " for cell " +
                         std::to_string(cell) + " is not valid; expected a value in [0, 1]");
  }
  const bool raised =
      impl_->Raise(cell, certainty, params_.covered_threshold, totals_);
  if (raised) impl_->RefreshBucketMax(impl_->bucket_of_cell[cell]);
  return raised;
}

void CoverageMap::MergeFrom(const CoverageMap& other) {
  if (&other == this) return;
  const Impl& theirs = *other.impl_;
  if (theirs.keys.size() != impl_->keys.size() ||
      other.params_.resolution_m != params_.resolution_m || theirs.keys != impl_->keys) {
    ThrowInvalidArgument("CoverageMap::MergeFrom: the other map has " +
                         std::to_string(theirs.keys.size()) + " cells at resolution_m = " +
                         FormatNumber(other.params_.resolution_m) + ", this one " +
                         std::to_string(impl_->keys.size()) + " at " + FormatNumber(params_.resolution_m) +
                         "; expected maps built for the same surface and params");
  }
  for (std::size_t i = 0; i < theirs.certainty.size(); ++i) {
    impl_->Raise(i, theirs.certainty[i], params_.covered_threshold, totals_);
  }
  impl_->RefreshAllBucketMax();
}

std::size_t CoverageMap::cell_count() const { return impl_->cells.size(); }

const CoverageCell& CoverageMap::cell(std::size_t i) const {
  SWARMTWIN_DEMAND(i < impl_->cells.size());
  return impl_->cells[i];
}

double CoverageMap::certainty(std::size_t i) const {
  SWARMTWIN_DEMAND(i < impl_->certainty.size());
  return impl_->certainty[i];
}

std::optional<double> CoverageMap::CertaintyAt(const Eigen::Vector3d& p_W) const {
  const std::optional<std::size_t> i = impl_->IndexOf(p_W);
  if (!i) return std::nullopt;
  return impl_->certainty[*i];
}

std::optional<std::size_t> CoverageMap::CellAtUv(const Uv& uv_S) const {
  if (!surface_->Contains(uv_S)) return std::nullopt;
  return impl_->IndexOf(surface_->PointAt(uv_S));
}

std::optional<double> CoverageMap::CertaintyAtUv(const Uv& uv_S) const {
  const std::optional<std::size_t> i = CellAtUv(uv_S);
  if (!i) return std::nullopt;
  return impl_->certainty[*i];
}

double CoverageMap::covered_fraction() const {
  const double area = impl_->area_m2;
  return area > 0.0 ? std::min(1.0, totals_.covered_area_m2 / area) : 0.0;
}

double CoverageMap::mean_certainty() const {
  const double area = impl_->area_m2;
  return area > 0.0 ? std::min(1.0, totals_.certainty_area_m2 / area) : 0.0;
}

double CoverageMap::area_m2() const { return impl_->area_m2; }

}  // namespace swarmtwin
