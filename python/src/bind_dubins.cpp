// Dubins paths (ezlift's own solver) and control paths, with numpy sampling.
#include <cmath>
#include <sstream>

#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/geometry/dubins.h"

namespace ezlift::python {

namespace {

using geometry::ControlPath;
using geometry::DubinsPath;
using geometry::LiftedState;

double positiveArg(double v, const std::string& name) {
  if (!std::isfinite(v) || v <= 0.0) throw InputError("<argument>", name, "must be a finite number > 0");
  return v;
}

// (n, 4) array of (t, x, y, psi) at n evenly spaced times from 0 to length / speed.
template <typename StateAt>
py::array_t<double> sampleEvenly(double length, std::size_t n, double speed, StateAt&& state_at) {
  positiveArg(speed, "speed");
  if (n < 1 || n > geometry::kMaxPathSamples) {
    throw InputError("<argument>", "n", "must be in [1, " + std::to_string(geometry::kMaxPathSamples) + "]");
  }
  py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t{4}});
  auto o = out.mutable_unchecked<2>();
  py::gil_scoped_release release;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = n == 1 ? 0.0 : (i + 1 == n ? length : length * static_cast<double>(i) / static_cast<double>(n - 1));
    const LiftedState st = state_at(s);
    o(i, 0) = s / speed;
    o(i, 1) = st.x;
    o(i, 2) = st.y;
    o(i, 3) = st.psi;
  }
  return out;
}

std::vector<double> arcLengthsArg(const py::object& obj) {
  const auto v = realVector(obj, "arc_lengths");
  if (static_cast<std::size_t>(v.shape(0)) > geometry::kMaxPathSamples) {
    throw InputError("<argument>", "arc_lengths", "at most " + std::to_string(geometry::kMaxPathSamples) + " values");
  }
  return std::vector<double>(v.data(), v.data() + v.shape(0));
}

py::list segmentList(const std::vector<geometry::ControlSegment>& segments) {
  py::list l;
  for (const auto& s : segments) l.append(py::make_tuple(turnString(s.turn), s.length));
  return l;
}

ControlPath toControlPath(const DubinsPath& d) {
  ControlPath c;
  c.start = d.start;
  c.turn_radius = d.turn_radius;
  c.append(d.pieces());
  return c;
}

}  // namespace

