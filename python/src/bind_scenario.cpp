// Scenarios, zones, domains, vehicles and goals; reading, writing and generating scenarios.
// Zones are bound through the model-independent RangeModel interface and the JSON reader and
// writer, so a new range model (scenario_io.h) needs no change here.
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ezlift/geometry/default_scenario.h"
#include "ezlift/geometry/scenario_generator.h"
#include "ezlift/geometry/scenario_io.h"
#include "ezlift/io/strict_json.h"

namespace ezlift::python {

namespace {

using geometry::Domain;
using geometry::EngagementZone;
using geometry::Goal;
using geometry::Scenario;
using geometry::Vehicle;

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// A valid scenario around one zone, so that the reader and writer handle the zone alone.
Scenario holder(const EngagementZone& zone) {
  Scenario s;
  s.zones = {zone};
  return s;
}

// The zone's JSON object as scenarioToJson writes it (center, model and the model's fields).
nlohmann::json zoneJson(const EngagementZone& zone) {
  return nlohmann::json::parse(geometry::scenarioToJson(holder(zone))).at("zones").at(0);
}

// A zone from its JSON object, through the scenario reader (every model it knows).
EngagementZone zoneFromJson(const std::string& zone_text, const std::string& source) {
  // The zone's own syntax first, so that positions in the message are the zone text's.
  try {
    if (!nlohmann::json::parse(zone_text).is_object()) throw InputError(source, "zone", "expected a JSON object");
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(source, "zone", "invalid JSON at byte " + std::to_string(e.byte));
  } catch (const nlohmann::json::exception&) {
    // Valid syntax the strict reader refuses (a number beyond a double escaped as nlohmann's
    // out_of_range): its InputError names the field, within the zone.
    try {
      (void)io::parseStrictJson(zone_text, source);
    } catch (const InputError& e) {
      const std::string& f = e.field();
      throw InputError(e.file(), f.empty() || f == "(root)" || f == "(json)" ? "zone" : f.front() == '[' ? "zone" + f : "zone." + f, e.reason());
    }
    throw InputError(source, "zone", "invalid JSON");
  }
  const std::string text =
      R"({"domain": {"x": [0, 1], "y": [0, 1]}, "vehicle": {"speed": 1, "turn_radius": 0.1}, )"
      R"("start": [0, 0, 0], "goal": [1, 1, 0], "zones": [)" + zone_text + "]}";
  try {
    return geometry::parseScenario(text, source).zones.at(0);
  } catch (const InputError& e) {
    std::string field = e.field();
    if (field.rfind("zones[0]", 0) == 0) field = "zone" + field.substr(8);
    throw InputError(e.file(), field, e.reason());
  }
}

py::object pyJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }
std::string jsonText(const py::handle& obj) {
  return py::module_::import("json").attr("dumps")(obj, py::arg("allow_nan") = false).cast<std::string>();
}

Domain domainFromPy(const py::handle& obj) {
  if (py::isinstance<Domain>(obj)) return obj.cast<Domain>();
  throw InputError("<argument>", "domain", "expected an ezlift.Domain");
}

}  // namespace

