#include "ezlift/geometry/path_risk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ezlift/geometry/normal_distribution.h"
#include "ezlift/geometry/scaled_range.h"

namespace ezlift::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Interior points per piece evaluated for the initial upper bound.
constexpr int kProbePointsPerPiece = 8;
/// Bisection steps are capped (each halves the search interval, in log scale while it is wide).
constexpr int kMaxBisectionSteps = 200;

/// d/ρ at a state (+∞ where ρ = 0 and d > 0; 0 at the centre).
double ratioAt(const EngagementZone& zone, const LiftedState& state) {
  const double d = zone.distance(state);
  if (d == 0.0) return 0.0;
  const double rho = zone.threatRange(state);
  return rho > 0.0 ? d / rho : kInf;
}

struct PieceNearZone {
  const MotionPiece* piece;
  double min_distance;  ///< LU, exact
};

/// Where the certified check reported a hit.
struct Hit {
  const MotionPiece* piece = nullptr;
  double arc_length = 0.0;
  double ratio = kInf;  ///< the exact d/ρ there
};

/// The certified check of the pieces against the zone scaled by s: true when free, otherwise
/// false with the first reported hit in *hit.
bool freeAtScale(const std::vector<PieceNearZone>& near, const EngagementZone& zone, double s,
                 const AnalyticCheckOptions& check, Hit* hit) {
  const EngagementZone scaled = scaledZone(zone, s);
  const double reach = scaled.maxRange() + check.tolerance;
  for (const PieceNearZone& p : near) {
    if (p.min_distance > reach) continue;  // outside the scaled zone's disc: free
    const double a = firstThreatArcLength(*p.piece, scaled, check);
    if (a >= 0.0) {
      hit->piece = p.piece;
      hit->arc_length = std::min(a, p.piece->length);
      hit->ratio = ratioAt(zone, p.piece->stateAt(hit->arc_length));
      return false;
    }
  }
  return true;
}

/// Golden-section search for a local minimum of d/ρ on [a, b] of `piece`: every evaluation is a
/// point of the path, so the result is an upper bound on the margin whatever the function's shape.
double localMinimum(const MotionPiece& piece, const EngagementZone& zone, double a, double b) {
  constexpr double kGolden = 0.3819660112501051;
  auto f = [&](double t) { return ratioAt(zone, piece.stateAt(t)); };
  double best = std::min(f(a), f(b));
  double x1 = a + kGolden * (b - a), x2 = b - kGolden * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 60 && b - a > 1e-15 * (1.0 + piece.length); ++i) {
    if (f1 < f2) {
      b = x2; x2 = x1; f2 = f1; x1 = a + kGolden * (b - a); f1 = f(x1);
    } else {
      a = x1; x1 = x2; f1 = f2; x2 = b - kGolden * (b - a); f2 = f(x2);
    }
  }
  return std::min({best, f1, f2});
}

/// Upper bound from a coarse sampling of the pieces, refined around the best sample. `near` is
/// sorted by distance to the centre: a piece at distance δ has d/ρ ≥ δ/ρ_max there, so the scan
/// stops at the first piece that cannot beat the bound found so far. Only the best sample is
/// refined (a golden-section search per scanned piece cost ~3 ms per zone on a 33 LU path, 11 s
/// of `ezlift plan` at 4000 zones); a minimum the sampling missed is found by zoneMargin's check,
/// which refines around the hit it reports.
double sampledUpperBound(const std::vector<PieceNearZone>& near, const EngagementZone& zone) {
  const double rho_max = zone.maxRange();
  double upper = kInf;
  const MotionPiece* best_piece = nullptr;
  int best_k = 0;
  for (const PieceNearZone& n : near) {
    if (n.min_distance / rho_max >= upper) break;
    const MotionPiece& p = *n.piece;
    for (int k = 0; k <= kProbePointsPerPiece; ++k) {
      const double v = ratioAt(zone, p.stateAt(p.length * k / kProbePointsPerPiece));
      if (v < upper) {
        upper = v;
        best_piece = &p;
        best_k = k;
      }
    }
  }
  if (best_piece != nullptr && std::isfinite(upper) && best_piece->length > 0.0) {
    const double w = best_piece->length / kProbePointsPerPiece;
    upper = std::min(upper, localMinimum(*best_piece, zone, std::max(0.0, best_k * w - w),
                                         std::min(best_piece->length, best_k * w + w)));
  }
  return upper;
}

}  // namespace