void bindDubins(py::module_& m) {
  py::class_<ControlPath>(m, "ControlPath", R"doc(
A path as a control sequence flown forward from `start` at the maximum turn rate:
segments are (turn, length) pairs, turn 'L', 'S' or 'R', length in LU (the path file's format).)doc")
      .def(py::init([](const py::object& start, double turn_radius, const py::object& segments) {
             ControlPath c;
             c.start = stateArg(start, "start");
             c.turn_radius = positiveArg(turn_radius, "turn_radius");
             c.segments = segmentsArg(segments, "segments");
             return c;
           }),
           py::arg("start"), py::arg("turn_radius"), py::arg("segments"))
      .def_property_readonly("start", [](const ControlPath& c) { return stateTuple(c.start); }, "(x, y, psi)")
      .def_readonly("turn_radius", &ControlPath::turn_radius, "LU")
      .def_property_readonly("segments", [](const ControlPath& c) { return segmentList(c.segments); },
                             "[(turn, length), ...]: turn 'L', 'S' or 'R', length in LU")
      .def_property_readonly("length", &ControlPath::length, "Total arc length (LU).")
      .def_property_readonly("end", [](const ControlPath& c) { return stateTuple(c.end()); }, "The end state (psi unwrapped).")
      .def_property_readonly("waypoints", [](const ControlPath& c) {
            std::vector<LiftedState> w{c.start};
            for (const auto& p : c.pieces()) w.push_back(p.end());
            return statesArray(w);
          }, "(k + 1, 3) array: the states at the segment junctions, start and end included.")
      .def("states_at", [](const ControlPath& c, const py::object& s) {
            const std::vector<double> arc = arcLengthsArg(s);
            std::vector<LiftedState> st;
            {
              py::gil_scoped_release release;
              st = c.statesAt(arc);
            }
            return statesArray(st);
          }, py::arg("arc_lengths"), "(n, 3) array of the exact states at the given arc lengths (LU, clamped to [0, length]).")
      .def("sample", [](const ControlPath& c, std::size_t n, double speed) {
            return sampleEvenly(c.length(), n, speed, [&](double s) { return c.stateAt(s); });
          }, py::arg("n") = 200, py::arg("speed") = 1.0,
          "(n, 4) array of (t, x, y, psi) at n evenly spaced times from 0 to length / speed (TU).")
      .def("__repr__", [](const ControlPath& c) {
        std::ostringstream os;
        os << "ControlPath(" << c.segments.size() << " segments, length=" << c.length() << ", turn_radius=" << c.turn_radius << ")";
        return os.str();
      });

  py::class_<DubinsPath>(m, "DubinsPath", "A forward Dubins path: a word (e.g. 'LSR') and three arc lengths (LU).")
      .def_property_readonly("start", [](const DubinsPath& d) { return stateTuple(d.start); }, "(x, y, psi), psi in [0, 2 pi)")
      .def_property_readonly("word", [](const DubinsPath& d) { return geometry::toString(d.word); }, "'LSL', 'RSR', 'LSR', 'RSL', 'RLR' or 'LRL'")
      .def_property_readonly("lengths", [](const DubinsPath& d) { return py::make_tuple(d.lengths[0], d.lengths[1], d.lengths[2]); },
                             "The three arc lengths (LU).")
      .def_readonly("turn_radius", &DubinsPath::turn_radius, "LU")
      .def_property_readonly("length", &DubinsPath::length, "Total arc length (LU).")
      .def_property_readonly("end", [](const DubinsPath& d) { return stateTuple(d.end()); }, "End state (psi in [0, 2 pi)).")
      .def_property_readonly("segments", [](const DubinsPath& d) {
            py::list l;
            const auto turns = geometry::turnsOf(d.word);
            for (int i = 0; i < 3; ++i) l.append(py::make_tuple(turnString(turns[i]), d.lengths[i]));
            return l;
          }, "[(turn, length)] x 3")
      .def("states_at", [](const DubinsPath& d, const py::object& s) {
            const std::vector<double> arc = arcLengthsArg(s);
            std::vector<LiftedState> st(arc.size());
            {
              py::gil_scoped_release release;
              for (std::size_t i = 0; i < arc.size(); ++i) st[i] = d.stateAt(arc[i]);
            }
            return statesArray(st);
          }, py::arg("arc_lengths"), "(n, 3) array of states at the given arc lengths (LU; psi in [0, 2 pi)).")
      .def("sample", [](const DubinsPath& d, std::size_t n, double speed) {
            return sampleEvenly(d.length(), n, speed, [&](double s) { return d.stateAt(s); });
          }, py::arg("n") = 200, py::arg("speed") = 1.0, "(n, 4) array of (t, x, y, psi) at n evenly spaced times.")
      .def("to_control_path", &toControlPath, "The same motion as an ezlift.ControlPath.")
      .def("__repr__", [](const DubinsPath& d) {
        std::ostringstream os;
        os << "DubinsPath('" << geometry::toString(d.word) << "', lengths=(" << d.lengths[0] << ", " << d.lengths[1] << ", "
           << d.lengths[2] << "), length=" << d.length() << ")";
        return os.str();
      });

  m.def("dubins_shortest", [](const py::object& from, const py::object& to, double turn_radius) {
        return geometry::shortestDubinsPath(stateArg(from, "start"), stateArg(to, "goal"), turn_radius);
      }, py::arg("start"), py::arg("goal"), py::arg("turn_radius"),
      "Shortest forward Dubins path between two states (x, y, psi) (ezlift's solver; ValueError for bad input).");
  m.def("dubins_shortest_to_point", [](const py::object& from, const py::object& to, double turn_radius) {
        return geometry::shortestDubinsPathToPoint(stateArg(from, "start"), pointArg(to, "goal"), turn_radius);
      }, py::arg("start"), py::arg("goal"), py::arg("turn_radius"),
      "Shortest forward path from a state to a position (x, y) with a free terminal heading.");
  m.def("dubins_all", [](const py::object& from, const py::object& to, double turn_radius) {
        return geometry::allDubinsPaths(stateArg(from, "start"), stateArg(to, "goal"), turn_radius);
      }, py::arg("start"), py::arg("goal"), py::arg("turn_radius"), "Every feasible word's path, in the order LSL, RSR, LSR, RSL, RLR, LRL.");
  m.def("dubins_distance", [](const py::object& from, const py::object& to, double turn_radius) {
        const auto a = realMatrix(from, "starts", 3);
        const auto b = realMatrix(to, "goals", 3);
        if (a.shape(0) != b.shape(0)) throw InputError("<argument>", "goals", "must have as many rows as starts");
        positiveArg(turn_radius, "turn_radius");
        const auto ra = a.unchecked<2>();
        const auto rb = b.unchecked<2>();
        py::array_t<double> out(a.shape(0));
        auto o = out.mutable_unchecked<1>();
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < ra.shape(0); ++i) {
            o(i) = geometry::shortestDubinsDistance({ra(i, 0), ra(i, 1), ra(i, 2)}, {rb(i, 0), rb(i, 1), rb(i, 2)}, turn_radius);
          }
        }
        return out;
      }, py::arg("starts"), py::arg("goals"), py::arg("turn_radius"),
      "Shortest Dubins lengths (LU) for (n, 3) arrays of start and goal states, row by row.");
}

}  // namespace ezlift::python
