// The compiled part of the `ezlift` Python package (ezlift._ezlift); python/ezlift/__init__.py
// re-exports it. See docs/python.md.
#include <ompl/util/Console.h>

#include "bindings.h"
#include "ezlift/meshes/triangle_mesh.h"

namespace py = pybind11;

PYBIND11_MODULE(_ezlift, m) {
  m.doc() = "ezlift: collision geometry and planning around dynamic engagement zones (compiled core).";
  // As the command line: OMPL's informational messages off (errors still shown).
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  // ezlift.InputError(ValueError): bad input, "FILE: FIELD: REASON", with .file/.field/.reason.
  static py::exception<ezlift::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() = "Bad input (a file, a field, an argument): str(e) is the library's one-line "
                      "'FILE: FIELD: REASON'; e.file, e.field and e.reason hold the parts.";
  // ezlift.MeshError(ValueError): a mesh that is not a valid closed solid, or a failed mesh build.
  static py::exception<ezlift::meshes::MeshError> mesh_error(m, "MeshError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ezlift::InputError& e) {
      py::object err = py::handle(input_error.ptr())(e.what());
      err.attr("file") = e.file();
      err.attr("field") = e.field();
      err.attr("reason") = e.reason();
      PyErr_SetObject(input_error.ptr(), err.ptr());
    } catch (const ezlift::meshes::MeshError& e) {
      PyErr_SetString(mesh_error.ptr(), e.what());
    }
  });

  ezlift::python::bindScenario(m);
  ezlift::python::bindDubins(m);
  ezlift::python::bindCheckers(m);
  ezlift::python::bindMeshes(m);
  ezlift::python::bindPlanning(m);
  ezlift::python::bindMonteCarlo(m);
  ezlift::python::bindRiskSweep(m);
}
