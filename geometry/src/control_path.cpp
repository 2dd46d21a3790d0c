#include "ezlift/geometry/control_path.h"

#include <algorithm>
#include <cmath>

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
