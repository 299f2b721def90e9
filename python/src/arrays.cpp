#include <limits>
#include <mutex>
#include <sstream>

#include "common.hpp"
#include "idmpc/error.hpp"

namespace idmpc::python {

namespace {

std::string shapeText(const py::array& a) {
  std::ostringstream os;
  os << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) os << (k ? ", " : "") << a.shape(k);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

std::string typeName(py::handle object) { return py::str(py::type::handle_of(object).attr("__name__")); }

/// The argument as a float64 numpy array: a numpy array must already be float64 (no silent
/// conversion, which would hide a float32 pipeline's loss of precision); a list, tuple or
/// number is converted. C-contiguity is the caller's to check.
py::array float64Array(py::handle object, const char* function, const char* name, const char* expected) {
  if (object.is_none()) {
    throw py::type_error(std::string(function) + ": argument '" + name + "' must be " + expected + ", got None");
  }
  if (py::isinstance<py::array>(object)) {
    const auto* proxy = py::detail::array_proxy(object.ptr());
    if (py::detail::array_descriptor_proxy(proxy->descr)->type_num != py::detail::npy_api::NPY_DOUBLE_) {
      const std::string dtype = py::str(py::reinterpret_borrow<py::array>(object).dtype());
      fail(function, ": argument '", name, "' has dtype ", dtype, "; idmpc takes float64 arrays (pass ", name,
           ".astype(numpy.float64))");
    }
    if (py::detail::array_descriptor_proxy(proxy->descr)->byteorder == '>') {
      fail(function, ": argument '", name, "' is big-endian float64; pass ", name, ".astype(numpy.float64)");
    }
    return py::reinterpret_borrow<py::array>(object);
  }
  const bool numeric = py::isinstance<py::sequence>(object) || py::isinstance<py::float_>(object) ||
                       py::isinstance<py::int_>(object);
  if (!numeric || py::isinstance<py::str>(object) || py::isinstance<py::bytes>(object)) {
    throw py::type_error(std::string(function) + ": argument '" + name + "' must be " + expected + ", got " +
                         typeName(object));
  }
  auto converted = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!converted) {
    throw py::type_error(std::string(function) + ": argument '" + name + "' must be " + expected +
                         ", and this " + typeName(object) + " does not read as numbers");
  }
  return std::move(converted);
}

}  // namespace

py::array VectorArg::checked(py::handle object, const char* function, const char* name, Eigen::Index size) {
  std::string expected = size < 0 ? std::string("a 1-D float64 array")
                                  : "a float64 array of shape (" + std::to_string(size) + ",)";
  py::array a = float64Array(object, function, name, expected.c_str());
  if (a.ndim() != 1) {
    fail(function, ": argument '", name, "' has shape ", shapeText(a), ", expected ",
         size < 0 ? std::string("a 1-D array") : "(" + std::to_string(size) + ",)");
  }
  if (size >= 0 && a.shape(0) != size) {
    fail(function, ": argument '", name, "' has shape ", shapeText(a), ", expected (", size, ",)");
  }
  if (a.shape(0) > 1 && a.strides(0) != static_cast<py::ssize_t>(sizeof(double))) {
    fail(function, ": argument '", name, "' is not contiguous (a stride of ", a.strides(0),
         " bytes); pass numpy.ascontiguousarray(", name, ")");
  }
  return a;
}

MatrixX matrixArg(py::handle object, const char* function, const char* name, Eigen::Index rows, Eigen::Index cols) {
  const std::string expected = "a 2-D float64 array";
  py::array a = float64Array(object, function, name, expected.c_str());
  const bool fits = a.ndim() == 2 && (rows < 0 || a.shape(0) == rows) && (cols < 0 || a.shape(1) == cols);
  if (!fits) {
    std::ostringstream want;
    want << "(" << (rows < 0 ? std::string("n") : std::to_string(rows)) << ", "
         << (cols < 0 ? std::string("m") : std::to_string(cols)) << ")";
    fail(function, ": argument '", name, "' has shape ", shapeText(a), ", expected ", want.str());
  }
  // Any strides: the copy reads element by element through numpy's own strides.
  MatrixX X(a.shape(0), a.shape(1));
  const auto* base = static_cast<const char*>(a.data());
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      X(i, j) = *reinterpret_cast<const double*>(base + i * a.strides(0) + j * a.strides(1));
    }
  }
  return X;
}

Vec3 vec3Arg(py::handle object, const char* function, const char* name) {
  return VectorArg(object, function, name, 3).ref();
}

Mat3 mat3Arg(py::handle object, const char* function, const char* name) {
  return matrixArg(object, function, name, 3, 3);
}

Mat3 rotationArg(py::handle object, const char* function, const char* name) {
  const Mat3 R = mat3Arg(object, function, name);
  const double orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(orthogonality <= 1e-9) || !(R.determinant() > 0.0)) {
    fail(function, ": ", name, " is not a rotation matrix (max |R^T R - I| = ", orthogonality,
         ", det R = ", R.determinant(), ")");
  }
  return R;
}

py::array_t<double> toArray(const Eigen::Ref<const VectorX>& x) {
  py::array_t<double> a(x.size());
  Eigen::Map<VectorX>(a.mutable_data(), x.size()) = x;
  return a;
}

py::array toMatrix(const Eigen::Ref<const MatrixX>& X) {
  py::array_t<double, py::array::f_style> a({X.rows(), X.cols()});
  Eigen::Map<MatrixX>(a.mutable_data(), X.rows(), X.cols()) = X;
  return std::move(a);
}

namespace {
std::mutex callback_mutex;
std::string callback_error;  // the first error since the last clear; empty: none
}  // namespace

void recordCallbackError(const std::string& message) {
  std::lock_guard<std::mutex> lock(callback_mutex);
  if (callback_error.empty()) callback_error = message.empty() ? "a Python callback failed" : message;
}

int callback_depth = 0;  // released() calls in progress: only the outermost clears and raises

void clearCallbackError() {
  std::lock_guard<std::mutex> lock(callback_mutex);
  if (callback_depth++ == 0) callback_error.clear();
}

void raiseCallbackError() {
  std::string message;
  {
    std::lock_guard<std::mutex> lock(callback_mutex);
    if (callback_depth > 0 && --callback_depth > 0) return;
    message.swap(callback_error);
  }
  if (!message.empty()) throw Error(message);
}

py::array vectorView(VectorX& x, py::handle owner) {
  return py::array(py::dtype::of<double>(), {x.size()}, {static_cast<py::ssize_t>(sizeof(double))}, x.data(), owner);
}

}  // namespace idmpc::python
