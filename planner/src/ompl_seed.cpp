#include "ezlift/planner/ompl_seed.h"

#include <mutex>

#include <ompl/util/RandomNumbers.h>

namespace ezlift::planner {

namespace {

// The process's record of OMPL's process-wide seeding (ompl_seed.h): not planner configuration.
struct ProcessSeed {
  std::mutex mutex;
  std::optional<std::uint32_t> seed;
};

ProcessSeed& processSeed() {
  static ProcessSeed s;
  return s;
}

}  // namespace

std::uint32_t seedOmplOnce(std::uint32_t seed) {
  ProcessSeed& p = processSeed();
  std::lock_guard<std::mutex> lock(p.mutex);
  if (!p.seed) {
    ompl::RNG::setSeed(seed);
    p.seed = seed;
  }
  return *p.seed;
}

std::optional<std::uint32_t> omplSeed() {
  ProcessSeed& p = processSeed();
  std::lock_guard<std::mutex> lock(p.mutex);
  return p.seed;
}

}  // namespace ezlift::planner
