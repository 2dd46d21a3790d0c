#include "ezlift/geometry/scenario_generator.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "ezlift/geometry/cardioid_range.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario_io.h"

namespace ezlift::geometry {
namespace {

// Bit-for-bit reproducibility needs IEEE doubles rounded to double after every operation.
static_assert(std::numeric_limits<double>::is_iec559, "IEEE-754 doubles required");
static_assert(FLT_EVAL_METHOD == 0,
              "scenario_generator.cpp needs double arithmetic evaluated in double precision "
              "(no x87 extended precision) for reproducible scenarios");

const char* const kSource = "<argument>";

[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw InputError(kSource, field, reason);
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", 2014),
/// the exact constants of the reference implementation.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, 1): the top 53 bits times 2^-53 (exact).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

/// Natural logarithm of s in (0, 1], reproducible everywhere: frexp (exact), then
/// log m = 2 atanh(f), f = (m − 1)/(m + 1), |f| <= 0.1716, by its Taylor series to f^23
/// (truncation < 1e-18 relative), evaluated by Horner with explicit fma. Accurate to a few ulp.
double reproducibleLog(double s) {
  int e = 0;
  double m = std::frexp(s, &e);  // s = m · 2^e, m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;  // exact
    --e;
  }
  const double f = (m - 1.0) / (m + 1.0);  // m − 1 is exact (Sterbenz)
  const double f2 = f * f;
  double p = 1.0 / 23.0;
  p = std::fma(p, f2, 1.0 / 21.0);
  p = std::fma(p, f2, 1.0 / 19.0);
  p = std::fma(p, f2, 1.0 / 17.0);
  p = std::fma(p, f2, 1.0 / 15.0);
  p = std::fma(p, f2, 1.0 / 13.0);
  p = std::fma(p, f2, 1.0 / 11.0);
  p = std::fma(p, f2, 1.0 / 9.0);
  p = std::fma(p, f2, 1.0 / 7.0);
  p = std::fma(p, f2, 1.0 / 5.0);
  p = std::fma(p, f2, 1.0 / 3.0);
  p = std::fma(p, f2, 1.0);
  const double log_m = (2.0 * f) * p;
  constexpr double kLn2 = 0.69314718055994530942;
  return std::fma(static_cast<double>(e), kLn2, log_m);
}

/// Two independent standard normal variates: Marsaglia's polar form of Box–Muller.
std::pair<double, double> gaussianPair(SplitMix64& rng) {
  for (;;) {  // accepts with probability π/4 per pair
    const double u = std::fma(2.0, rng.uniform(), -1.0);  // exact, in [-1, 1)
    const double v = std::fma(2.0, rng.uniform(), -1.0);
    const double s = std::fma(u, u, v * v);
    if (s >= 1.0 || s == 0.0) continue;
    const double factor = std::sqrt((-2.0 * reproducibleLog(s)) / s);
    return {u * factor, v * factor};
  }
}

void validateOptions(const GeneratorOptions& o) {
  if (o.zones < 0) fail("zones", "must be >= 0, got " + std::to_string(o.zones));
  if (static_cast<std::size_t>(o.zones) > kMaxScenarioZones) {
    fail("zones", "too many zones: " + std::to_string(o.zones) + " (limit " +
                      std::to_string(kMaxScenarioZones) + ")");
  }
  if (o.range) {
    const double m = o.range->maxRange();
    if (!std::isfinite(m) || !(m > 0.0)) fail("range", "the model's maxRange must be finite and > 0, got " + num(m));
  } else if (!std::isfinite(o.r_max) || !(o.r_max > 0.0)) {
    fail("r_max", "must be finite and > 0, got " + num(o.r_max));
  }
  if (!std::isfinite(o.r_min) || o.r_min < 0.0) {
    fail("r_min", "must be finite and >= 0, got " + num(o.r_min));
  }
  if (!o.range && o.r_min > o.r_max) {
    fail("r_min", "must not exceed r_max, got r_min = " + num(o.r_min) + " > r_max = " +
                      num(o.r_max));
  }
  if (!std::isfinite(o.gaussian_sigma) || o.gaussian_sigma < 0.0) {
    fail("gaussian_sigma", "must be finite and >= 0, got " + num(o.gaussian_sigma));
  }
}

}  // namespace

Scenario generateScenario(const GeneratorOptions& o) {
  validateOptions(o);
  Scenario s;
  s.domain = o.domain;
  s.vehicle = o.vehicle;
  s.start = o.start;
  s.goal = o.goal;
  validateScenario(s, kSource);  // domain, vehicle, start, goal (field names = option names)

  const Domain& d = s.domain;
  const double width = d.width();
  const double height = d.height();
  const Eigen::Vector2d mid = d.center();
  const double sigma = o.gaussian_sigma * width;
  if (!std::isfinite(sigma)) fail("gaussian_sigma", "gaussian_sigma * domain width overflows");
  const int n_uniform = o.zones - o.zones / 2;  // ceil(N/2); floor(N/2) Gaussian
  const std::shared_ptr<const RangeModel> range =
      o.range ? o.range : std::make_shared<const CardioidRange>(o.r_max, o.r_min);
  const LiftedState goal_state = s.goal.state();

  auto threatens = [&](const EngagementZone& z) {
    if (z.contains(s.start)) return true;
    if (s.goal.heading) return z.contains(goal_state);
    return z.distance(goal_state) <= z.maxRange();  // free heading: any arrival heading
  };

  SplitMix64 rng(o.seed);
  s.zones.reserve(static_cast<std::size_t>(o.zones));
  for (int i = 0; i < o.zones; ++i) {
    const bool gaussian = i >= n_uniform;
    int outside = 0;
    int threatened = 0;
    bool placed = false;
    for (int attempt = 0; attempt < kMaxPlacementAttempts && !placed; ++attempt) {
      Eigen::Vector2d c;
      if (gaussian) {
        const auto [zx, zy] = gaussianPair(rng);
        c = Eigen::Vector2d(std::fma(sigma, zx, mid.x()), std::fma(sigma, zy, mid.y()));
      } else {
        const double ux = rng.uniform();
        const double uy = rng.uniform();
        c = Eigen::Vector2d(std::fma(ux, width, d.x_min), std::fma(uy, height, d.y_min));
      }
      if (!d.contains(c)) {  // Gaussian tail, or rounding at the upper bound: redraw
        ++outside;
        continue;
      }
      EngagementZone zone(c, range);
      if (o.reject_start_goal_inside && threatens(zone)) {
        ++threatened;
        continue;
      }
      s.zones.push_back(std::move(zone));
      placed = true;
    }
    if (!placed) {
      const std::string which = "could not place zone " + std::to_string(i) +
                                (gaussian ? " (Gaussian)" : " (uniform)") + " after " +
                                std::to_string(kMaxPlacementAttempts) + " attempts: ";
      if (outside > threatened) {
        fail("gaussian_sigma", which + "the Gaussian draws keep falling outside the domain; "
                                       "reduce gaussian_sigma");
      }
      fail(o.range ? "range" : "r_max", which + "every placement threatens the start or the goal; reduce " +
                                               (o.range ? std::string("the zone range") : std::string("r_max")) +
                                               " or disable reject_start_goal_inside");
    }
  }
  validateScenario(s, kSource);
  return s;
}

}  // namespace ezlift::geometry
