#include "services/coverage/coverage_map_impl.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace swarmtwin {
using namespace coverage_internal;

namespace {

// Largest raster Unrolled() builds (about 400 MB of floats): beyond it pixel_m is surely a typo.
constexpr std::size_t kMaxRasterPixels = 100'000'000;

}  // namespace

template <typename Fn>
void CoverageMap::Impl::ForEachCellIn(const RectUv& region, Fn&& fn) const {
  const double u_length = surface->u_length_m();
  double intervals[2][2];
  int interval_count = 1;
  if (!surface->wraps_u()) {
    intervals[0][0] = region.u_min_m;
    intervals[0][1] = region.u_max_m;
  } else if (region.u_max_m - region.u_min_m >= u_length) {
    intervals[0][0] = 0.0;
    intervals[0][1] = u_length;
  } else {
    const double a = surface->Normalize(Uv(region.u_min_m, 0.0)).x();
    const double b = a + (region.u_max_m - region.u_min_m);
    intervals[0][0] = a;
    intervals[0][1] = std::min(b, u_length);
    if (b > u_length) {
      intervals[1][0] = 0.0;
      intervals[1][1] = b - u_length;
      interval_count = 2;
    }
  }
  const int bv_begin = BucketV(region.v_min_m);
  const int bv_end = BucketV(region.v_max_m);
  for (int k = 0; k < interval_count; ++k) {
    const double u_lo = intervals[k][0];
    const double u_hi = intervals[k][1];
    if (u_hi < u_lo) continue;
    const int bu_begin = BucketU(u_lo);
    const int bu_end = BucketU(u_hi);
    for (int bv = bv_begin; bv <= bv_end; ++bv) {
      for (int bu = bu_begin; bu <= bu_end; ++bu) {
        const std::size_t b = static_cast<std::size_t>(bv) * buckets_u + bu;
        for (std::uint32_t slot = bucket_begin[b]; slot < bucket_begin[b + 1]; ++slot) {
          const double u = bucket_cell_u[slot];
          const double v = bucket_cell_v[slot];
          if (u >= u_lo && u <= u_hi && v >= region.v_min_m && v <= region.v_max_m) {
            fn(bucket_cell[slot]);
          }
        }
      }
    }
  }
}

RegionCoverage CoverageMap::Impl::Coverage(const RectUv& region, double threshold) const {
  RegionCoverage result;
  result.region = region;
  double covered_m2 = 0.0;
  double certainty_m2 = 0.0;
  ForEachCellIn(region, [&](std::uint32_t i) {
    const double area = cells[i].area_m2;
    ++result.cells;
    result.area_m2 += area;
    certainty_m2 += certainty[i] * area;
    if (certainty[i] >= threshold) covered_m2 += area;
  });
  if (result.area_m2 > 0.0) {
    result.covered_fraction = std::min(1.0, covered_m2 / result.area_m2);
    result.mean_certainty = std::min(1.0, certainty_m2 / result.area_m2);
  }
  return result;
}

RegionCoverage CoverageMap::CoverageOf(const RectUv& region) const {
  const bool finite = std::isfinite(region.u_min_m) && std::isfinite(region.u_max_m) &&
                      std::isfinite(region.v_min_m) && std::isfinite(region.v_max_m);
  if (!finite || region.u_min_m > region.u_max_m || region.v_min_m > region.v_max_m) {
    ThrowInvalidArgument("CoverageMap::CoverageOf: region [" + FormatNumber(region.u_min_m) + ", " +
                 FormatNumber(region.u_max_m) + "] x [" + FormatNumber(region.v_min_m) + ", " +
                 FormatNumber(region.v_max_m) + "] is not valid; expected finite bounds with min <= max");
  }
  return impl_->Coverage(region, params_.covered_threshold);
}

