// The building blocks' argument conversions (blocks_args.hpp). The common cases (a float64 array
// of shape (2,), a list or tuple of two floats or ints) are read without any Python call; anything
// else goes through numpy.asarray, whose dtype and shape decide between TypeError and ValueError.
#include "blocks_args.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "visforce/io/scenario_file.hpp"

namespace visforce::python {
namespace {

namespace npy = py::detail;

const char* const kVectorForm = "a numpy array of shape (2,) of a real dtype, or a list or tuple of 2 numbers";

std::string repr_of(py::handle h) { return py::repr(h).cast<std::string>(); }
std::string type_name(py::handle h) { return py::str(py::type::of(h).attr("__qualname__")).cast<std::string>(); }

Vec2 finite(const Vec2& v, const char* name) {
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(v[i])) {
      throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] = " + repr_of(py::float_(v[i])) +
                            ": must be finite");
    }
  }
  return v;
}

bool is_bool(py::handle h) {
  if (PyBool_Check(h.ptr())) return true;
  static const py::handle numpy_bool = py::object(py::module_::import("numpy").attr("bool_")).release();
  return PyObject_IsInstance(h.ptr(), numpy_bool.ptr()) == 1;
}

// A native-endian float64 array of shape (2,), any strides: read in place.
bool read_float64_array(py::handle h, Vec2& out) {
  const auto& api = npy::npy_api::get();
  if (!api.PyArray_Check_(h.ptr())) return false;
  const auto* a = npy::array_proxy(h.ptr());
  const auto* d = npy::array_descriptor_proxy(a->descr);
  if (d->type_num != npy::npy_api::NPY_DOUBLE_ || d->byteorder == '>' || a->nd != 1 || a->dimensions[0] != 2) {
    return false;
  }
  std::memcpy(&out[0], a->data, sizeof(double));  // memcpy: the data need not be aligned
  std::memcpy(&out[1], a->data + a->strides[0], sizeof(double));
  return true;
}

// A list or tuple of exactly two Python floats or ints (not bools).
bool read_number_pair(py::handle h, const char* name, Vec2& out) {
  PyObject* o = h.ptr();
  PyObject* items[2];
  if (PyList_CheckExact(o) && PyList_GET_SIZE(o) == 2) {
    items[0] = PyList_GET_ITEM(o, 0);
    items[1] = PyList_GET_ITEM(o, 1);
  } else if (PyTuple_CheckExact(o) && PyTuple_GET_SIZE(o) == 2) {
    items[0] = PyTuple_GET_ITEM(o, 0);
    items[1] = PyTuple_GET_ITEM(o, 1);
  } else {
    return false;
  }
  for (int i = 0; i < 2; ++i) {
    if (PyFloat_Check(items[i])) {  // numpy.float64 is a float too
      out[i] = PyFloat_AS_DOUBLE(items[i]);
    } else if (PyLong_CheckExact(items[i])) {
      out[i] = PyLong_AsDouble(items[i]);
      if (out[i] == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        throw py::value_error(std::string(name) + "[" + std::to_string(i) + "]: an int too large for a float");
      }
    } else {
      return false;
    }
  }
  return true;
}

// Whatever numpy.asarray makes of `h`, with the dtype and shape checked, as float64.
py::array as_real_array(py::handle h, const char* name, const char* expected) {
  if (h.is_none()) throw py::type_error(std::string(name) + ": None given, " + expected + " needed");
  if (PyUnicode_Check(h.ptr()) || PyBytes_Check(h.ptr())) {
    throw py::type_error(std::string(name) + ": " + type_name(h) + " " + repr_of(h) + " given, " + expected +
                         " needed");
  }
  static const py::handle asarray = py::object(py::module_::import("numpy").attr("asarray")).release();
  py::array a;
  try {
    a = py::reinterpret_steal<py::array>(PyObject_CallOneArg(asarray.ptr(), h.ptr()));
    if (!a) throw py::error_already_set();
  } catch (py::error_already_set& e) {
    // A ragged nesting, or an object numpy cannot read; any other error is the object's own.
    if (!e.matches(PyExc_ValueError)) throw;
    throw py::value_error(std::string(name) + ": " + type_name(h) + " cannot be read as " + expected + " (" +
                          e.what() + ")");
  }
  const char kind = npy::array_descriptor_proxy(npy::array_proxy(a.ptr())->descr)->kind;
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    const std::string dtype = py::str(a.dtype()).cast<std::string>();
    const std::string what = npy::npy_api::get().PyArray_Check_(h.ptr())
                                 ? "an array of dtype " + dtype
                                 : "a " + type_name(h) + " (numpy reads it as dtype " + dtype + ")";
    throw py::type_error(std::string(name) + ": " + what + " given, " + expected + " needed");
  }
  return a;
}

}  // namespace

