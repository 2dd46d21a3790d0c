#pragma once
/// \file risk_level.h
/// A level of caution to plan at: every zone range scaled by a factor, or a bound on the
/// engagement probability (path_risk.h), turned into the per-zone range scales planning uses.

#include <optional>
#include <string>
#include <vector>

#include "ezlift/geometry/scenario.h"

namespace ezlift::planner {

/// Relative inflation of the planning scales of a max_risk level: the certified margins of a
/// path planned free of the inflated zones are proven ≥ the scales the bound needs (probe_scales
/// in path_risk.h), so P ≤ max_risk holds for the exact P reported, not only up to tolerances.
inline constexpr double kMaxRiskScaleInflation = 1e-6;

/// What to plan against. Default: the nominal zones.
struct RiskLevel {
  /// Every zone's range scaled by this factor (finite, > 0). 1.2 plans with 20 % more caution.
  double range_scale = 1.0;
  /// Plan for an engagement probability P ≤ max_risk, in (0, 1); needs some zone with
  /// rangeSigma() > 0. Scheme (docs/risk.md): with k uncertain zones, each is scaled to
  /// 1 + σ_i·z with Φ(z) = (1 − max_risk)^(1/k), so Π Φ((m_i − 1)/σ_i) ≥ 1 − max_risk for any
  /// path outside every scaled zone (at least 1: the nominal zones stay hard). Combined with
  /// range_scale by multiplication.
  std::optional<double> max_risk;
};

/// Per-zone range scales for `level` (one per zone of `scenario`). Throws ezlift::InputError
/// naming `range_scale_field` / `max_risk_field` (e.g. the CLI's "--range-scale") for a scale
/// that is not finite and > 0, a max_risk outside (0, 1), or a max_risk with no uncertain zone.
std::vector<double> planningScales(const geometry::Scenario& scenario, const RiskLevel& level,
                                   const std::string& source_name = "<argument>",
                                   const std::string& range_scale_field = "range_scale",
                                   const std::string& max_risk_field = "max_risk");

/// The scenario planned against at `level`: `nominal` with its zones' ranges scaled by
/// planningScales (geometry::scaleZoneRanges); `scaled` is false, and the scenario `nominal`
/// itself, when every scale is 1.
struct PlanningScenario {
  geometry::Scenario scenario;  ///< what the planner checks against
  bool scaled = false;          ///< some zone's range is scaled (scale ≠ 1)
};

/// PlanningScenario of `nominal` at `level`. Throws ezlift::InputError as planningScales does
/// (file "<argument>", the two field names given), and, when the scaled zones cover the start or
/// the goal, as requireFreeEndpoints with the file
/// "<scenario_name> (zones scaled for <range_scale_field>/<max_risk_field>)". The nominal
/// endpoints are the caller's to check. Thread-safe.
PlanningScenario planningScenario(const geometry::Scenario& nominal, const RiskLevel& level,
                                  const std::string& scenario_name = "<scenario>",
                                  const std::string& range_scale_field = "range_scale",
                                  const std::string& max_risk_field = "max_risk");

}  // namespace ezlift::planner
