#pragma once
/// \file locally_seeded_sampler.h
/// Private to ezlift::planner (not installed): state samplers whose random numbers come from a
/// seed of their own instead of OMPL's process-wide sequence (ompl_seed.h), so that a planner
/// which creates samplers while it runs (DubinsRRTConnect after clear(): ConnectThenRRTstar's
/// restarts) draws the same numbers whatever other threads create meanwhile.

#include <cstdint>

#include <ompl/base/StateSpace.h>

namespace ezlift::planner {

/// Makes every sampler `space.allocStateSampler()` returns from now on a uniform sampler over
/// its bounds (x, y in the (x, y) bounds, yaw in [−π, π): the distribution of OMPL's default SE(2)
/// sampler, not its numbers), seeded from a sequence that starts at `seed`: the k-th sampler
/// allocated gets the k-th seed of that sequence. Samplers made with allocDefaultStateSampler()
/// (OMPL's informed samplers) are unaffected. Precondition: `space` is an SE(2) space (a
/// RobustDubinsStateSpace) with its bounds set. Thread-safe (the sequence is locked), but the
/// k-th allocation is only well-defined when one thread at a time allocates from `space`.
void useLocallySeededSamplers(ompl::base::StateSpace& space, std::uint32_t seed);

}  // namespace ezlift::planner
