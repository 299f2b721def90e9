#include "common.hpp"
namespace idmpc::python {
void bindSim(py::module_&) {}
}
