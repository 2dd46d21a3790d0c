#include "ezlift/planner/planner_param_bounds.h"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <map>
#include <regex>
#include <sstream>

#include "ezlift/io/input_error.h"

namespace ezlift::planner {

namespace {

// Counts that size an allocation made before the planner next evaluates its termination
// condition (a batch of samples, FMT*'s sample set, sampling attempts per iteration) are capped
// where one batch takes well under a second and a few hundred MB on the 2-core build machine;
// the rest follow OMPL's suggested ranges or ezlift's planners' own limits.
const std::map<std::string, PlannerParamBound>& bounds() {
  static const std::map<std::string, PlannerParamBound> table = {
      // RRT* family (OMPL)
      // Lengths: OMPL replaces a range below machine epsilon by its own default (so 1e-320 was
      // "accepted" and not used), and a length near DBL_MAX overflows the Dubins solver.
      {"range", {1e-12, 1e300, false, false, "LU"}},
      {"goal_bias", {0.0, 1.0}},
      {"rewire_factor", {0.0, 10.0, true}},
      {"prune_threshold", {0.0, 1.0}},
      {"number_sampling_attempts", {1, 100000, false, true}},
      // SORRT*'s batch: OMPL 1.5.2 never frees it (tools/sanitizers/lsan.supp).
      {"ordering_batch_size", {1, 10000, false, true}},
      // BIT*, ABIT*, AIT* (OMPL)
      // AIT* with 10^5 took 2.4 s of a 0.5 s budget, 10^4: 0.6 s.
      {"samples_per_batch", {1, 10000, false, true}},
      {"prune_threshold_as_fractional_cost_change", {0.0, 1.0}},
      {"initial_inflation_factor", {1.0, 1e6}},
      {"inflation_scaling_parameter", {1.0, 1e6}},
      {"truncation_scaling_parameter", {1.0, 1e6}},
      // FMT* (OMPL)
      // FMT* samples and connects them all before it looks at its budget: 10^5 took 7.3 s of
      // a 0.5 s budget, 10^4 0.8 s.
      {"num_samples", {1, 10000, false, true}},
      {"radius_multiplier", {0.1, 50.0}},
      // ezlift's rrtconnect
      {"backoffs", {0, 10, false, true}},
      {"primitive", {0.0, 1.0}},
      {"restart_after", {0, 1e8, false, true}},
      // ezlift's hybrid-astar
      {"step", {1e-12, 1e300, false, false, "LU"}},
      {"cell", {1e-12, 1e300, false, false, "LU"}},
      {"headings", {1, 4096, false, true}},
      {"weight", {1.0, 100.0}},
      {"refinements", {0, 8, false, true}},
      {"near_obstacle_states", {1, 16, false, true}},
      {"shot_every", {1, 1000000, false, true}},
      {"shifted_grids", {0, 1000000, false, true}},
      // ezlift's connect-rrtstar
      {"restarts", {0, 64, false, true}},
      {"coarse_shifted_grids", {0, 1000000, false, true}},
      {"perturbation_rounds", {0, 1000, false, true}},
  };
  return table;
}

std::string unprefixed(const std::string& name) {
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(dot + 1);
}

std::string number(double v) {
  std::ostringstream out;
  out.precision(DBL_DIG);
  out << v;
  return out.str();
}

}  // namespace

std::optional<PlannerParamBound> plannerParamBound(const std::string& name) {
  const auto it = bounds().find(unprefixed(name));
  if (it == bounds().end()) return std::nullopt;
  return it->second;
}

double checkPlannerParamValue(const std::string& name, const std::string& value) {
  const PlannerParamBound b = *plannerParamBound(name);
  // Plain decimal notation only (strtod would also read hex, "inf" and leading spaces, which
  // OMPL's conversions read differently or not at all); integers as digits alone.
  static const std::regex kDecimal(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  static const std::regex kDigits(R"(\+?\d+)");
  const bool well_formed = std::regex_match(value, b.integer ? kDigits : kDecimal);
  const double v = well_formed ? std::strtod(value.c_str(), nullptr) : NAN;
  const bool in_range = std::isfinite(v) && (b.lo_open ? v > b.lo : v >= b.lo) && v <= b.hi;
  const bool whole = !b.integer || v == std::floor(v);
  if (!in_range || !whole) {
    std::string what = b.integer ? "an integer" : "a number";
    if (b.hi == DBL_MAX) {
      what += (b.lo_open ? " > " : " >= ") + number(b.lo);
    } else {
      what += std::string(" in ") + (b.lo_open ? "(" : "[") + number(b.lo) + ", " + number(b.hi) + "]";
    }
    if (*b.unit) what += std::string(" (") + b.unit + ")";
    throw InputError("<argument>", "--param", name + "=" + value + ": must be " + what);
  }
  return v;
}

}  // namespace ezlift::planner
