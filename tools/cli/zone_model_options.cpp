#include "zone_model_options.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "ezlift/geometry/bez_range.h"
#include "ezlift/io/input_error.h"

namespace ezlift::cli {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  return nlohmann::json(v).dump();
}

}  // namespace

std::shared_ptr<const geometry::RangeModel> zoneRangeFromOptions(const std::string& model,
                                                                 std::optional<double> pursuer_range,
                                                                 std::optional<double> speed_ratio,
                                                                 std::optional<double> capture_radius) {
  if (model == "cardioid") {
    const char* given = pursuer_range ? "--pursuer-range" : speed_ratio ? "--speed-ratio" : capture_radius ? "--capture-radius" : nullptr;
    if (given != nullptr) throw InputError("<argument>", given, "only applies with --model bez");
    return nullptr;
  }
  if (model != "bez") {
    throw InputError("<argument>", "--model", "unknown zone model \"" + model + "\" (supported: cardioid, bez)");
  }
  const double big_r = pursuer_range.value_or(0.1), mu = speed_ratio.value_or(0.5), r = capture_radius.value_or(0.0);
  if (!std::isfinite(big_r) || !(big_r > 0.0)) throw InputError("<argument>", "--pursuer-range", "must be finite and > 0, got " + num(big_r));
  if (!(mu > 0.0 && mu < 1.0)) throw InputError("<argument>", "--speed-ratio", "must lie in (0, 1), got " + num(mu));
  if (!std::isfinite(r) || !(r >= 0.0)) throw InputError("<argument>", "--capture-radius", "must be finite and >= 0, got " + num(r));
  if (!std::isfinite(big_r * (1.0 + mu) + r)) {
    throw InputError("<argument>", "--pursuer-range", "the largest range R(1 + mu) + r overflows a double");
  }
  return std::make_shared<const geometry::BezRange>(big_r, mu, r);
}

}  // namespace ezlift::cli
