// placeholder: replaced by the analysis bindings
#include "bindings.hpp"
namespace visforce::python {
void bind_analysis(py::module_&) {}
}  // namespace visforce::python
