// Argument conversion and validation of the Python module (see bindings.h).
#include <cmath>
#include <sstream>

#include "bindings.h"

namespace ezlift::python {

namespace {

[[noreturn]] void bad(const std::string& name, const std::string& reason) {
  throw InputError("<argument>", name, reason);
}

std::string shapeText(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

py::array asNumericArray(const py::handle& obj, const std::string& name) {
  py::array a;
  try {
    a = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
    a = py::array();
  }
  if (!a) {
    PyErr_Clear();
    bad(name, "expected an array of numbers, got a " + std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    bad(name, "expected real numbers, got dtype " + std::string(py::str(a.dtype())));
  }
  return a;
}

py::array_t<double, py::array::c_style> toDoubles(const py::array& a) {
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

py::array_t<double, py::array::c_style> realMatrix(const py::handle& obj, const std::string& name, py::ssize_t cols) {
  const py::array a = asNumericArray(obj, name);
  if (a.ndim() != 2 || a.shape(1) != cols) {
    bad(name, "expected an (n, " + std::to_string(cols) + ") array, got shape " + shapeText(a));
  }
  auto d = toDoubles(a);
  const double* p = d.data();
  const py::ssize_t n = d.shape(0);
  py::ssize_t bad_row = -1;
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n * cols; ++i) {
      if (!std::isfinite(p[i])) {
        bad_row = i / cols;
        break;
      }
    }
  }
  if (bad_row >= 0) {
    std::ostringstream os;
    os.precision(17);
    os << "row " << bad_row << " is not finite (";
    for (py::ssize_t c = 0; c < cols; ++c) os << (c ? ", " : "") << p[bad_row * cols + c];
    os << ")";
    bad(name, os.str());
  }
  return d;
}

py::array_t<double, py::array::c_style> realVector(const py::handle& obj, const std::string& name, py::ssize_t n) {
  const py::array a = asNumericArray(obj, name);
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n)) {
    bad(name, (n >= 0 ? "expected " + std::to_string(n) + " numbers" : std::string("expected a 1-D array")) +
                  ", got shape " + shapeText(a));
  }
  auto d = toDoubles(a);
  for (py::ssize_t i = 0; i < d.shape(0); ++i) {
    if (!std::isfinite(d.data()[i])) bad(name, "entry " + std::to_string(i) + " is not finite");
  }
  return d;
}

geometry::LiftedState stateArg(const py::handle& obj, const std::string& name) {
  const auto v = realVector(obj, name, 3);
  return {v.data()[0], v.data()[1], v.data()[2]};
}

Eigen::Vector2d pointArg(const py::handle& obj, const std::string& name) {
  const auto v = realVector(obj, name, 2);
  return {v.data()[0], v.data()[1]};
}

double finiteArg(double value, const std::string& name) {
  if (!std::isfinite(value)) bad(name, "must be a finite number");
  return value;
}

geometry::Turn turnArg(const py::handle& obj, const std::string& name) {
  if (py::isinstance<py::str>(obj)) {
    const std::string s = obj.cast<std::string>();
    if (s == "L") return geometry::Turn::Left;
    if (s == "S") return geometry::Turn::Straight;
    if (s == "R") return geometry::Turn::Right;
    bad(name, "a turn is 'L', 'S' or 'R' (or +1, 0, -1), got '" + s + "'");
  }
  if (py::isinstance<py::int_>(obj) && !py::isinstance<py::bool_>(obj)) {
    const long v = obj.cast<long>();
    if (v == 1) return geometry::Turn::Left;
    if (v == 0) return geometry::Turn::Straight;
    if (v == -1) return geometry::Turn::Right;
  }
  bad(name, "a turn is 'L', 'S' or 'R' (or +1, 0, -1), got " + std::string(py::repr(obj)));
}

std::vector<geometry::ControlSegment> segmentsArg(const py::handle& obj, const std::string& name) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj)) {
    bad(name, "expected a sequence of (turn, length) pairs");
  }
  std::vector<geometry::ControlSegment> out;
  const auto seq = py::reinterpret_borrow<py::sequence>(obj);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string field = name + "[" + std::to_string(i) + "]";
    const py::object item = seq[i];
    if (!py::isinstance<py::sequence>(item) || py::isinstance<py::str>(item) || py::len(item) != 2) {
      bad(field, "expected a (turn, length) pair, got " + std::string(py::repr(item)));
    }
    const auto pair = py::reinterpret_borrow<py::sequence>(item);
    geometry::ControlSegment s;
    s.turn = turnArg(pair[0], field);
    double length = 0.0;
    try {
      length = pair[1].cast<double>();
    } catch (const py::cast_error&) {
      bad(field, "the length must be a number, got " + std::string(py::repr(pair[1])));
    }
    if (!std::isfinite(length) || length < 0.0) bad(field, "the length must be finite and >= 0");
    s.length = length;
    out.push_back(s);
  }
  return out;
}

py::tuple stateTuple(const geometry::LiftedState& s) { return py::make_tuple(s.x, s.y, s.psi); }

py::array_t<double> statesArray(const std::vector<geometry::LiftedState>& states) {
  py::array_t<double> out({static_cast<py::ssize_t>(states.size()), py::ssize_t{3}});
  auto r = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < states.size(); ++i) {
    r(i, 0) = states[i].x;
    r(i, 1) = states[i].y;
    r(i, 2) = states[i].psi;
  }
  return out;
}

std::string pathArg(const py::handle& obj, const std::string& name) {
  try {
    const py::object fs = py::module_::import("os").attr("fspath")(obj);
    if (py::isinstance<py::str>(fs)) return fs.cast<std::string>();
  } catch (const py::error_already_set&) {
  }
  bad(name, "expected a file name (str or os.PathLike), got " + std::string(py::repr(obj)));
}

std::string turnString(geometry::Turn turn) { return std::string(1, geometry::turnLetter(turn)); }

}  // namespace ezlift::python
