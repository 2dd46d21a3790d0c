// Fuzz target: the robust Dubins solver (geometry/dubins.h) on arbitrary state pairs.
// Input: a mode byte, then doubles. Mode bit 0 chooses raw IEEE doubles (huge, tiny, subnormal,
// NaN, infinite values) or small integers scaled to a 1/64 grid (near-degenerate geometry:
// coincident, collinear, tangent and touching circles); bits 1–2 choose the solver entry point.
// Properties (the contract in dubins.h): non-finite input or R outside [kMinDubinsTurnRadius,
// kMaxDubinsTurnRadius] throws std::invalid_argument;
// otherwise either std::invalid_argument because distance / R overflows or the path may leave
// the range of a double, or a path with finite,
// non-negative lengths, turning lengths below 2πR, whose integrated end matches the goal
// (position; heading unless free) to 1e-8·R plus rounding of the coordinates' size.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"
#include "fuzz_check.h"

using namespace ezlift::geometry;

namespace {

bool finite(const LiftedState& s) { return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.psi); }

void checkPath(const DubinsPath& path, const LiftedState& from, double tx, double ty,
               const double* to_psi, double radius) {
  for (int i = 0; i < 3; ++i) {
    const double len = path.lengths[static_cast<std::size_t>(i)];
    FUZZ_CHECK(std::isfinite(len) && len >= 0.0, "length[%d] = %.17g", i, len);
    if (turnsOf(path.word)[static_cast<std::size_t>(i)] != Turn::Straight) {
      FUZZ_CHECK(len < kTwoPi * radius * (1 + 1e-12), "turn length[%d] = %.17g >= 2πR (R = %.17g)", i, len, radius);
    }
  }
  FUZZ_CHECK(path.turn_radius == radius, "turn radius %.17g != %.17g", path.turn_radius, radius);
  const LiftedState end = path.end();
  const double scale = std::max({std::abs(from.x), std::abs(from.y), std::abs(tx), std::abs(ty)});
  const double chord = std::hypot(tx - from.x, ty - from.y);
  const double tol = 1e-8 * radius + 1e-12 * (chord + scale);
  const double miss = std::hypot(end.x - tx, end.y - ty);
  FUZZ_CHECK(miss <= tol,
             "end (%.17g, %.17g) misses goal (%.17g, %.17g) by %.3g > %.3g; from (%.17g, %.17g, %.17g) R %.17g word %s "
             "lengths %.17g %.17g %.17g",
             end.x, end.y, tx, ty, miss, tol, from.x, from.y, from.psi, radius, toString(path.word).c_str(),
             path.lengths[0], path.lengths[1], path.lengths[2]);
  if (to_psi) {
    // Headings are taken modulo 2π on input (fmod by the double 2π, exact): compare with the
    // wrapped goal heading, since the difference of a huge heading and a small one is garbage.
    const double dpsi = std::abs(angleDifference(end.psi, wrapToTwoPi(*to_psi)));
    FUZZ_CHECK(dpsi <= 1e-8, "end heading %.17g misses %.17g by %.3g", end.psi, *to_psi, dpsi);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  double v[7] = {0, 0, 0, 0, 0, 0, 0.1};
  if (mode & 1) {
    // 7 × int16 on a 1/64 grid (R: a positive multiple of 1/64, or the raw value when 0).
    for (std::size_t i = 0; i < 7 && 1 + 2 * i + 1 < size; ++i) {
      std::int16_t k;
      std::memcpy(&k, data + 1 + 2 * i, 2);
      v[i] = k / 64.0;
    }
  } else {
    for (std::size_t i = 0; i < 7 && 1 + 8 * i + 7 < size; ++i) std::memcpy(&v[i], data + 1 + 8 * i, 8);
  }
  const LiftedState from{v[0], v[1], v[2]};
  const LiftedState to{v[3], v[4], v[5]};
  const double radius = v[6];
  const int entry = (mode >> 1) & 3;
  const bool free_heading = entry == 3;
  const bool bad_input = !finite(from) || !std::isfinite(to.x) || !std::isfinite(to.y) ||
                         (!free_heading && !std::isfinite(to.psi)) || !std::isfinite(radius) || !(radius >= kMinDubinsTurnRadius) ||
                         radius > kMaxDubinsTurnRadius;
  try {
    switch (entry) {
      case 0:
        checkPath(shortestDubinsPath(from, to, radius), from, to.x, to.y, &to.psi, radius);
        break;
      case 1: {
        const double d = shortestDubinsDistance(from, to, radius);
        const double ref = shortestDubinsPath(from, to, radius).length();
        FUZZ_CHECK(d == ref, "distance %.17g != path length %.17g", d, ref);
        break;
      }
      case 2:
        for (const auto& p : allDubinsPaths(from, to, radius)) checkPath(p, from, to.x, to.y, &to.psi, radius);
        break;
      default:
        checkPath(shortestDubinsPathToPoint(from, {to.x, to.y}, radius), from, to.x, to.y, nullptr, radius);
        break;
    }
  } catch (const std::invalid_argument& e) {
    if (bad_input) return 0;
    // Finite input: only an overflowing distance / R, or a path that may leave the range of a
    // double, may be refused. Every path the solver returns is shorter than chord + 6πR (CSC:
    // chord + 2R plus two turns below 2πR; CCC: three turns below 2πR) and stays within its
    // length of the start; lengths are computed to far better than 1e-6 relative (found by
    // fuzzing: a chord of exactly DBL_MAX rounded its straight to inf; a start near −DBL_MAX
    // turned the end state to −inf).
    const double chord = std::hypot(to.x - from.x, to.y - from.y);
    const double reach = std::max(std::abs(from.x), std::abs(from.y));
    const double d = chord / radius;
    const double dx = (to.x - from.x) / radius, dy = (to.y - from.y) / radius;
    FUZZ_CHECK(!std::isfinite(d) || !std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(to.x - from.x) ||
                   !std::isfinite(to.y - from.y) || !std::isfinite((reach + chord + 3.0 * kTwoPi * radius) * (1.0 + 1e-6)),
               "refused finite input: %s", e.what());
    return 0;
  }
  FUZZ_CHECK(!bad_input, "accepted non-finite input or R <= 0 (R = %.17g)", radius);
  return 0;
}
