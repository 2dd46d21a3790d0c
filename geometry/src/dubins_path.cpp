// DubinsWord names and turns, and DubinsPath's pieces, states and end.
#include <array>
#include <string>
#include <vector>

#include "dubins_construction.h"
#include "ezlift/geometry/angle.h"
#include "ezlift/geometry/dubins.h"

namespace ezlift::geometry {

std::string toString(DubinsWord word) {
  switch (word) {
    case DubinsWord::LSL: return "LSL";
    case DubinsWord::RSR: return "RSR";
    case DubinsWord::LSR: return "LSR";
    case DubinsWord::RSL: return "RSL";
    case DubinsWord::RLR: return "RLR";
    case DubinsWord::LRL: return "LRL";
  }
  return "?";
}

std::array<Turn, 3> turnsOf(DubinsWord word) {
  switch (word) {
    case DubinsWord::LSL: return {Turn::Left, Turn::Straight, Turn::Left};
    case DubinsWord::RSR: return {Turn::Right, Turn::Straight, Turn::Right};
    case DubinsWord::LSR: return {Turn::Left, Turn::Straight, Turn::Right};
    case DubinsWord::RSL: return {Turn::Right, Turn::Straight, Turn::Left};
    case DubinsWord::RLR: return {Turn::Right, Turn::Left, Turn::Right};
    case DubinsWord::LRL: return {Turn::Left, Turn::Right, Turn::Left};
  }
  return {Turn::Straight, Turn::Straight, Turn::Straight};
}

double DubinsPath::length() const { return lengths[0] + lengths[1] + lengths[2]; }

std::vector<MotionPiece> DubinsPath::pieces() const {
  const std::array<Turn, 3> turns = turnsOf(word);
  std::vector<MotionPiece> out;
  LiftedState state = start;
  for (int i = 0; i < 3; ++i) {
    if (!(lengths[i] > 0.0)) continue;
    MotionPiece piece;
    piece.start = state;
    piece.turn = turns[i];
    piece.length = lengths[i];
    piece.turn_radius = turn_radius;
    state = piece.end();
    out.push_back(piece);
  }
  return out;
}

LiftedState DubinsPath::stateAt(double s) const {
  if (!(s > 0.0)) s = 0.0;  // also maps NaN to the start
  if (s >= length()) return end();
  for (const MotionPiece& piece : pieces()) {
    if (s <= piece.length) {
      LiftedState at = piece.stateAt(s);
      at.psi = wrapToTwoPi(at.psi);
      return at;
    }
    s -= piece.length;
  }
  return end();  // not reached: s < length()
}

LiftedState DubinsPath::end() const {
  LiftedState state = detail::integrate(start, word, lengths, turn_radius);
  state.psi = wrapToTwoPi(state.psi);
  return state;
}

}  // namespace ezlift::geometry
