#pragma once
/// \file query_sampling.h
/// Random collision queries in a scenario's lifted space (x, y, ψ): states, and straight and
/// helical motion pieces, some of them deliberately across the heading seam ψ = 0 ≡ 2π.
/// Deterministic for a seed and identical on every platform (std::mt19937_64 with ezlift's own
/// conversion to doubles; no std::*_distribution, whose output is implementation-defined).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ezlift/geometry/domain.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/motion_piece.h"

namespace ezlift::compare {

/// Default maximum arc length of a sampled motion piece (LU): three turn radii of the paper's
/// vehicle (R = 0.1), i.e. a helix sweeps up to 3 rad.
inline constexpr double kDefaultMaxMotionLength = 0.3;

/// How sampleMotions draws pieces.
struct MotionSamplingOptions {
  /// Arc lengths are uniform in (0, max_length] (LU). Finite and > 0.
  double max_length = kDefaultMaxMotionLength;
  /// Turn radius of the helical pieces (LU), > 0: the scenario's vehicle.turn_radius.
  double turn_radius = 0.1;
  /// Fraction (in [0, 1]) of the pieces drawn on the seam on purpose: helices whose heading passes
  /// through ψ = 2π (left) or 0 (right) inside the piece, and straight pieces at ψ = 0 exactly or
  /// 1e-12 rad below 2π. The others have a heading uniform in [0, 2π) (many helices cross the
  /// seam by chance too).
  double seam_fraction = 0.125;
};

/// `count` states with (x, y) uniform in the closed domain and ψ uniform in [0, 2π).
std::vector<geometry::LiftedState> sampleStates(const geometry::Domain& domain, std::size_t count,
                                                std::uint64_t seed);

/// `count` motion pieces: turn L, S or R with probability 1/3 each, length uniform in
/// (0, max_length], start uniform in the domain, heading as described in MotionSamplingOptions.
/// Pieces are redrawn (start and heading; turn and length kept) until they stay inside the
/// domain, so that both checkers' hits come from the zones; after 1000 failed draws the last one
/// is kept. Throws std::invalid_argument for bad options.
std::vector<geometry::MotionPiece> sampleMotions(const geometry::Domain& domain, std::size_t count,
                                                 std::uint64_t seed,
                                                 const MotionSamplingOptions& options = {});

/// True when the piece's heading reaches a multiple of 2π: a helix whose unwrapped heading
/// interval [ψ_start, ψ_end] contains k·2π, or a straight piece with ψ ≡ 0 (mod 2π) up to
/// 1e-9 rad.
bool onHeadingSeam(const geometry::MotionPiece& piece);

}  // namespace ezlift::compare
