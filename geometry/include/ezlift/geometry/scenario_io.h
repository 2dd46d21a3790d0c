#pragma once
/// \file scenario_io.h
/// Reading, validating and writing scenarios as JSON.
///
/// Format: docs/file_formats.md (an example: tests/data/example_mixed_models.json). Lengths in
/// LU, speed in LU/TU, angles in rad (any finite value; kept as given, not wrapped).
///
/// Validation: strict JSON (io/strict_json.h), no unknown keys at any level, each zone with its
/// model's keys only, finite numbers, exact array lengths (the only null: goal[2], a free
/// heading), a domain with x_min < x_max and y_min < y_max of extent ≥ kMinDomainExtent, speed
/// and turn radius > 0 with turn_radius ≥ minTurnRadiusFor(start, goal), start and goal in the
/// closed domain, at most kMaxScenarioZones zones. Every failure is an ezlift::InputError "FILE:
/// FIELD: REASON" with a JSON-path-like field ("zones[3].r_max"). The full list:
/// docs/file_formats.md, "Scenario validation". Not checked: zone centres outside the domain, and
/// a start or goal inside a zone (an infeasible problem, reported by the planner).
///
/// All functions are thread-safe (no shared state; concurrent saves must use different paths).

#include <cstddef>
#include <string>

#include "ezlift/io/input_error.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// Maximum number of zones in a scenario (parser and generator).
inline constexpr std::size_t kMaxScenarioZones = 100000;
/// Smallest supported width and height of the domain (LU; why: docs/design_notes.md,
/// "scenario_io.h").
inline constexpr double kMinDomainExtent = 1e-6;
/// Smallest turn radius, relative to the scale of the start and goal positions (their largest
/// coordinate or their distance), that can be planned and verified (why this value:
/// docs/design_notes.md, "Smallest turn radius per scale").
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
