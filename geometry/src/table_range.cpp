#include "ezlift/geometry/table_range.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ezlift/geometry/angle.h"

namespace ezlift::geometry {

TableRange::TableRange(std::vector<double> ranges) : ranges_(std::move(ranges)) {
  const std::size_t k = ranges_.size();
  if (k < 2 || k > kMaxTableRangeSamples) {
    throw std::invalid_argument("TableRange: need 2 to " + std::to_string(kMaxTableRangeSamples) + " samples");
  }
  for (const double v : ranges_) {
    if (!std::isfinite(v) || !(v >= 0.0)) throw std::invalid_argument("TableRange: samples must be finite and >= 0");
  }
  min_ = *std::min_element(ranges_.begin(), ranges_.end());
  max_ = *std::max_element(ranges_.begin(), ranges_.end());
  if (!(max_ > 0.0)) throw std::invalid_argument("TableRange: all samples are 0");
  step_ = kPi / static_cast<double>(k - 1);
  // Segment slopes s_i = (ρ_{i+1} − ρ_i)/h; the Lipschitz constant of the mirrored table is max |s_i|.
  std::vector<double> s(k - 1);
  slope_ = 0.0;
  for (std::size_t i = 0; i + 1 < k; ++i) {
    s[i] = (ranges_[i + 1] - ranges_[i]) / step_;
    slope_ = std::max(slope_, std::abs(s[i]));
  }
  slope_ *= 1.0 + 1e-12;  // h is rounded: keep the bound an upper bound
  if (!std::isfinite(slope_)) throw std::invalid_argument("TableRange: slopes overflow a double");
  // Kinks at α = m·h, m = 0 … 2(K − 1) − 1 (m ≥ K − 1 is −α on the mirrored half). Jump of ρ' at:
  // α = 0: s_0 − (−s_0); interior k: s_k − s_{k−1}; α = π: −s_{K−2} − s_{K−2}.
  const std::size_t kinks = 2 * (k - 1);
  std::vector<double> jump(kinks);
  for (std::size_t m = 0; m < kinks; ++m) {
    const std::size_t i = m <= k - 1 ? m : kinks - m;  // table index of the kink
    if (i == 0) {
      jump[m] = 2.0 * std::abs(s[0]);
    } else if (i == k - 1) {
      jump[m] = 2.0 * std::abs(s[k - 2]);
    } else {
      jump[m] = std::abs(s[i] - s[i - 1]);
    }
  }
  jump_prefix_.assign(2 * kinks + 1, 0.0);
  for (std::size_t m = 0; m < 2 * kinks; ++m) jump_prefix_[m + 1] = jump_prefix_[m] + jump[m % kinks];
}

double TableRange::rangeOnHalf(double alpha) const {
  const double x = alpha / step_;
  const std::size_t last = ranges_.size() - 1;
  if (!(x > 0.0)) return ranges_[0];
  if (!(x < static_cast<double>(last))) return ranges_[last];
  const std::size_t i = static_cast<std::size_t>(x);
  const double t = x - static_cast<double>(i);
  return ranges_[i] + t * (ranges_[i + 1] - ranges_[i]);
}

double TableRange::range(double relative_angle_rad) const {
  return rangeOnHalf(std::abs(wrapToPi(relative_angle_rad)));
}

double TableRange::rangeAt(double cos_alpha, double sin_alpha) const {
  return rangeOnHalf(std::atan2(std::abs(sin_alpha), cos_alpha));
}

double TableRange::rangeDerivative(double relative_angle_rad) const {
  const double w = wrapToPi(relative_angle_rad);
  const double x = std::abs(w) / step_;
  const std::size_t last = ranges_.size() - 1;
  std::size_t i = static_cast<std::size_t>(std::max(0.0, std::floor(x)));
  // On the mirrored half (w < 0) moving right decreases |α|: the segment to the right is i − 1.
  if (w < 0.0 && static_cast<double>(i) == x && i > 0) --i;
  i = std::min(i, last - 1);
  const double slope = (ranges_[i + 1] - ranges_[i]) / step_;
  return w < 0.0 ? -slope : slope;
}

double TableRange::curvatureBound() const { return std::numeric_limits<double>::infinity(); }

double TableRange::interpolationErrorBound(double step_rad) const {
  if (!(step_rad >= 0.0)) return std::numeric_limits<double>::infinity();
  const std::size_t kinks = jump_prefix_.size() / 2;
  const double lipschitz = 0.5 * slope_ * step_rad;
  // Nodes on every kink (h a whole multiple of the step): ρ is linear between consecutive nodes
  // and interpolates exactly; only the rounding of the node angles (≤ 8 ulp of 2π) remains.
  const double ratio = step_ / step_rad;
  const double whole = std::round(ratio);
  if (whole >= 1.0 && std::abs(ratio - whole) <= 1e-9 * ratio) return slope_ * 16.0 * 0x1p-52 * kTwoPi;
  // Otherwise: interpolating ρ linearly between two points step_rad apart errs by at most
  // (step/4) times the total slope jump inside the window (the interval's Green's function is at
  // most step/4), and by at most slope·step/2 (Lipschitz). A closed window of width step holds
  // at most floor(step/h) + 1 consecutive kinks.
  const double per = step_rad / step_;
  if (!(per < static_cast<double>(kinks))) return std::min(lipschitz, 0.25 * step_rad * jump_prefix_[kinks]);
  const std::size_t w = std::min(kinks, static_cast<std::size_t>(std::floor(per + 1e-9)) + 1);
  double worst = 0.0;
  for (std::size_t m = 0; m < kinks; ++m) worst = std::max(worst, jump_prefix_[m + w] - jump_prefix_[m]);
  return std::min(lipschitz, 0.25 * step_rad * worst * (1.0 + 1e-12));
}

}  // namespace ezlift::geometry
