#include "common.hpp"
namespace idmpc::python {
void bindOcp(py::module_&) {}
}
