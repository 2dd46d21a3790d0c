#include "ezlift/geometry/scaled_range.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace ezlift::geometry {

ScaledRange::ScaledRange(std::shared_ptr<const RangeModel> base, double scale)
    : base_(std::move(base)), scale_(scale) {
  if (!base_) throw std::invalid_argument("ScaledRange: null base model");
  if (!std::isfinite(scale_) || !(scale_ > 0.0)) {
    throw std::invalid_argument("ScaledRange: the scale must be finite and > 0");
  }
}

double ScaledRange::range(double a) const { return scale_ * base_->range(a); }
double ScaledRange::rangeAt(double c, double s) const { return scale_ * base_->rangeAt(c, s); }
double ScaledRange::rangeDerivative(double a) const { return scale_ * base_->rangeDerivative(a); }
double ScaledRange::maxRange() const { return scale_ * base_->maxRange(); }
double ScaledRange::minRange() const { return scale_ * base_->minRange(); }
double ScaledRange::slopeBound() const { return scale_ * base_->slopeBound(); }
double ScaledRange::curvatureBound() const { return scale_ * base_->curvatureBound(); }
std::string ScaledRange::name() const { return "scaled " + base_->name(); }

std::vector<double> ScaledRange::shapeParameters() const {
  std::vector<double> p = base_->shapeParameters();
  if (!p.empty()) p.push_back(scale_);
  return p;
}

EngagementZone scaledZone(const EngagementZone& zone, double scale) {
  if (scale == 1.0) return zone;
  return EngagementZone(zone.center(), std::make_shared<ScaledRange>(zone.rangePtr(), scale),
                        zone.rangeSigma());
}

Scenario scaleZoneRanges(const Scenario& scenario, const std::vector<double>& scales) {
  if (scales.size() != scenario.zones.size()) {
    throw std::invalid_argument("scaleZoneRanges: one scale per zone is needed");
  }
  Scenario out = scenario;
  for (std::size_t i = 0; i < scales.size(); ++i) out.zones[i] = scaledZone(scenario.zones[i], scales[i]);
  return out;
}

Scenario scaleZoneRanges(const Scenario& scenario, double scale) {
  return scaleZoneRanges(scenario, std::vector<double>(scenario.zones.size(), scale));
}

}  // namespace ezlift::geometry
