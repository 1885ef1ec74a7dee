// placeholder: replaced by the blocks bindings
#include "bindings.hpp"
namespace visforce::python {
void bind_blocks(py::module_&) {}
}  // namespace visforce::python
