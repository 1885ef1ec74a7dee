// placeholder: replaced by the sweep bindings
#include "bindings.hpp"
namespace visforce::python {
void bind_sweep(py::module_&) {}
}  // namespace visforce::python
