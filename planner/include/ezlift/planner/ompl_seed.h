#pragma once
/// \file ompl_seed.h
/// OMPL's random seed, a property of the process: OMPL draws every generator's seed from one
/// process-wide sequence that takes a seed only before its first generator exists (why:
/// docs/design_notes.md, "ompl_seed.h").

#include <cstdint>
#include <optional>

namespace ezlift::planner {

/// Seeds OMPL's sequence with `seed` if no call did in this process (the first call wins; later
/// calls change nothing). Returns the seed the process's sequence runs on, i.e. the first call's.
/// A plan is reproducible from its seed only when that call came before OMPL's first random
/// generator (planPath makes it before building its planner). Thread-safe.
std::uint32_t seedOmplOnce(std::uint32_t seed);

/// The seed seedOmplOnce gave OMPL in this process; nullopt before its first call. Thread-safe.
std::optional<std::uint32_t> omplSeed();

}  // namespace ezlift::planner