std::vector<RegionCoverage> CoverageMap::LeastCovered(double window_m, double stride_m,
                                                      std::size_t k) const {
  if (!std::isfinite(window_m) || window_m <= 0.0 || !std::isfinite(stride_m) ||
      stride_m <= 0.0) {
    ThrowInvalidArgument("CoverageMap::LeastCovered: window_m = " + FormatNumber(window_m) + ", stride_m = " +
                 FormatNumber(stride_m) + " are not valid; expected finite values > 0");
  }
  constexpr double kEdge = 1e-9;
  // Counted before the origins are listed: a tiny stride would otherwise grow them without bound.
  constexpr double kMaxWindows = 1e7;
  const double per_u = surface_->u_length_m() / stride_m + 2.0;
  const double per_v = surface_->v_length_m() / stride_m + 2.0;
  if (per_u * per_v > kMaxWindows) {
    ThrowInvalidArgument("CoverageMap::LeastCovered: stride_m = " + FormatNumber(stride_m) +
                 " gives more than 1e7 windows; expected a larger stride");
  }
  // Window origins along one axis; `wraps`: windows may run across the seam.
  auto origins = [&](double length, bool wraps, double& width) {
    std::vector<double> result;
    width = std::min(window_m, length);
    if (window_m >= length) {
      result.push_back(0.0);
      return result;
    }
    for (double o = 0.0;; o += stride_m) {
      if (wraps ? o >= length - kEdge : o + window_m > length + kEdge) break;
      result.push_back(o);
    }
    if (!wraps && result.back() + window_m < length - kEdge) result.push_back(length - window_m);
    return result;
  };
  double width_u = 0.0;
  double width_v = 0.0;
  const std::vector<double> us = origins(surface_->u_length_m(), surface_->wraps_u(), width_u);
  const std::vector<double> vs = origins(surface_->v_length_m(), false, width_v);
  if (us.size() * vs.size() > 10'000'000) {
    ThrowInvalidArgument("CoverageMap::LeastCovered: stride_m = " + FormatNumber(stride_m) +
                 " gives more than 1e7 windows; expected a larger stride");
  }
  std::vector<RegionCoverage> windows;
  windows.reserve(us.size() * vs.size());
  for (const double v0 : vs) {
    for (const double u0 : us) {
      RegionCoverage w =
          impl_->Coverage(RectUv{u0, u0 + width_u, v0, v0 + width_v}, params_.covered_threshold);
      if (w.cells > 0) windows.push_back(w);
    }
  }
  auto lower = [](const RegionCoverage& a, const RegionCoverage& b) {
    if (a.covered_fraction != b.covered_fraction) return a.covered_fraction < b.covered_fraction;
    if (a.mean_certainty != b.mean_certainty) return a.mean_certainty < b.mean_certainty;
    if (a.region.u_min_m != b.region.u_min_m) return a.region.u_min_m < b.region.u_min_m;
    return a.region.v_min_m < b.region.v_min_m;
  };
  const std::size_t keep = std::min(k, windows.size());
  std::partial_sort(windows.begin(), windows.begin() + static_cast<std::ptrdiff_t>(keep),
                    windows.end(), lower);
  windows.resize(keep);
  return windows;
}

CoverageMap::Raster CoverageMap::Unrolled(double pixel_m) const {
  if (!std::isfinite(pixel_m) || pixel_m <= 0.0) {
    ThrowInvalidArgument("CoverageMap::Unrolled: pixel_m = " + FormatNumber(pixel_m) +
                 " is not valid; expected a finite value > 0");
  }
  const double nu_real = std::ceil(surface_->u_length_m() / pixel_m - 1e-9);
  const double nv_real = std::ceil(surface_->v_length_m() / pixel_m - 1e-9);
  if (nu_real * nv_real > static_cast<double>(kMaxRasterPixels)) {
    ThrowInvalidArgument("CoverageMap::Unrolled: pixel_m = " + FormatNumber(pixel_m) + " gives " +
                 FormatNumber(nu_real * nv_real) + " pixels; expected at most " +
                 std::to_string(kMaxRasterPixels));
  }
  Raster raster;
  raster.nu = std::max(1, static_cast<int>(nu_real));
  raster.nv = std::max(1, static_cast<int>(nv_real));
  raster.pixel_m = pixel_m;
  raster.values.assign(static_cast<std::size_t>(raster.nu) * raster.nv, -1.0F);
  for (int iv = 0; iv < raster.nv; ++iv) {
    for (int iu = 0; iu < raster.nu; ++iu) {
      const Uv centre((iu + 0.5) * pixel_m, (iv + 0.5) * pixel_m);
      if (!surface_->IsInspectable(centre)) continue;
      if (const std::optional<std::size_t> i = CellAtUv(centre)) {
        raster.values[static_cast<std::size_t>(iv) * raster.nu + iu] =
            static_cast<float>(impl_->certainty[*i]);
      }
    }
  }
  return raster;
}

}  // namespace swarmtwin
