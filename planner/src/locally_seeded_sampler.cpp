#include "locally_seeded_sampler.h"

#include <algorithm>
#include <memory>
#include <mutex>
#include <random>

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "ezlift/geometry/angle.h"

namespace ezlift::planner {

namespace ob = ompl::base;

namespace {

// Uniform over the SE(2) bounds, like OMPL's compound RealVector x SO(2) sampler, from its own
// locally seeded generator (StateSampler::rng_, reseeded: its default seed came from OMPL's
// process-wide sequence at whatever point this sampler was made).
class LocallySeededSE2Sampler : public ob::StateSampler {
 public:
  LocallySeededSE2Sampler(const ob::StateSpace* space, std::uint32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }

  void sampleUniform(ob::State* state) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.uniformReal(b.low[0], b.high[0]));
    s->setY(rng_.uniformReal(b.low[1], b.high[1]));
    s->setYaw(rng_.uniformReal(-geometry::kPi, geometry::kPi));
  }

  // As RealVectorStateSampler and SO2StateSampler: uniform within `distance` per coordinate,
  // clamped to the bounds; the yaw wrapped.
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const ob::RealVectorBounds& b = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.uniformReal(std::max(b.low[0], n->getX() - distance), std::min(b.high[0], n->getX() + distance)));
    s->setY(rng_.uniformReal(std::max(b.low[1], n->getY() - distance), std::min(b.high[1], n->getY() + distance)));
    s->setYaw(n->getYaw() + rng_.uniformReal(-distance, distance));
    space_->enforceBounds(state);
  }

  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    s->setX(rng_.gaussian(m->getX(), std_dev));
    s->setY(rng_.gaussian(m->getY(), std_dev));
    s->setYaw(rng_.gaussian(m->getYaw(), std_dev));
    space_->enforceBounds(state);
  }
};

// The seeds of one space's samplers, in allocation order.
struct SeedSequence {
  explicit SeedSequence(std::uint32_t seed) : engine(seed) {}
  std::uint32_t next() {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<std::uint32_t>(engine());
  }
  std::mutex mutex;
  std::mt19937 engine;
};

}  // namespace

void useLocallySeededSamplers(ob::StateSpace& space, std::uint32_t seed) {
  auto seeds = std::make_shared<SeedSequence>(seed);
  space.setStateSamplerAllocator([seeds](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<LocallySeededSE2Sampler>(s, seeds->next());
  });
}

}  // namespace ezlift::planner
