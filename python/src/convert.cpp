// JSON trees to Python objects, override mappings to `--set` strings, and the exceptions.
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "bindings.hpp"
#include "visforce/config.hpp"
#include "visforce/io/file_error.hpp"
#include "visforce/io/scenario_file.hpp"
#if VISFORCE_HAS_VISION
#include "visforce/vision/gl_context.hpp"
#endif

namespace visforce::python {

#if !VISFORCE_HAS_VISION
// The package has visforce.RenderingUnavailable in every build; without the vision layer nothing
// raises it (run_scenario refuses camera.source = rendered first), and this stands in for its type.
class RenderingUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
#endif

namespace {

// A Python value as YAML flow text, for an override's VALUE: numbers as Python's repr (the shortest
// text that reads back to the same double; inf and nan as YAML's .inf and .nan, so that the schema's
// rule refuses them by name rather than a JSON writer turning them into null), str elements
// quoted, numpy scalars and arrays through tolist().
std::string to_yaml(const py::handle& v) {
  if (v.is_none()) return "null";
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isnan(x)) return ".nan";
    if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
    return py::repr(py::float_(x)).cast<std::string>();
  }
  if (py::isinstance<py::str>(v)) return nlohmann::json(v.cast<std::string>()).dump();
  if (py::hasattr(v, "tolist")) return to_yaml(v.attr("tolist")());
  if (py::isinstance<py::dict>(v)) {
    std::string out = "{";
    for (const auto& kv : v.cast<py::dict>()) {
      out += (out.size() > 1 ? ", " : "") + nlohmann::json(py::str(kv.first).cast<std::string>()).dump() + ": " +
             to_yaml(kv.second);
    }
    return out + "}";
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (const auto& e : v) out += (out.size() > 1 ? ", " : "") + to_yaml(e);
    return out + "]";
  }
  throw py::type_error("an override's value must be a number, bool, str, None, or a list or dict of them, not " +
                       py::str(py::type::of(v).attr("__name__")).cast<std::string>());
}

}  // namespace

py::object to_python(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& e : j) out.append(to_python(e));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, e] : j.items()) out[py::str(k)] = to_python(e);
      return out;
    }
    default: return py::none();  // binary and discarded values never occur in visforce's trees
  }
}

std::vector<std::string> override_strings(const py::handle& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& kv : overrides.cast<py::dict>()) {
      if (!py::isinstance<py::str>(kv.first)) throw py::type_error("an override's key must be a str such as \"controller.K_p\"");
      const std::string key = kv.first.cast<std::string>();
      const py::handle v = kv.second;
      out.push_back(key + "=" + (py::isinstance<py::str>(v) ? v.cast<std::string>() : to_yaml(v)));
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides)) {
    throw py::type_error("overrides must be a dict {key: value} or a list of \"KEY=VALUE\" strings, not one str");
  }
  for (const auto& e : overrides) {
    if (!py::isinstance<py::str>(e)) throw py::type_error("an override in a list must be a \"KEY=VALUE\" str");
    out.push_back(e.cast<std::string>());
  }
  return out;
}

void bind_errors(py::module_& m) {
  // Kept for the interpreter's lifetime: a static py::object would be released after it ends.
  static PyObject* scenario_error =
      py::exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError).release().ptr();
  static PyObject* rendering_unavailable =
      py::exception<RenderingUnavailable>(m, "RenderingUnavailable", PyExc_RuntimeError).release().ptr();
  py::handle(scenario_error).attr("__doc__") =
      "A scenario (or sweep file) that breaks the schema's rules: a ValueError whose message lists every problem, "
      "one per line, in the command line's words, each naming the key, the value and the rule; `problems` holds "
      "them as a list.";
  py::handle(rendering_unavailable).attr("__doc__") =
      "camera.source: rendered, and no OpenGL context could be made: the message names what is missing and what "
      "to install or set (VISFORCE_GL=osmesa).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      // The message lists every problem, one per line, as the command line prints them; `problems`
      // holds them as a list.
      std::string text;
      for (const auto& problem : e.problems()) text += (text.empty() ? "" : "\n") + problem;
      py::object error = py::reinterpret_borrow<py::object>(scenario_error)(text.empty() ? e.what() : text);
      py::list problems;
      for (const auto& problem : e.problems()) problems.append(problem);
      error.attr("problems") = problems;
      PyErr_SetObject(scenario_error, error.ptr());
    } catch (const RenderingUnavailable& e) {
      PyErr_SetString(rendering_unavailable, e.what());
    } catch (const FileError& e) {
      // The machine failed to write (a full disk, a size limit): Python's OSError as open() raises it,
      // errno, its text and the file meant; a failure without an errno (ffmpeg's) with the message.
      const py::handle os_error(PyExc_OSError);
      const py::object error = e.error() ? os_error(e.error(), std::strerror(e.error()), e.path().string())
                                         : os_error(e.what());
      PyErr_SetObject(PyExc_OSError, error.ptr());
    }
  });
}

}  // namespace visforce::python
