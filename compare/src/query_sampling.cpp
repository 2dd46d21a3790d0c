#include "ezlift/compare/query_sampling.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "ezlift/geometry/analytic_piece_check.h"
#include "ezlift/geometry/angle.h"

namespace ezlift::compare {

using geometry::kTwoPi;
using geometry::LiftedState;
using geometry::MotionPiece;
using geometry::Turn;

namespace {

// Independent streams for states and motions from one user seed (SplitMix64 finaliser).
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in [0, 1): the top 53 bits.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double v = lo + (hi - lo) * unit(rng);
  return v > hi ? hi : v;
}

}  // namespace

std::vector<LiftedState> sampleStates(const geometry::Domain& domain, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(streamSeed(seed, 0));
  std::vector<LiftedState> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double x = uniform(rng, domain.x_min, domain.x_max);
    const double y = uniform(rng, domain.y_min, domain.y_max);
    out.push_back({x, y, kTwoPi * unit(rng)});
  }
  return out;
}

std::vector<MotionPiece> sampleMotions(const geometry::Domain& domain, std::size_t count, std::uint64_t seed,
                                       const MotionSamplingOptions& options) {
  if (!(std::isfinite(options.max_length) && options.max_length > 0.0)) {
    throw std::invalid_argument("sampleMotions: max_length must be finite and > 0");
  }
  if (!(std::isfinite(options.turn_radius) && options.turn_radius > 0.0)) {
    throw std::invalid_argument("sampleMotions: turn_radius must be finite and > 0");
  }
  if (!(options.seam_fraction >= 0.0 && options.seam_fraction <= 1.0)) {
    throw std::invalid_argument("sampleMotions: seam_fraction must be in [0, 1]");
  }
  std::mt19937_64 rng(streamSeed(seed, 1));
  std::vector<MotionPiece> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    MotionPiece piece;
    piece.turn_radius = options.turn_radius;
    const double pick = 3.0 * unit(rng);
    piece.turn = pick < 1.0 ? Turn::Left : (pick < 2.0 ? Turn::Straight : Turn::Right);
    piece.length = options.max_length * (1.0 - unit(rng));  // (0, max_length]
    const bool seam = unit(rng) < options.seam_fraction;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      piece.start.x = uniform(rng, domain.x_min, domain.x_max);
      piece.start.y = uniform(rng, domain.y_min, domain.y_max);
      const double u = unit(rng);
      if (!seam) {
        piece.start.psi = kTwoPi * u;
      } else if (piece.turn == Turn::Straight) {
        piece.start.psi = u < 0.5 ? 0.0 : kTwoPi - 1e-12;
      } else {
        // The seam is reached after a fraction t ∈ (0, 1) of the sweep (capped at one period).
        const double sweep = std::min(piece.length / piece.turn_radius, kTwoPi);
        const double t = 1.0 - u;
        piece.start.psi = piece.turn == Turn::Left ? kTwoPi - t * sweep : t * sweep;
      }
      if (geometry::firstDomainExitArcLength(piece, domain) < 0.0) break;
    }
    out.push_back(piece);
  }
  return out;
}

bool onHeadingSeam(const MotionPiece& piece) {
  if (piece.turn == Turn::Straight) {
    const double w = geometry::wrapToTwoPi(piece.start.psi);
    return w <= 1e-9 || w >= kTwoPi - 1e-9;
  }
  const double a = piece.start.psi;
  const double b = piece.end().psi;
  const double lo = std::min(a, b), hi = std::max(a, b);
  return std::floor(hi / kTwoPi) * kTwoPi >= lo;
}

}  // namespace ezlift::compare
