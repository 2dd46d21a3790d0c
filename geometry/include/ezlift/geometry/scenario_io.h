#pragma once
/// \file scenario_io.h
/// Reading, validating and writing scenarios as JSON.
///
/// ## Format
/// \code{.json}
/// {"domain":  {"x": [0, 1], "y": [0, 1]},
///  "vehicle": {"speed": 1.0, "turn_radius": 0.1},
///  "start": [0, 0, 0],
///  "goal":  [1, 1, 0],
///  "zones": [{"center": [0.3, 0.4], "r_max": 0.15, "r_min": 0.0, "model": "cardioid"},
///            {"center": [0.6, 0.5], "model": "bez", "pursuer_range": 0.1, "speed_ratio": 0.5,
///             "capture_radius": 0.02},
///            {"center": [0.8, 0.2], "model": "table", "ranges": [0.0, 0.05, 0.1, 0.15]}]}
/// \endcode
/// Lengths in LU, speed in LU/TU, angles in rad (any finite value; not wrapped, kept as given).
///
/// ## Validation (every failure is an ezlift::InputError "FILE: FIELD: REASON", one line)
/// - The text must be one JSON value (RFC 8259: no comments, no NaN/Infinity literals, no
///   trailing data). Syntax errors name the field "(json)" and give line, column and byte.
///   A number too large for a double (e.g. 1e400) is an error naming the field it belongs to.
/// - Duplicate keys are rejected in every object (detected while parsing), naming the key.
/// - Unknown keys are rejected at every level. The top level is an object with exactly the keys
///   domain, vehicle, start, goal, zones (all required; "zones" may be []). A zone object has
///   "center" (required), "model" (optional string: "cardioid" (default), "bez" or "table") and
///   the keys of its model only (a key of another model is an error naming that model):
///   cardioid: "r_max" (required), "r_min" (optional, default 0) — CardioidRange;
///   bez: "pursuer_range" R > 0 and "speed_ratio" μ ∈ (0, 1) (required), "capture_radius" r ≥ 0
///   (optional, default 0), R(1 + μ) + r finite — BezRange;
///   table: "ranges", 2 … kMaxTableRangeSamples numbers ≥ 0, not all 0, consecutive differences
///   over π/(K − 1) finite — TableRange. See docs/zone_models.md.
/// - Numbers must be JSON numbers (not strings, booleans or null) and finite; arrays must have
///   exactly the stated length. The only null allowed is the goal heading goal[2], meaning a
///   free terminal heading (Goal::heading = std::nullopt).
/// - domain.x = [x_min, x_max] with x_min < x_max (likewise y), and the width, height and centre
///   must be finite (positive, finite area).
/// - The domain's width and height are at least kMinDomainExtent = 1e-6 LU.
/// - vehicle.speed > 0 and vehicle.turn_radius > 0, with turn_radius at least
///   minTurnRadiusFor(start, goal) (and within the Dubins solver's range, see dubins.h).
/// - start and goal positions lie in the closed domain (the boundary is inside).
/// - r_max > 0: **a zone with r_max = 0 is rejected** (it would be a degenerate zone threatening
///   only its centre point, which the meshing and the certified checks are not designed for;
///   leave such a zone out instead). 0 <= r_min <= r_max (r_min = r_max gives a circular zone).
/// - At most kMaxScenarioZones zones.
/// Not checked: zone centres may lie outside the domain, and the start or goal may lie inside a
/// zone (an infeasible problem, reported by the planner, not a malformed file).
///
/// Field names are JSON-path-like: "domain.x", "vehicle.speed", "start", "goal[2]",
/// "zones[3].r_max"; the whole document is "(root)"; file-level problems are "(file)".
///
/// All functions are thread-safe (no shared state; concurrent saves must use different paths).

#include <cstddef>
#include <string>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// Maximum number of zones in a scenario (parser and generator).
inline constexpr std::size_t kMaxScenarioZones = 100000;
/// Smallest supported width and height of the domain (LU). OMPL refuses state spaces whose
/// extent is near machine epsilon, and the verifier's absolute tolerances (1e-6 LU at start and
/// goal, 1e-9 LU at the boundary) assume lengths far above them.
inline constexpr double kMinDomainExtent = 1e-6;
/// Smallest turn radius, relative to the scale of the start and goal positions (their largest
/// coordinate or their distance), that can be planned and verified: positions carry rounding
/// errors of about 1e-16 times that scale, and in units of R those become heading errors
/// (docs/design_notes.md).
inline constexpr double kMinTurnRadiusPerScale = 1e-8;

/// kMinTurnRadiusPerScale · max(|start.x|, |start.y|, |goal.x|, |goal.y|, |goal − start|) (LU).
double minTurnRadiusFor(const LiftedState& start, const Eigen::Vector2d& goal);

/// Maximum size of a scenario file read by loadScenario (64 MiB).
inline constexpr std::size_t kMaxScenarioFileBytes = std::size_t{64} << 20;

/// Parses and validates a scenario. `source_name` (a path, "<default>", "<argument>", ...) is
/// the FILE part of error messages. Throws ezlift::InputError on any problem (see above).
Scenario parseScenario(const std::string& json_text, const std::string& source_name);

/// Reads `path` and parses it. A missing, unreadable, directory, empty or over-large
/// (kMaxScenarioFileBytes) file is an InputError with field "(file)".
Scenario loadScenario(const std::string& path);

/// Checks the invariants listed above on an in-memory scenario (field names as in the JSON;
/// for zones: maxRange() > 0 finite, 0 <= minRange() <= maxRange()). Throws InputError naming
/// `source_name`. Does not require the zones to be cardioids.
void validateScenario(const Scenario& scenario, const std::string& source_name);

/// Serialises a scenario in the format above (fixed key order, one zone per line, "model" and
/// the model's optional keys always written). Doubles are written with the shortest representation that reads
/// back to the same double, so parseScenario(scenarioToJson(s), ...) reproduces s bit for bit
/// (including -0.0 and subnormals). Throws InputError (file "<scenario>") when the scenario is
/// invalid (validateScenario) or holds a zone whose range model is not a CardioidRange,
/// BezRange or TableRange. Each zone is written with its own model's keys.
std::string scenarioToJson(const Scenario& scenario);

/// Writes scenarioToJson(scenario) to `path` atomically: the text goes to a new temporary file
/// in the same directory, is flushed to disk, and is renamed over `path`, so readers see either
/// the old file or the complete new one, never a partial file. The new file gets the default
/// permissions (0666 minus umask); a symlink at `path` is replaced, not followed. Throws
/// InputError (file = path, field "(file)") when the location is not writable, `path` is a
/// directory, or writing fails; no temporary file is left behind.
void saveScenario(const Scenario& scenario, const std::string& path);

}  // namespace ezlift::geometry