void bindScenario(py::module_& m) {
  py::class_<Domain>(m, "Domain", "The closed operating rectangle [x_min, x_max] x [y_min, y_max] (LU).")
      .def(py::init([](double x_min, double x_max, double y_min, double y_max) {
             return Domain{x_min, x_max, y_min, y_max};
           }),
           py::arg("x_min") = 0.0, py::arg("x_max") = 1.0, py::arg("y_min") = 0.0, py::arg("y_max") = 1.0)
      .def_readwrite("x_min", &Domain::x_min, "LU")
      .def_readwrite("x_max", &Domain::x_max, "LU")
      .def_readwrite("y_min", &Domain::y_min, "LU")
      .def_readwrite("y_max", &Domain::y_max, "LU")
      .def_property_readonly("width", &Domain::width, "x_max - x_min (LU)")
      .def_property_readonly("height", &Domain::height, "y_max - y_min (LU)")
      .def("contains", [](const Domain& d, double x, double y) { return d.contains(x, y); }, py::arg("x"), py::arg("y"),
           "True iff (x, y) lies in the closed rectangle.")
      .def("__repr__", [](const Domain& d) {
        return "Domain(x_min=" + num(d.x_min) + ", x_max=" + num(d.x_max) + ", y_min=" + num(d.y_min) +
               ", y_max=" + num(d.y_max) + ")";
      });

  py::class_<Vehicle>(m, "Vehicle", "Constant-speed Dubins vehicle: speed (LU/TU) and minimum turn radius (LU).")
      .def(py::init([](double speed, double turn_radius) { return Vehicle{speed, turn_radius}; }),
           py::arg("speed") = 1.0, py::arg("turn_radius") = 0.1)
      .def_readwrite("speed", &Vehicle::speed, "LU/TU, > 0")
      .def_readwrite("turn_radius", &Vehicle::turn_radius, "LU, > 0")
      .def("__repr__", [](const Vehicle& v) {
        return "Vehicle(speed=" + num(v.speed) + ", turn_radius=" + num(v.turn_radius) + ")";
      });

  py::class_<Goal>(m, "Goal", "The goal position (LU) and heading (rad; None = free terminal heading).")
      .def(py::init([](const py::object& position, std::optional<double> heading) {
             Goal g;
             g.position = pointArg(position, "position");
             g.heading = heading;
             return g;
           }),
           py::arg("position") = py::make_tuple(1.0, 1.0), py::arg("heading") = 0.0)
      .def_property(
          "position", [](const Goal& g) { return py::make_tuple(g.position.x(), g.position.y()); },
          [](Goal& g, const py::object& p) { g.position = pointArg(p, "position"); }, "(x, y) in LU")
      .def_readwrite("heading", &Goal::heading, "rad, or None for a free terminal heading")
      .def("__repr__", [](const Goal& g) {
        return "Goal(position=(" + num(g.position.x()) + ", " + num(g.position.y()) + "), heading=" +
               (g.heading ? num(*g.heading) : std::string("None")) + ")";
      });

  py::class_<EngagementZone>(m, "Zone", R"doc(
An engagement zone: a centre and a heading-dependent range model rho(alpha), alpha = psi - lambda.

Zone(center, model="cardioid", **parameters) builds one through the scenario reader, e.g.
Zone((0.5, 0.5), r_max=0.15, r_min=0.0); any model the reader knows works, with its own fields.
.parameters holds the model's fields as the scenario file writes them.)doc")
      .def(py::init([](const py::object& center, const std::string& model, const py::kwargs& parameters) {
             const Eigen::Vector2d c = pointArg(center, "center");
             py::dict d;
             d["center"] = py::make_tuple(c.x(), c.y());
             d["model"] = model;
             for (const auto& kv : parameters) d[kv.first] = kv.second;
             return zoneFromJson(jsonText(d), "<argument>");
           }),
           py::arg("center"), py::arg("model") = "cardioid")
      .def_static("from_json", [](const py::object& obj) {
            const std::string text = py::isinstance<py::str>(obj) ? obj.cast<std::string>() : jsonText(obj);
            return zoneFromJson(text, "<argument>");
          }, py::arg("zone"), "A zone from its JSON object (a dict or its text), as in a scenario file.")
      .def(py::pickle([](const EngagementZone& z) { return zoneJson(z).dump(); },
                      [](const std::string& text) { return zoneFromJson(text, "<pickle>"); }))
      .def("to_json", [](const EngagementZone& z) { return zoneJson(z).dump(); },
           "The zone's JSON object as a scenario file holds it (text).")
      .def_property_readonly("model", [](const EngagementZone& z) { return z.range().name(); },
                             "Name of the range model, e.g. 'cardioid'.")
      .def_property_readonly("parameters", [](const EngagementZone& z) {
            nlohmann::json j = zoneJson(z);
            j.erase("center");
            j.erase("model");
            return pyJson(j.dump());
          }, "The model's fields as the scenario file writes them (a dict, e.g. {'r_max': 0.15, 'r_min': 0.0}).")
      .def_property_readonly("center", [](const EngagementZone& z) { return py::make_tuple(z.center().x(), z.center().y()); },
                             "(x, y) in LU")
      .def_property_readonly("max_range", &EngagementZone::maxRange, "sup rho (LU): radius of the conservative disc")
      .def_property_readonly("min_range", [](const EngagementZone& z) { return z.range().minRange(); }, "inf rho (LU)")
      .def("range", [](const EngagementZone& z, const py::object& alpha) -> py::object {
            if (py::isinstance<py::float_>(alpha) || (py::isinstance<py::int_>(alpha) && !py::isinstance<py::bool_>(alpha))) {
              return py::float_(z.range().range(alpha.cast<double>()));
            }
            py::array a = py::array::ensure(alpha);
            if (!a || (a.dtype().kind() != 'f' && a.dtype().kind() != 'i' && a.dtype().kind() != 'u')) {
              PyErr_Clear();
              throw InputError("<argument>", "alpha", "expected a number or an array of real numbers");
            }
            auto in = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
            py::array_t<double> out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
            const double* p = in.data();
            double* o = out.mutable_data();
            for (py::ssize_t i = 0; i < in.size(); ++i) o[i] = z.range().range(p[i]);
            return std::move(out);
          }, py::arg("alpha"), "rho(alpha) in LU for relative angles alpha = psi - lambda (rad): a number or an array (same shape).")
      .def("constraint", [](const EngagementZone& z, const py::object& states) {
            const auto a = realMatrix(states, "states", 3);
            const auto r = a.unchecked<2>();
            py::array_t<double> out(a.shape(0));
            auto o = out.mutable_unchecked<1>();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < r.shape(0); ++i) o(i) = z.constraint({r(i, 0), r(i, 1), r(i, 2)});
            return out;
          }, py::arg("states"), "g = rho(psi - lambda) - d (LU) for each state of an (n, 3) array: threatened iff g >= 0.")
      .def("contains", [](const EngagementZone& z, const py::object& states) {
            const auto a = realMatrix(states, "states", 3);
            const auto r = a.unchecked<2>();
            py::array_t<bool> out(a.shape(0));
            auto o = out.mutable_unchecked<1>();
            py::gil_scoped_release release;
            for (py::ssize_t i = 0; i < r.shape(0); ++i) o(i) = z.contains({r(i, 0), r(i, 1), r(i, 2)});
            return out;
          }, py::arg("states"), "True for each state of an (n, 3) array inside the zone's closed solid.")
      .def("__repr__", [](const EngagementZone& z) {
        std::string s = "Zone(center=(" + num(z.center().x()) + ", " + num(z.center().y()) + "), model='" + z.range().name() + "'";
        try {
          nlohmann::json j = zoneJson(z);
          for (const auto& [k, v] : j.items()) {
            if (k != "center" && k != "model") s += ", " + k + "=" + v.dump();
          }
        } catch (const std::exception&) {
        }
        return s + ")";
      });

  py::class_<Scenario>(m, "Scenario", R"doc(
A planning scenario: domain, vehicle, start state, goal and engagement zones (lengths in LU,
angles in rad). Fields are plain values; zones is a list (assign a new list to change it).
Scenario.from_json / load_scenario validate; save / to_json write the scenario file format.)doc")
      .def(py::init([](const py::object& domain, const Vehicle& vehicle, const py::object& start, const Goal& goal,
                       const std::vector<EngagementZone>& zones) {
             Scenario s;
             if (!domain.is_none()) s.domain = domainFromPy(domain);
             s.vehicle = vehicle;
             s.start = stateArg(start, "start");
             s.goal = goal;
             s.zones = zones;
             return s;
           }),
           py::arg("domain") = py::none(), py::arg("vehicle") = Vehicle{}, py::arg("start") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("goal") = Goal{}, py::arg("zones") = std::vector<EngagementZone>{})
      .def_readwrite("domain", &Scenario::domain, "The closed operating rectangle (ezlift.Domain).")
      .def_readwrite("vehicle", &Scenario::vehicle, "Speed and turn radius (ezlift.Vehicle).")
      .def_readwrite("goal", &Scenario::goal, "Goal position and heading (ezlift.Goal).")
      .def_property(
          "start", [](const Scenario& s) { return stateTuple(s.start); },
          [](Scenario& s, const py::object& v) { s.start = stateArg(v, "start"); }, "(x, y, psi): LU, LU, rad")
      .def_readwrite("zones", &Scenario::zones, "The engagement zones (a list of ezlift.Zone; a copy).")
      .def("validate", [](const Scenario& s) { geometry::validateScenario(s, "<scenario>"); },
           "Raises ezlift.InputError unless the scenario satisfies the scenario file's rules.")
      .def("to_json", &geometry::scenarioToJson, "The scenario file text (reads back bit for bit).")
      .def_static("from_json", [](const std::string& text, const std::string& source) { return geometry::parseScenario(text, source); },
                  py::arg("text"), py::arg("source") = "<string>",
                  "Parses and validates scenario JSON text; `source` names it in error messages.")
      .def("save", [](const Scenario& s, const py::object& path) {
            const std::string p = pathArg(path, "path");
            py::gil_scoped_release release;
            geometry::saveScenario(s, p);
          }, py::arg("path"), "Writes the scenario file atomically (as `ezlift generate --output`).")
      .def(py::pickle([](const Scenario& s) { return geometry::scenarioToJson(s); },
                      [](const std::string& text) { return geometry::parseScenario(text, "<pickle>"); }))
      .def("__copy__", [](const Scenario& s) { return s; })
      .def("__deepcopy__", [](const Scenario& s, py::dict) { return s; }, py::arg("memo"))
      .def("__repr__", [](const Scenario& s) {
        return "Scenario(zones=" + std::to_string(s.zones.size()) + ", domain=[" + num(s.domain.x_min) + ", " +
               num(s.domain.x_max) + "]x[" + num(s.domain.y_min) + ", " + num(s.domain.y_max) + "], start=(" +
               num(s.start.x) + ", " + num(s.start.y) + ", " + num(s.start.psi) + "), goal=(" + num(s.goal.position.x()) +
               ", " + num(s.goal.position.y()) + ", " + (s.goal.heading ? num(*s.goal.heading) : std::string("None")) +
               "), speed=" + num(s.vehicle.speed) + ", turn_radius=" + num(s.vehicle.turn_radius) + ")";
      });

  m.def("load_scenario", [](const py::object& path) {
        const std::string p = pathArg(path, "path");
        py::gil_scoped_release release;
        return geometry::loadScenario(p);
      }, py::arg("path"), "Reads and validates a scenario file (ezlift.InputError 'FILE: FIELD: REASON' otherwise).");
  m.def("default_scenario", &geometry::defaultScenario,
        "The built-in scenario (16 cardioid zones on the unit square; `ezlift plan` without --scenario).");
  m.def("generate", [](int zones, std::uint64_t seed, double r_max, double r_min, double gaussian_sigma,
                       const py::object& domain, const py::object& vehicle, const py::object& start,
                       const py::object& goal, bool reject_start_goal_inside) {
        geometry::GeneratorOptions o;
        o.zones = zones;
        o.seed = seed;
        o.r_max = r_max;
        o.r_min = r_min;
        o.gaussian_sigma = gaussian_sigma;
        if (!domain.is_none()) o.domain = domainFromPy(domain);
        if (!vehicle.is_none()) o.vehicle = vehicle.cast<Vehicle>();
        if (!start.is_none()) o.start = stateArg(start, "start");
        if (!goal.is_none()) o.goal = goal.cast<Goal>();
        o.reject_start_goal_inside = reject_start_goal_inside;
        py::gil_scoped_release release;
        return geometry::generateScenario(o);
      },
      py::arg("zones") = 16, py::arg("seed") = 1, py::arg("r_max") = 0.15, py::arg("r_min") = 0.0,
      py::arg("gaussian_sigma") = 0.2, py::arg("domain") = py::none(), py::arg("vehicle") = py::none(),
      py::arg("start") = py::none(), py::arg("goal") = py::none(), py::arg("reject_start_goal_inside") = true,
      "A random scenario by the Monte Carlo protocol (scenario_generator.h; `ezlift generate --zones N --seed S`).\n"
      "Bit-for-bit reproducible from its options on every machine.");
}

}  // namespace ezlift::python
