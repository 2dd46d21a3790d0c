#pragma once
/// \file path_risk.h
/// Risk of a path as measured quantities: its margin to each zone and, for zones with uncertain
/// ranges, its engagement probability. Definitions (docs/risk.md):
/// - zone margin m_i = min over the path of d_i / ρ_i(α_i): the largest factor by which zone i's
///   range could be scaled (ρ → sρ) with the path still outside it (+∞ if ρ_i is 0 all along);
/// - path margin m = min_i m_i (+∞ with no zones); a valid path has m ≥ 1;
/// - engagement probability P = 1 − Π_{i: σ_i > 0} Φ((m_i − 1)/σ_i) when zone i's true range is
///   s_i·ρ_i with independent s_i ~ Normal(1, σ_i²) (σ_i = EngagementZone::rangeSigma()).
///
/// Certification: each m_i is bracketed with the certified piece check (analytic_piece_check.h)
/// on the zone scaled by s; the reported margin is the proven lower end, so it never
/// over-estimates m_i, and P, computed from the lower ends, never under-estimates the true
/// probability. How: docs/risk.md, "How m_i is computed (certified)".

#include <optional>
#include <vector>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/control_path.h"
#include "ezlift/geometry/engagement_zone.h"
#include "ezlift/geometry/motion_piece.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// Margins beyond this are reported as +∞ (the path is practically never threatened by the zone).
inline constexpr double kMaxReportedMargin = 1e12;

/// Tuning of the margin computation.
struct MarginOptions {
  /// Target relative width (U − L)/L of each zone margin's bracket. In (0, 1). The certified
  /// check costs O(1/√tolerance) evaluations per zone (docs/risk.md has the measured costs).
  double relative_tolerance = 1e-4;
  /// Scales tested first, one per zone (empty: 1 for every zone). A path the certified check
  /// finds free of zone i scaled by probe_scales[i] gets m_i ≥ probe_scales[i] exactly, which is
  /// how a path planned against scaled zones is proven to meet its scales (plan --max-risk).
  std::vector<double> probe_scales;
  /// The certified check's options (tolerance: clearance below which a piece counts as a hit).
  AnalyticCheckOptions check;
};

/// A certified bracket of one zone margin: lower ≤ m_i ≤ upper.
struct MarginBracket {
  double lower = 0.0;  ///< proven lower bound (the reported margin); +∞ beyond kMaxReportedMargin
  double upper = 0.0;  ///< an exact evaluation of d/ρ at a point of the path (+∞ if none found)
};

/// The risk block of a path.
struct PathRisk {
  double margin = 0.0;                ///< min over zones of zone_margins (+∞ with no zones)
  std::vector<double> zone_margins;   ///< m_i, certified lower bounds (+∞ allowed)
  std::vector<double> zone_margin_upper;  ///< the upper ends of the brackets
  /// P (an upper bound, from the lower margins) when some zone has rangeSigma() > 0.
  std::optional<double> engagement_probability;
};

/// Certified bracket of zone `zone`'s margin along `pieces` (each piece from its own start
/// state). Preconditions: finite pieces (as for firstThreatArcLength). Thread-safe.
MarginBracket zoneMargin(const std::vector<MotionPiece>& pieces, const EngagementZone& zone,
                         const MarginOptions& options = {}, double probe_scale = 1.0);

/// Margins of every zone of `scenario` along `pieces` and the engagement probability.
/// std::invalid_argument if options.probe_scales is non-empty and not one per zone.
PathRisk computePathRisk(const Scenario& scenario, const std::vector<MotionPiece>& pieces,
                         const MarginOptions& options = {});
/// The same for a control sequence (its pieces integrated from its start).
PathRisk computePathRisk(const Scenario& scenario, const ControlPath& path,
                         const MarginOptions& options = {});

/// P = 1 − Π_{σ_i > 0} Φ((m_i − 1)/σ_i), computed as −expm1(Σ log Φ) so tiny probabilities keep
/// their digits. Zones with σ_i = 0 are ignored. Precondition: sizes equal.
double engagementProbability(const std::vector<double>& zone_margins,
                             const std::vector<double>& range_sigmas);

/// The local margin at one state: min over zones of d_i/ρ_i(α_i) (+∞ with no zone threatening
/// at any scale), for colouring a path by how tight it is. `nearest_zone` gets the index of the
/// minimising zone (−1 if none).
double localMargin(const Scenario& scenario, const LiftedState& state, int* nearest_zone = nullptr);

}  // namespace ezlift::geometry
