#pragma once
/// \file zone_model_options.h
/// The zone-model options of `ezlift generate` and `ezlift montecarlo` (--model, --pursuer-range,
/// --speed-ratio, --capture-radius), turned into a range model.

#include <memory>
#include <optional>
#include <string>

#include "ezlift/geometry/range_model.h"

namespace ezlift::cli {

/// nullptr for "cardioid" (the generator's own r_max 0.15 cardioid); a BezRange for "bez" with
/// R (default 0.1 LU), μ (default 0.5), r (default 0 LU). Throws InputError("<argument>",
/// "--OPTION", reason) for an unknown model, a BEZ option given with another model, R ≤ 0,
/// μ outside (0, 1), r < 0 or a non-finite value.
std::shared_ptr<const geometry::RangeModel> zoneRangeFromOptions(const std::string& model,
                                                                 std::optional<double> pursuer_range,
                                                                 std::optional<double> speed_ratio,
                                                                 std::optional<double> capture_radius);

}  // namespace ezlift::cli
