#include "ezlift/geometry/control_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ezlift::geometry {

double ControlPath::length() const {
  double total = 0.0;
  for (const auto& s : segments) total += s.length;
  return total;
}

std::vector<MotionPiece> ControlPath::pieces() const {
  std::vector<MotionPiece> out;
  out.reserve(segments.size());
  LiftedState at = start;
  for (const auto& s : segments) {
    out.push_back({at, s.turn, s.length, turn_radius});
    at = out.back().end();
  }
  return out;
}

LiftedState ControlPath::stateAt(double s) const {
  LiftedState at = start;
  double remaining = std::max(0.0, s);
  for (const auto& seg : segments) {
    const MotionPiece p{at, seg.turn, seg.length, turn_radius};
    if (remaining <= seg.length) return p.stateAt(remaining);
    remaining -= seg.length;
    at = p.end();
  }
  return at;
}

std::vector<LiftedState> ControlPath::sample(double max_step) const {
  std::vector<LiftedState> out{start};
  if (!(max_step > 0.0)) return out;
  for (const auto& p : pieces()) {
    const int n = std::max(1, static_cast<int>(std::ceil(p.length / max_step)));
    for (int i = 1; i <= n; ++i) out.push_back(p.stateAt(p.length * i / n));
  }
  return out;
}

std::size_t ControlPath::sampleCount(double max_step) const {
  const double limit = static_cast<double>(std::numeric_limits<std::size_t>::max() / 2);
  double count = 1.0;
  for (const auto& seg : segments) count += std::max(1.0, std::ceil(seg.length / max_step));
  if (!(count < limit)) return std::numeric_limits<std::size_t>::max();
  return static_cast<std::size_t>(count);
}

std::vector<LiftedState> ControlPath::statesAt(const std::vector<double>& arc_lengths) const {
  std::vector<LiftedState> out;
  out.reserve(arc_lengths.size());
  if (segments.empty()) {
    out.assign(arc_lengths.size(), start);
    return out;
  }
  // starts[i]: the state where segment i starts (integrated as pieces() does); offsets[i]: the
  // arc length before segment i.
  std::vector<LiftedState> starts;
  std::vector<double> offsets;
  starts.reserve(segments.size());
  offsets.reserve(segments.size());
  LiftedState at = start;
  double offset = 0.0;
  for (const auto& seg : segments) {
    starts.push_back(at);
    offsets.push_back(offset);
    at = MotionPiece{at, seg.turn, seg.length, turn_radius}.end();
    offset += seg.length;
  }
  const std::size_t n = segments.size();
  std::size_t i = 0;  // the cursor: the segment of the previous query
  for (double s : arc_lengths) {
    s = std::max(0.0, s);
    if (s < offsets[i]) {  // out of order: binary search for the last segment starting at or before s
      i = static_cast<std::size_t>(std::upper_bound(offsets.begin(), offsets.end(), s) - offsets.begin());
      i = i == 0 ? 0 : i - 1;
    }
    while (i + 1 < n && s - offsets[i] > segments[i].length) ++i;
    const ControlSegment& seg = segments[i];
    out.push_back(MotionPiece{starts[i], seg.turn, seg.length, turn_radius}.stateAt(std::min(s - offsets[i], seg.length)));
  }
  return out;
}

void ControlPath::append(Turn turn, double length) {
  if (!(length > 0.0)) return;
  if (!segments.empty() && segments.back().turn == turn) {
    segments.back().length += length;
  } else {
    segments.push_back({turn, length});
  }
}

void ControlPath::append(const std::vector<MotionPiece>& pieces_to_add) {
  for (const auto& p : pieces_to_add) append(p.turn, p.length);
}

}  // namespace ezlift::geometry
