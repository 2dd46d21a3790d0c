#pragma once
/// \file default_scenario.h
/// The built-in scenario, modelled on the illustrative example of Wolek et al. (2024), Sec. 3.4.

#include <cstdint>
#include <string>

#include "ezlift/geometry/scenario.h"

namespace ezlift::geometry {

/// Seed of the default scenario (generateScenario with otherwise default GeneratorOptions).
/// Chosen by scanning seeds 1..1000 for a paper-like layout: the start and goal are clear of
/// every zone's conservative disc by more than one turn radius (0.116 LU), the straight line
/// from start to goal is blocked (6 zones lie within r_max of the diagonal), the conservative
/// discs still leave a start-to-goal corridor at least 0.05 LU wide, and the discs overlap
/// little (their union covers 68 % of the domain, among the highest of the eligible seeds).
inline constexpr std::uint64_t kDefaultScenarioSeed = 937;

/// 16 cardioid zones (r_max = 0.15, r_min = 0) on the unit square, half uniform and half
/// Gaussian (σ = 0.2) per scenario_generator.h; start (0, 0, 0), goal (1, 1, 0), v = 1 LU/TU,
/// R = 0.1 LU. Identical on every platform. Pure and thread-safe (built afresh on each call).
Scenario defaultScenario();

/// scenarioToJson(defaultScenario()); tests/data/default_scenario.json holds the same text.
std::string defaultScenarioJson();

}  // namespace ezlift::geometry
