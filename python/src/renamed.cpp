// The refusal of a renamed keyword: one last overload of a method, tried only when no other takes
// the call, so a call with the right names costs nothing more. The table of old and new names, and
// the message, are visforce/_renamed.py's.
#include <string>

#include "bindings.hpp"

namespace visforce::python {

void refuse_renamed_keywords(py::handle cls, const char* method) {
  const std::string qualname = py::str(cls.attr("__name__")).cast<std::string>() + "." + method;
  // Without signatures in the docstring: pybind11 would list this overload as a second signature.
  // The method's own docstring begins with its signature instead.
  py::options options;
  options.disable_function_signatures();
  py::cpp_function fallback(
      [qualname](py::handle self, py::args args, py::kwargs kwargs) -> py::object {
        (void)self;
        return py::module_::import("visforce._renamed").attr("refuse_call")(qualname, args, kwargs);
      },
      py::name(method), py::is_method(cls), py::sibling(py::getattr(cls, method, py::none())));
  py::setattr(cls, method, fallback);
}

}  // namespace visforce::python
