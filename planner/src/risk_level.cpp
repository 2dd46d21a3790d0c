#include "ezlift/planner/risk_level.h"

#include <algorithm>
#include <cmath>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/normal_distribution.h"
#include "ezlift/geometry/scaled_range.h"
#include "ezlift/planner/problem_setup.h"

namespace ezlift::planner {

std::vector<double> planningScales(const geometry::Scenario& scenario, const RiskLevel& level,
                                   const std::string& source, const std::string& scale_field,
                                   const std::string& risk_field) {
  if (!std::isfinite(level.range_scale) || !(level.range_scale > 0.0) || level.range_scale > 1e6) {
    throw InputError(source, scale_field, "must be a finite number in (0, 1e6]");
  }
  std::vector<double> scales(scenario.zones.size(), level.range_scale);
  if (!level.max_risk) return scales;
  const double eps = *level.max_risk;
  if (!(eps > 0.0 && eps < 1.0)) throw InputError(source, risk_field, "must be in (0, 1)");
  int uncertain = 0;
  for (const auto& z : scenario.zones) uncertain += z.rangeSigma() > 0.0 ? 1 : 0;
  if (uncertain == 0) {
    throw InputError(source, risk_field, "needs a zone with range_sigma > 0 (every zone's range is certain)");
  }
  // Per-zone tail q with (1 − q)^k = 1 − eps, computed without cancellation for tiny eps.
  const double q = -std::expm1(std::log1p(-eps) / uncertain);
  const double z = geometry::standardNormalUpperQuantile(q);
  for (std::size_t i = 0; i < scales.size(); ++i) {
    const double sigma = scenario.zones[i].rangeSigma();
    if (sigma > 0.0) scales[i] *= std::max(1.0, 1.0 + sigma * z) * (1.0 + kMaxRiskScaleInflation);
  }
  return scales;
}

PlanningScenario planningScenario(const geometry::Scenario& nominal, const RiskLevel& level,
                                  const std::string& scenario_name, const std::string& range_scale_field,
                                  const std::string& max_risk_field) {
  const std::vector<double> scales = planningScales(nominal, level, "<argument>", range_scale_field, max_risk_field);
  PlanningScenario out;
  out.scaled = std::any_of(scales.begin(), scales.end(), [](double x) { return x != 1.0; });
  out.scenario = out.scaled ? geometry::scaleZoneRanges(nominal, scales) : nominal;
  if (out.scaled) {
    requireFreeEndpoints(out.scenario,
                         scenario_name + " (zones scaled for " + range_scale_field + "/" + max_risk_field + ")");
  }
  return out;
}

}  // namespace ezlift::planner
