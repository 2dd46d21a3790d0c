#pragma once
// Shared helpers of the Python module (python/src): argument conversion and validation.
// Everything a binding refuses is an ezlift::InputError ("<argument>: NAME: reason"), which the
// module turns into ezlift.InputError (a ValueError).

#include <cstddef>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "ezlift/geometry/collision_checker.h"
#include "ezlift/geometry/control_path.h"
#include "ezlift/io/input_error.h"
#include "ezlift/geometry/lifted_state.h"
#include "ezlift/geometry/scenario.h"

namespace ezlift::python {

namespace py = pybind11;

/// A C-contiguous float64 array of shape (n, cols) converted from `obj` (any array-like of real
/// numbers), every entry finite. Throws InputError("<argument>", name, ...) for another shape,
/// a non-numeric, boolean or complex dtype, or a non-finite entry (naming its row).
py::array_t<double, py::array::c_style> realMatrix(const py::handle& obj, const std::string& name, py::ssize_t cols);

/// The same for a 1-D array of length n (n = -1: any length).
py::array_t<double, py::array::c_style> realVector(const py::handle& obj, const std::string& name, py::ssize_t n = -1);

/// One state (x, y, psi) from a sequence of three finite numbers.
geometry::LiftedState stateArg(const py::handle& obj, const std::string& name);

/// (x, y) from a sequence of two finite numbers.
Eigen::Vector2d pointArg(const py::handle& obj, const std::string& name);

/// A finite double (InputError otherwise).
double finiteArg(double value, const std::string& name);

/// The turn of a segment from 'L'/'S'/'R' (or +1 / 0 / -1).
geometry::Turn turnArg(const py::handle& obj, const std::string& name);

/// (turn letter, length) pairs -> segments (lengths finite and >= 0).
std::vector<geometry::ControlSegment> segmentsArg(const py::handle& obj, const std::string& name);

/// A state as a Python tuple (x, y, psi).
py::tuple stateTuple(const geometry::LiftedState& s);

/// States as an (n, 3) array.
py::array_t<double> statesArray(const std::vector<geometry::LiftedState>& states);

/// A path-like argument (str or os.PathLike) as a string.
std::string pathArg(const py::handle& obj, const std::string& name);

/// "L", "S" or "R".
std::string turnString(geometry::Turn turn);

/// A checker as Python holds it: the C++ checker plus the scenario it was built for (its
/// vehicle's turn radius is the default of the motion queries).
struct Checker {
  explicit Checker(geometry::Scenario s) : scenario(std::move(s)) {}
  virtual ~Checker() = default;
  virtual const geometry::CollisionChecker& checker() const = 0;
  /// Index of the lowest zone / obstacle containing the state, -1 when none (domain ignored).
  virtual int containing(const geometry::LiftedState& state) const = 0;
  geometry::Scenario scenario;
};

void bindScenario(py::module_& m);
void bindCheckers(py::module_& m);
void bindDubins(py::module_& m);
void bindPlanning(py::module_& m);
void bindMeshes(py::module_& m);
void bindMonteCarlo(py::module_& m);
/// _run_risk_sweep (ezlift/risk.py is the public face).
void bindRiskSweep(py::module_& m);

}  // namespace ezlift::python
