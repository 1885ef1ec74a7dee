// JSON trees to Python objects, override mappings to `--set` strings, and the exceptions.
#include <stdexcept>

#include "bindings.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/vision/gl_context.hpp"

namespace visforce::python {
namespace {

nlohmann::ordered_json to_json(const py::handle& value);

// A Python value as JSON, for the text of an override; numpy scalars and arrays through tolist().
nlohmann::ordered_json to_json(const py::handle& v) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<long long>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "tolist")) return to_json(v.attr("tolist")());
  if (py::isinstance<py::dict>(v)) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const auto& kv : v.cast<py::dict>()) j[py::str(kv.first).cast<std::string>()] = to_json(kv.second);
    return j;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& e : v) j.push_back(to_json(e));
    return j;
  }
  throw py::type_error("an override's value must be a number, bool, str, None, or a list or dict of them, not " +
                       py::str(py::type::of(v)).cast<std::string>());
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
      out.push_back(key + "=" + (py::isinstance<py::str>(v) ? v.cast<std::string>() : to_json(v).dump()));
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
    }
  });
}

}  // namespace visforce::python
