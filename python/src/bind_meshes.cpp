// Zone meshes as numpy arrays, and mesh export as `ezlift mesh` / `plan --mesh-output` write it.
#include <cmath>

#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/meshes/mesh_io.h"
#include "ezlift/meshes/zone_meshes.h"
#include "ezlift/planner/plan.h"

namespace ezlift::python {

namespace {

double maxErrorArg(double max_error) {
  if (!std::isfinite(max_error) || max_error <= 0.0) throw InputError("<argument>", "max_error", "must be a finite number > 0");
  return max_error;
}

py::tuple meshTuple(const meshes::NamedMesh& m) {
  py::array_t<double> v({static_cast<py::ssize_t>(m.mesh.vertices.size()), py::ssize_t{3}});
  py::array_t<std::int32_t> f({static_cast<py::ssize_t>(m.mesh.triangles.size()), py::ssize_t{3}});
  auto rv = v.mutable_unchecked<2>();
  auto rf = f.mutable_unchecked<2>();
  for (std::size_t k = 0; k < m.mesh.vertices.size(); ++k) {
    for (int j = 0; j < 3; ++j) rv(k, j) = m.mesh.vertices[k][j];
  }
  for (std::size_t k = 0; k < m.mesh.triangles.size(); ++k) {
    for (int j = 0; j < 3; ++j) rf(k, j) = m.mesh.triangles[k][j];
  }
  return py::make_tuple(m.name, v, f);
}

}  // namespace

void bindMeshes(py::module_& m) {
  m.def("_mesh_zones", [](const geometry::Scenario& scenario, double max_error) {
        maxErrorArg(max_error);
        meshes::requireMeshableZones(scenario.zones, {max_error}, "<scenario>");
        std::vector<meshes::NamedMesh> all;
        {
          py::gil_scoped_release release;
          all = meshes::meshZones(scenario.zones, {max_error});
        }
        py::list out;
        for (const auto& nm : all) out.append(meshTuple(nm));
        return out;
      }, py::arg("scenario"), py::arg("max_error") = 1e-3);

  m.def("_export_mesh", [](const py::object& output, const geometry::Scenario& scenario, double max_error,
                           const std::vector<py::object>& obstacles, const py::object& path) {
        const std::string out = pathArg(output, "output");
        maxErrorArg(max_error);
        (void)meshes::checkMeshOutput(out, "output");
        std::vector<std::string> files;
        for (std::size_t i = 0; i < obstacles.size(); ++i) files.push_back(pathArg(obstacles[i], "obstacles[" + std::to_string(i) + "]"));
        std::optional<meshes::PathGeometry> g;
        if (!path.is_none()) {
          if (!py::isinstance<geometry::ControlPath>(path)) throw InputError("<argument>", "path", "expected an ezlift.ControlPath");
          const auto c = path.cast<geometry::ControlPath>();
          if (!c.segments.empty()) {
            meshes::PathGeometry pg;
            for (const auto& s : c.sample(0.005)) pg.points.emplace_back(s.x, s.y, s.psi);  // as `plan --mesh-output`
            g = pg;
          }
        }
        meshes::requireMeshableZones(scenario.zones, {max_error}, "<scenario>");
        py::gil_scoped_release release;
        std::vector<meshes::NamedMesh> imported;
        for (const auto& f : files) {
          for (auto& nm : meshes::importMeshes(f)) imported.push_back(std::move(nm));
        }
        std::vector<meshes::NamedMesh> all = meshes::meshZones(scenario.zones, {max_error});
        // Named as `ezlift mesh --obstacle` names them.
        for (std::size_t i = 0; i < imported.size(); ++i) {
          auto& nm = imported[i];
          nm.name = "obstacle_" + std::to_string(i) + (nm.name.empty() ? "" : "_" + nm.name);
          all.push_back(std::move(nm));
        }
        meshes::exportMeshes(out, all, g);
      }, py::arg("output"), py::arg("scenario"), py::arg("max_error"), py::arg("obstacles"), py::arg("path"));

  m.def("_import_meshes", [](const py::object& file) {
        const std::string f = pathArg(file, "path");
        std::vector<meshes::NamedMesh> all;
        {
          py::gil_scoped_release release;
          all = meshes::importMeshes(f);
        }
        py::list out;
        for (const auto& nm : all) out.append(meshTuple(nm));
        return out;
      }, py::arg("path"));
}

}  // namespace ezlift::python
