// The Python module idmpc._idmpc (docs/python.md): every layer's user-facing API, one file per
// layer. idmpc::Error becomes idmpc.Error, a subclass of ValueError.

#include "common.hpp"
#include "idmpc/error.hpp"

#ifndef IDMPC_VERSION
#error "IDMPC_VERSION must be defined by the build"
#endif

PYBIND11_MODULE(_idmpc, m) {
  namespace py = pybind11;
  m.doc() = "idmpc: rigid-body dynamics, inverse-dynamics NMPC, C/GMRES and Newton solvers.";
  m.attr("__version__") = IDMPC_VERSION;
  auto& error = py::register_exception<idmpc::Error>(m, "Error", PyExc_ValueError);
  error.attr("__doc__") = "Bad input to idmpc (sizes, names, values, files): the message names what is wrong.";
  idmpc::python::bindSpatial(m);
  idmpc::python::bindRbd(m);
  idmpc::python::bindOcp(m);
  idmpc::python::bindSolvers(m);
  idmpc::python::bindSim(m);
}
