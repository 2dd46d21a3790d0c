// Collision checkers with numpy batch queries (the GIL released while they run).
#include <cmath>
#include <memory>
#include <sstream>

#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/geometry/analytic_checker.h"
#include "ezlift/geometry/checker_kind.h"
#include "ezlift/geometry/dubins.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/meshes/checker_factory.h"
#include "ezlift/meshes/mesh_world.h"

namespace ezlift::python {

namespace {

using geometry::LiftedState;
using geometry::MotionPiece;

struct Analytic final : Checker {
  explicit Analytic(geometry::Scenario s)
      : Checker(std::move(s)), impl(scenario.zones, scenario.domain) {}
  const geometry::CollisionChecker& checker() const override { return impl; }
  int containing(const LiftedState& st) const override { return impl.zoneContaining(st); }
  geometry::AnalyticChecker impl;
};

struct Mesh final : Checker {
  Mesh(geometry::Scenario s, double max_error)
      : Checker(std::move(s)),
        world(meshes::makeMeshWorld(scenario.zones, scenario.domain, meshes::MeshWorldOptions{max_error}, "<scenario>")) {}
  const geometry::CollisionChecker& checker() const override { return *world; }
  int containing(const LiftedState& st) const override { return world->obstacleContaining(st); }
  std::unique_ptr<meshes::MeshWorld> world;  // never null
};

double turnRadiusArg(const Checker& c, const py::object& r) {
  const double v = r.is_none() ? c.scenario.vehicle.turn_radius : r.cast<double>();
  if (!(std::isfinite(v) && v >= geometry::kMinDubinsTurnRadius && v <= geometry::kMaxDubinsTurnRadius)) {
    throw InputError("<argument>", "turn_radius", "must be a finite number > 0");
  }
  return v;
}

std::vector<geometry::Turn> turnsArg(const py::object& obj, py::ssize_t n) {
  std::vector<geometry::Turn> out;
  out.reserve(static_cast<std::size_t>(n));
  bool numeric = false;
  if (!py::isinstance<py::str>(obj)) {
    py::array a = py::array::ensure(obj);
    if (!a) PyErr_Clear();
    numeric = a && (a.dtype().kind() == 'i' || a.dtype().kind() == 'f' || a.dtype().kind() == 'u');
  }
  if (numeric) {
    const auto v = realVector(obj, "turns", n);
    for (py::ssize_t i = 0; i < n; ++i) {
      const double t = v.data()[i];
      if (t == 1.0) out.push_back(geometry::Turn::Left);
      else if (t == 0.0) out.push_back(geometry::Turn::Straight);
      else if (t == -1.0) out.push_back(geometry::Turn::Right);
      else throw InputError("<argument>", "turns[" + std::to_string(i) + "]", "a turn is +1 (left), 0 (straight) or -1 (right)");
    }
    return out;
  }
  if (!py::isinstance<py::sequence>(obj) || static_cast<py::ssize_t>(py::len(obj)) != n) {
    throw InputError("<argument>", "turns", "expected " + std::to_string(n) + " turns ('L'/'S'/'R' or +1/0/-1)");
  }
  const auto seq = py::reinterpret_borrow<py::sequence>(obj);
  for (py::ssize_t i = 0; i < n; ++i) out.push_back(turnArg(seq[i], "turns[" + std::to_string(i) + "]"));
  return out;
}

const char* kStatesDoc = "(n, 3) array of (x, y, psi) -> (n,) bool array, True where the state is in a zone or outside the domain.";

}  // namespace

void bindCheckers(py::module_& m) {
  py::class_<Checker>(m, "CollisionChecker", R"doc(
The interface of ezlift's collision checkers (ezlift.AnalyticChecker, ezlift.MeshChecker).
Batch queries take numpy arrays, release the GIL and may run concurrently from several threads.
Sound: a state or motion reported free never enters a zone nor leaves the domain.)doc")
      .def_property_readonly("name", [](const Checker& c) { return c.checker().name(); }, "'analytic' or 'mesh'")
      .def_property_readonly("scenario", [](const Checker& c) { return c.scenario; }, "The scenario the checker was built for (a copy).")
      .def("in_collision", [](const Checker& c, const py::object& states) {
            const auto a = realMatrix(states, "states", 3);
            const auto r = a.unchecked<2>();
            py::array_t<bool> out(a.shape(0));
            bool* o = out.mutable_data();
            const geometry::CollisionChecker& ch = c.checker();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < r.shape(0); ++i) o[i] = !ch.checkState({r(i, 0), r(i, 1), r(i, 2)}).free;
            return out;
          }, py::arg("states"), kStatesDoc)
      .def("zone_containing", [](const Checker& c, const py::object& states) {
            const auto a = realMatrix(states, "states", 3);
            const auto r = a.unchecked<2>();
            py::array_t<std::int32_t> out(a.shape(0));
            std::int32_t* o = out.mutable_data();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < r.shape(0); ++i) o[i] = c.containing({r(i, 0), r(i, 1), r(i, 2)});
            return out;
          }, py::arg("states"), "(n, 3) states -> (n,) int32: the lowest zone index containing each state, -1 for none (domain ignored).")
      .def("pieces_in_collision", [](const Checker& c, const py::object& starts, const py::object& turns,
                                     const py::object& lengths, const py::object& turn_radius) {
            const auto a = realMatrix(starts, "starts", 3);
            const py::ssize_t n = a.shape(0);
            const auto len = realVector(lengths, "lengths", n);
            const std::vector<geometry::Turn> t = turnsArg(turns, n);
            const double radius = turnRadiusArg(c, turn_radius);
            for (py::ssize_t i = 0; i < n; ++i) {
              if (len.data()[i] < 0.0) throw InputError("<argument>", "lengths[" + std::to_string(i) + "]", "must be >= 0");
            }
            const auto r = a.unchecked<2>();
            py::array_t<bool> out(n);
            bool* o = out.mutable_data();
            const geometry::CollisionChecker& ch = c.checker();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < n; ++i) {
              const MotionPiece p{{r(i, 0), r(i, 1), r(i, 2)}, t[i], len.data()[i], radius};
              o[i] = !ch.isPieceFree(p);
            }
            return out;
          }, py::arg("starts"), py::arg("turns"), py::arg("lengths"), py::arg("turn_radius") = py::none(),
          "Motion pieces from (n, 3) start states, n turns ('L'/'S'/'R' or +1/0/-1) and n arc lengths (LU)\n"
          "-> (n,) bool, True where the piece enters a zone or leaves the domain (certified, whole piece).\n"
          "turn_radius defaults to the scenario vehicle's.")
      .def("dubins_in_collision", [](const Checker& c, const py::object& starts, const py::object& goals,
                                     const py::object& turn_radius) {
            const auto a = realMatrix(starts, "starts", 3);
            const auto b = realMatrix(goals, "goals", 3);
            if (a.shape(0) != b.shape(0)) throw InputError("<argument>", "goals", "must have as many rows as starts");
            const double radius = turnRadiusArg(c, turn_radius);
            const auto ra = a.unchecked<2>();
            const auto rb = b.unchecked<2>();
            py::array_t<bool> out(a.shape(0));
            bool* o = out.mutable_data();
            const geometry::CollisionChecker& ch = c.checker();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < ra.shape(0); ++i) {
              const auto d = geometry::shortestDubinsPath({ra(i, 0), ra(i, 1), ra(i, 2)}, {rb(i, 0), rb(i, 1), rb(i, 2)}, radius);
              bool hit = !ch.checkState(d.start).free;
              for (const auto& p : d.pieces()) {
                if (hit) break;
                hit = !ch.isPieceFree(p);
              }
              o[i] = hit;
            }
            return out;
          }, py::arg("starts"), py::arg("goals"), py::arg("turn_radius") = py::none(),
          "The shortest Dubins path of each (start, goal) row pair of two (n, 3) arrays -> (n,) bool,\n"
          "True where it enters a zone or leaves the domain (its start state and every piece checked).")
      .def("path_in_collision", [](const Checker& c, const geometry::ControlPath& path) {
            const geometry::CollisionChecker& ch = c.checker();
            py::gil_scoped_release release;
            if (!ch.checkState(path.start).free) return true;
            for (const auto& p : path.pieces()) {
              if (!ch.isPieceFree(p)) return true;
            }
            return false;
          }, py::arg("path"), "True when the ezlift.ControlPath enters a zone or leaves the domain (every piece checked).")
      .def("paths_in_collision", [](const Checker& c, const std::vector<geometry::ControlPath>& paths) {
            py::array_t<bool> out(static_cast<py::ssize_t>(paths.size()));
            bool* o = out.mutable_data();
            const geometry::CollisionChecker& ch = c.checker();
            py::gil_scoped_release release;
            for (std::size_t i = 0; i < paths.size(); ++i) {
              bool hit = !ch.checkState(paths[i].start).free;
              for (const auto& p : paths[i].pieces()) {
                if (hit) break;
                hit = !ch.isPieceFree(p);
              }
              o[i] = hit;
            }
            return out;
          }, py::arg("paths"), "A list of ezlift.ControlPath (start state + control segments) -> (n,) bool, True where the path\n"
             "enters a zone or leaves the domain (every piece checked).")
      .def("__repr__", [](const Checker& c) {
        return "<ezlift." + std::string(c.checker().name() == geometry::checkerKindName(geometry::CheckerKind::kMesh) ? "MeshChecker" : "AnalyticChecker") + " over " +
               std::to_string(c.scenario.zones.size()) + " zones>";
      });

  py::class_<Analytic, Checker>(m, "AnalyticChecker", R"doc(
The analytic checker: exact state checks and certified motion checks against the scenario's
zones and domain (`--checker analytic`). Raises ezlift.InputError for an invalid scenario.)doc")
      .def(py::init([](const geometry::Scenario& s) {
             geometry::validateScenario(s, "<scenario>");
             py::gil_scoped_release release;
             return std::make_unique<Analytic>(s);
           }),
           py::arg("scenario"));

  py::class_<Mesh, Checker>(m, "MeshChecker", R"doc(
The mesh checker (`--checker mesh`): every zone as a conservative triangle mesh (within
max_error LU of its solid) in FCL BVHs. Building it meshes every zone (the GIL is released).)doc")
      .def(py::init([](const geometry::Scenario& s, double max_error) {
             geometry::validateScenario(s, "<scenario>");  // makeMeshWorld checks max_error
             py::gil_scoped_release release;
             return std::make_unique<Mesh>(s, max_error);
           }),
           py::arg("scenario"), py::arg("max_error") = 1e-3)
      .def_property_readonly("max_error", [](const Mesh& c) { return c.world->options().max_error; }, "LU")
      .def_property_readonly("triangle_count", [](const Mesh& c) { return c.world->triangleCount(); }, "Triangles over all zone meshes.")
      .def_property_readonly("build_seconds", [](const Mesh& c) { return c.world->buildSeconds(); }, "s spent meshing and building BVHs.")
      .def_property_readonly("obstacle_count", [](const Mesh& c) { return c.world->obstacleCount(); }, "Number of meshes (one per zone).")
      .def("mesh", [](const Mesh& c, std::size_t i) {
            if (i >= c.world->obstacleCount()) throw py::index_error("obstacle index out of range");
            const auto& mesh = c.world->obstacleMesh(i);
            py::array_t<double> v({static_cast<py::ssize_t>(mesh.vertices.size()), py::ssize_t{3}});
            py::array_t<std::int32_t> f({static_cast<py::ssize_t>(mesh.triangles.size()), py::ssize_t{3}});
            auto rv = v.mutable_unchecked<2>();
            auto rf = f.mutable_unchecked<2>();
            for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
              for (int j = 0; j < 3; ++j) rv(k, j) = mesh.vertices[k][j];
            }
            for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
              for (int j = 0; j < 3; ++j) rf(k, j) = mesh.triangles[k][j];
            }
            return py::make_tuple(c.world->obstacleName(i), v, f);
          }, py::arg("index"), "(name, vertices (n, 3) float64, faces (m, 3) int32) of obstacle `index` as queried.");
}

}  // namespace ezlift::python
