#pragma once

// What the binding files share (docs/python.md): pybind11, the argument conversions and the
// result arrays. Arrays in: float64 numpy arrays are read in place (no copy); lists and tuples
// of numbers are converted; any other dtype, a wrong shape, a non-contiguous array or None is
// refused with an error naming the function and the argument. Arrays out: fresh numpy arrays
// (a later call never changes a result the caller holds); the fields of Data are views.

#include <pybind11/pybind11.h>
#include <pybind11/numpy.h>

#include <optional>
#include <string>
#include <type_traits>

#include "idmpc/spatial/fwd.hpp"

namespace idmpc::python {

namespace py = pybind11;

/// A float64 vector argument of `size` entries (-1: any), as a read-only view for the call.
/// Throws idmpc::Error (wrong dtype, shape, size or layout) or py::type_error (None, not
/// numeric), naming `function` and `name`.
class VectorArg {
 public:
  VectorArg(py::handle object, const char* function, const char* name, Eigen::Index size = -1)
      : array_(checked(object, function, name, size)),
        ref_(Eigen::Map<const VectorX>(static_cast<const double*>(array_.data()), array_.shape(0))) {}
  /// The view, for the C++ functions' `const Eigen::Ref<const VectorX>&` parameters.
  operator const Eigen::Ref<const VectorX>&() const { return ref_; }
  const Eigen::Ref<const VectorX>& ref() const { return ref_; }
  VectorX copy() const { return ref_; }
  Eigen::Index size() const { return ref_.size(); }

 private:
  static py::array checked(py::handle object, const char* function, const char* name, Eigen::Index size);
  py::array array_;  // the array read, or the converted copy
  Eigen::Ref<const VectorX> ref_;
};

/// A copy of a VectorArg, for the C++ functions that take `const VectorX&`.
inline VectorX vec(py::handle object, const char* function, const char* name, Eigen::Index size = -1) {
  return VectorArg(object, function, name, size).copy();
}

/// The same for a matrix of rows x cols (-1: any), copied (matrix arguments are set-up data).
MatrixX matrixArg(py::handle object, const char* function, const char* name, Eigen::Index rows = -1,
                  Eigen::Index cols = -1);
Vec3 vec3Arg(py::handle object, const char* function, const char* name);
Mat3 mat3Arg(py::handle object, const char* function, const char* name);
/// A 3x3 rotation: orthonormal to 1e-9 with det +1, else idmpc::Error naming the argument.
Mat3 rotationArg(py::handle object, const char* function, const char* name);

/// Fresh numpy arrays holding a copy.
py::array_t<double> toArray(const Eigen::Ref<const VectorX>& x);
py::array toMatrix(const Eigen::Ref<const MatrixX>& X);
/// A writable view of an Eigen object owned by `owner` (kept alive by the array).
py::array vectorView(VectorX& x, py::handle owner);
template <class Matrix>
py::array matrixView(Matrix& X, py::handle owner) {
  return py::array(py::dtype::of<double>(), {X.rows(), X.cols()},
                   {static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double) * X.rows())},
                   X.data(), owner);
}

/// The errors of Python callbacks (Reference.function) met inside the library. A callback may
/// run on a worker thread of the stage loop, where nothing may be thrown (ParallelFor), so it
/// records the first error here and returns NaN; the binding that made the call raises it as
/// idmpc.Error when the call returns (docs/python.md, "The control loop and the GIL").
void recordCallbackError(const std::string& message);
void clearCallbackError();
/// Throws idmpc::Error with the recorded message, if any (and clears it).
void raiseCallbackError();

/// Runs f() with the GIL released, then raises a callback's error (which takes precedence
/// over an error the library met because of the NaN the callback returned).
template <class F>
auto released(F&& f) {
  using Result = std::invoke_result_t<F&>;
  clearCallbackError();  // enters; each path below leaves through one raiseCallbackError()
  if constexpr (std::is_void_v<Result>) {
    try {
      py::gil_scoped_release release;
      f();
    } catch (const std::exception&) {
      raiseCallbackError();
      throw;
    }
    raiseCallbackError();
  } else {
    std::optional<Result> result;
    try {
      py::gil_scoped_release release;
      result.emplace(f());
    } catch (const std::exception&) {
      raiseCallbackError();
      throw;
    }
    raiseCallbackError();
    return std::move(*result);
  }
}

void bindSpatial(py::module_& m);
void bindRbd(py::module_& m);
void bindOcp(py::module_& m);
void bindConstraints(py::module_& m);  // called by bindOcp
void bindSolvers(py::module_& m);
void bindSim(py::module_& m);

}  // namespace idmpc::python
