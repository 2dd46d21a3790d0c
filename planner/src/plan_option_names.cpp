#include "ezlift/planner/plan_option_names.h"

#include "ezlift/io/input_error.h"

namespace ezlift::planner {

PlanResult planPathWithOptionNames(const geometry::Scenario& scenario, const geometry::CollisionChecker& checker,
                                   const PlanOptions& options, const PlanOptionNames& names) {
  try {
    return planPath(scenario, checker, options);
  } catch (const InputError& e) {
    const auto name = names.find(e.field());
    if (name == names.end()) throw;
    throw InputError(e.file(), name->second, e.reason());
  }
}

}  // namespace ezlift::planner
