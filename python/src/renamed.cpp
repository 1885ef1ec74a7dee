// The refusal of a renamed keyword. A compiled method whose keywords were renamed is wrapped in a
// RenamedKeywords: a method descriptor that looks at the keywords' names only when there are any,
// raises TypeError naming the new one for an old one, and otherwise hands the call to the method
// as it is (vectorcall, the same arguments). pybind11's own dispatch, messages and docstring stay
// the method's. The table of old and new names is visforce/_renamed.py's.
#include <cstddef>
#include <string>

#include <structmember.h>

#include "bindings.hpp"

namespace visforce::python {
namespace {

struct RenamedKeywords {
  PyObject_HEAD
  vectorcallfunc vectorcall;
  PyObject* function;  // the method's function, self first
  PyObject* renamed;   // {old keyword: new keyword}
  PyObject* qualname;  // "Class.method", for the message
};

PyObject* call(PyObject* callable, PyObject* const* args, std::size_t nargsf, PyObject* kwnames) {
  auto* self = reinterpret_cast<RenamedKeywords*>(callable);
  if (kwnames != nullptr) {
    for (Py_ssize_t i = 0; i < PyTuple_GET_SIZE(kwnames); ++i) {
      PyObject* name = PyTuple_GET_ITEM(kwnames, i);
      PyObject* now = PyDict_GetItemWithError(self->renamed, name);  // borrowed
      if (now != nullptr) {
        PyErr_Format(PyExc_TypeError, "visforce: %U's keyword %U was renamed %U", self->qualname, name, now);
        return nullptr;
      }
      if (PyErr_Occurred()) return nullptr;
    }
  }
  return PyObject_Vectorcall(self->function, args, nargsf, kwnames);
}

// obj.method: a bound method, as for any function; Class.method: the descriptor itself.
PyObject* get(PyObject* self, PyObject* obj, PyObject*) {
  if (obj == nullptr || obj == Py_None) return Py_NewRef(self);
  return PyMethod_New(self, obj);
}

// __doc__, __name__ and __qualname__ are the method's (so the type has no docstring of its own).
PyObject* forward(PyObject* self, void* name) {
  return PyObject_GetAttrString(reinterpret_cast<RenamedKeywords*>(self)->function, static_cast<const char*>(name));
}

void dealloc(PyObject* self) {
  auto* r = reinterpret_cast<RenamedKeywords*>(self);
  PyTypeObject* type = Py_TYPE(self);
  Py_XDECREF(r->function);
  Py_XDECREF(r->renamed);
  Py_XDECREF(r->qualname);
  PyObject_Free(self);
  Py_DECREF(type);  // an instance of a heap type holds a reference to it
}

PyGetSetDef getset[] = {
    {"__doc__", forward, nullptr, nullptr, const_cast<char*>("__doc__")},
    {"__name__", forward, nullptr, nullptr, const_cast<char*>("__name__")},
    {"__qualname__", forward, nullptr, nullptr, const_cast<char*>("__qualname__")},
    {"__text_signature__", forward, nullptr, nullptr, const_cast<char*>("__text_signature__")},
    {nullptr, nullptr, nullptr, nullptr, nullptr},
};


PyMemberDef members[] = {
    {"__vectorcalloffset__", T_PYSSIZET, offsetof(RenamedKeywords, vectorcall), READONLY, nullptr},
    {nullptr, 0, 0, 0, nullptr},
};

PyType_Slot slots[] = {
    {Py_tp_dealloc, reinterpret_cast<void*>(dealloc)},
    {Py_tp_call, reinterpret_cast<void*>(PyVectorcall_Call)},
    {Py_tp_descr_get, reinterpret_cast<void*>(get)},
    {Py_tp_getset, getset},
    {Py_tp_members, members},
    {0, nullptr},
};

// A method descriptor: obj.method(...) calls it with obj first, without a bound method between.
PyType_Spec spec = {"visforce._visforce.RenamedKeywords", sizeof(RenamedKeywords), 0,
                    Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_VECTORCALL | Py_TPFLAGS_METHOD_DESCRIPTOR, slots};

// Made once and kept for the interpreter's lifetime, as the wrapped methods are.
PyTypeObject* renamed_type() {
  static PyObject* type = PyType_FromSpec(&spec);
  if (type == nullptr) throw py::error_already_set();
  return reinterpret_cast<PyTypeObject*>(type);
}

}  // namespace

void bind_renamed(py::module_& m) {
  m.def(
      "_refuse_keywords",
      [](const py::type& cls, const std::string& method, const py::dict& renamed) {
        const py::object bound = cls.attr("__dict__")[method.c_str()];
        if (!PyInstanceMethod_Check(bound.ptr())) {
          throw py::type_error(method + " is not a compiled method of " + py::str(cls.attr("__name__")).cast<std::string>());
        }
        PyTypeObject* type = renamed_type();
        auto* r = PyObject_New(RenamedKeywords, type);
        if (r == nullptr) throw py::error_already_set();
        r->vectorcall = call;
        r->function = Py_NewRef(PyInstanceMethod_Function(bound.ptr()));
        r->renamed = Py_NewRef(renamed.ptr());
        r->qualname = py::str(py::str(cls.attr("__name__")).cast<std::string>() + "." + method).release().ptr();
        py::setattr(cls, method.c_str(), py::reinterpret_steal<py::object>(reinterpret_cast<PyObject*>(r)));
      },
      py::arg("cls"), py::arg("method"), py::arg("renamed"),
      "Wraps the compiled method cls.method so that a keyword of `renamed` ({old: new}) raises TypeError "
      "naming the new one; visforce/_renamed.py calls it.");
}

}  // namespace visforce::python
