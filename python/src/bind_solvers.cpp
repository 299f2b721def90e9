#include "common.hpp"
namespace idmpc::python {
void bindSolvers(py::module_&) {}
}