Vec2 to_vec2(py::handle h, const char* name) {
  Vec2 v;
  if (read_float64_array(h, v) || read_number_pair(h, name, v)) return finite(v, name);
  if ((PyList_Check(h.ptr()) || PyTuple_Check(h.ptr()))) {
    // numpy would turn a bool into 0 or 1 next to a float; a bool is not a coordinate.
    for (const py::handle item : h) {
      if (is_bool(item)) {
        throw py::type_error(std::string(name) + ": a " + type_name(item) + " in the " + type_name(h) + ", " +
                             kVectorForm + " needed");
      }
    }
  }
  const py::array a = as_real_array(h, name, kVectorForm);
  if (a.ndim() != 1 || a.shape(0) != 2) {
    throw py::value_error(std::string(name) + ": shape " + repr_of(a.attr("shape")) + " given, shape (2,) needed (" +
                          kVectorForm + ")");
  }
  const auto f = py::array_t<double, py::array::forcecast>::ensure(a);
  if (!f) throw py::value_error(std::string(name) + ": cannot be converted to float64");
  return finite(Vec2(f.at(0), f.at(1)), name);
}

double to_real(py::handle h, const char* name) {
  double x = 0;
  PyObject* o = h.ptr();
  if (PyFloat_Check(o)) {
    x = PyFloat_AS_DOUBLE(o);
  } else if (PyLong_CheckExact(o)) {
    x = PyLong_AsDouble(o);
    if (x == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw py::value_error(std::string(name) + ": an int too large for a float");
    }
  } else {
    if (is_bool(h)) throw py::type_error(std::string(name) + ": bool " + repr_of(h) + " given, a real number needed");
    const py::array a = as_real_array(h, name, "a real number");
    if (a.ndim() != 0) {
      throw py::value_error(std::string(name) + ": shape " + repr_of(a.attr("shape")) +
                            " given, a single real number needed");
    }
    x = py::float_(a.attr("item")()).cast<double>();
  }
  if (!std::isfinite(x)) throw py::value_error(std::string(name) + " = " + repr_of(py::float_(x)) + ": must be finite");
  return x;
}

Scenario to_scenario(py::handle h, const char* name) {
  if (py::isinstance<Scenario>(h)) return h.cast<const Scenario&>();
  if (py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__")) {
    const auto path = py::module_::import("os").attr("fspath")(h);
    if (!py::isinstance<py::str>(path)) throw py::type_error(std::string(name) + ": a path must be a str, not bytes");
    return load_scenario_file(path.cast<std::string>());
  }
  throw py::type_error(std::string(name) + ": " + type_name(h) +
                       " given, a visforce.Scenario or the path of a scenario file needed (the explicit "
                       "form takes keywords only)");
}

namespace {

// A new, writeable, C-ordered float64 array; the numpy C API directly, without pybind11's shape vectors.
py::array new_array(int nd, const Py_intptr_t* dims) {
  const auto& api = npy::npy_api::get();
  PyObject* descr = api.PyArray_DescrFromType_(npy::npy_api::NPY_DOUBLE_);
  if (!descr) throw py::error_already_set();
  // PyArray_NewFromDescr steals the descriptor.
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, nd, const_cast<Py_intptr_t*>(dims), nullptr,
                                          nullptr, 0, nullptr);
  if (!a) throw py::error_already_set();
  return py::reinterpret_steal<py::array>(a);
}

double* data_of(const py::array& a) { return reinterpret_cast<double*>(npy::array_proxy(a.ptr())->data); }

}  // namespace

py::array to_array(const Vec2& v) {
  static constexpr Py_intptr_t dims[1] = {2};
  py::array a = new_array(1, dims);
  double* d = data_of(a);
  d[0] = v[0];
  d[1] = v[1];
  return a;
}

py::array to_array(const Mat2& m) {
  static constexpr Py_intptr_t dims[2] = {2, 2};
  py::array a = new_array(2, dims);
  double* d = data_of(a);
  d[0] = m(0, 0);
  d[1] = m(0, 1);
  d[2] = m(1, 0);
  d[3] = m(1, 1);
  return a;
}

}  // namespace visforce::python