MarginBracket zoneMargin(const std::vector<MotionPiece>& pieces, const EngagementZone& zone,
                         const MarginOptions& options, double probe_scale) {
  if (!(options.relative_tolerance > 0.0 && options.relative_tolerance < 1.0)) {
    throw std::invalid_argument("zoneMargin: relative_tolerance must be in (0, 1)");
  }
  MarginBracket b{kInf, kInf};
  const double rho_max = zone.maxRange();
  if (pieces.empty() || !(rho_max > 0.0)) return b;

  std::vector<PieceNearZone> near;
  near.reserve(pieces.size());
  double closest = kInf;
  for (const MotionPiece& p : pieces) {
    const double d = minDistanceToPoint(p, zone.center());
    near.push_back({&p, d});
    closest = std::min(closest, d);
  }
  if (closest == 0.0) return {0.0, 0.0};  // through the centre
  std::sort(near.begin(), near.end(),
            [](const PieceNearZone& a, const PieceNearZone& c) { return a.min_distance < c.min_distance; });
  b.upper = sampledUpperBound(near, zone);

  // d ≥ closest and ρ ≤ ρ_max everywhere: m_i ≥ closest/ρ_max.
  double lower = closest / rho_max;
  double search_upper = b.upper;  // the check has reported a hit at this scale (or b.upper)
  Hit hit;
  auto test = [&](double s) {
    if (freeAtScale(near, zone, s, options.check, &hit)) {
      lower = std::max(lower, s);
      return true;
    }
    search_upper = std::min(search_upper, s);
    b.upper = std::min(b.upper, hit.ratio);
    return false;
  };
  auto converged = [&] { return search_upper - lower <= options.relative_tolerance * lower; };
  if (std::isfinite(probe_scale) && probe_scale > lower && probe_scale < search_upper) test(probe_scale);
  // Unbounded above (ρ = 0 at every sampled point): grow the scale until a hit or the cap.
  while (!std::isfinite(search_upper)) {
    if (lower > kMaxReportedMargin) return {kInf, b.upper};
    test(std::max(2.0 * lower, std::numeric_limits<double>::min()));
  }
  // The check costs O(1/√gap) evaluations at a scale a relative gap below the margin, so it is
  // asked once just below the best known point (usually the minimum), not along a bisection.
  for (int attempt = 0; attempt < 8 && std::isfinite(b.upper) && !converged(); ++attempt) {
    const double s = b.upper * (1.0 - 0.5 * options.relative_tolerance);
    if (!(s > lower)) break;
    if (test(s)) break;
    if (!(hit.ratio < s)) break;  // a hit within the check's tolerance: bisect instead
    // A point below the best known one: refine around it and certify again.
    const double w = hit.piece->length / kProbePointsPerPiece;
    b.upper = std::min(b.upper, localMinimum(*hit.piece, zone, std::max(0.0, hit.arc_length - w),
                                             std::min(hit.piece->length, hit.arc_length + w)));
    search_upper = b.upper;
  }
  for (int step = 0; step < kMaxBisectionSteps && !converged(); ++step) {
    const double s = (search_upper > 2.0 * lower) ? std::sqrt(lower * search_upper)
                                                  : 0.5 * (lower + search_upper);
    if (!(s > lower && s < search_upper)) break;  // no double left in between
    test(s);
  }
  b.lower = lower > kMaxReportedMargin ? kInf : lower;
  return b;
}

PathRisk computePathRisk(const Scenario& scenario, const std::vector<MotionPiece>& pieces,
                         const MarginOptions& options) {
  const std::size_t n = scenario.zones.size();
  if (!options.probe_scales.empty() && options.probe_scales.size() != n) {
    throw std::invalid_argument("computePathRisk: probe_scales needs one scale per zone");
  }
  PathRisk risk;
  risk.margin = kInf;
  risk.zone_margins.resize(n);
  risk.zone_margin_upper.resize(n);
  std::vector<double> sigmas(n);
  bool uncertain = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double probe = options.probe_scales.empty() ? 1.0 : options.probe_scales[i];
    const MarginBracket b = zoneMargin(pieces, scenario.zones[i], options, probe);
    risk.zone_margins[i] = b.lower;
    risk.zone_margin_upper[i] = b.upper;
    risk.margin = std::min(risk.margin, b.lower);
    sigmas[i] = scenario.zones[i].rangeSigma();
    uncertain = uncertain || sigmas[i] > 0.0;
  }
  if (uncertain) risk.engagement_probability = engagementProbability(risk.zone_margins, sigmas);
  return risk;
}

PathRisk computePathRisk(const Scenario& scenario, const ControlPath& path,
                         const MarginOptions& options) {
  return computePathRisk(scenario, path.pieces(), options);
}

double engagementProbability(const std::vector<double>& zone_margins,
                             const std::vector<double>& range_sigmas) {
  if (zone_margins.size() != range_sigmas.size()) {
    throw std::invalid_argument("engagementProbability: one sigma per margin is needed");
  }
  double log_safe = 0.0;  // log Π Φ((m_i − 1)/σ_i)
  for (std::size_t i = 0; i < zone_margins.size(); ++i) {
    if (!(range_sigmas[i] > 0.0) || zone_margins[i] == kInf) continue;
    log_safe += logStandardNormalCdf((zone_margins[i] - 1.0) / range_sigmas[i]);
  }
  return -std::expm1(log_safe);
}

double localMargin(const Scenario& scenario, const LiftedState& state, int* nearest_zone) {
  double best = kInf;
  int best_i = -1;
  for (std::size_t i = 0; i < scenario.zones.size(); ++i) {
    const double r = ratioAt(scenario.zones[i], state);
    if (r < best) {
      best = r;
      best_i = static_cast<int>(i);
    }
  }
  if (nearest_zone != nullptr) *nearest_zone = best_i;
  return best;
}

}  // namespace ezlift::geometry
