// Constraints written in Python: subclasses of idmpc.EqualityConstraint (C(x) = 0) and
// idmpc.InequalityConstraint (g(x) >= 0) that give their value and their Jacobian over
// z = [dq, v, a, u, f] at a knot (docs/python.md, "Constraints in Python"). Their calls run with
// the GIL taken, maybe on a worker thread of the stage loop, where nothing may be thrown: an
// error is recorded (recordCallbackError) and NaN returned.

#include <pybind11/stl.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "common.hpp"
#include "idmpc/error.hpp"
#include "idmpc/ocp/constraints.hpp"
#include "idmpc/ocp/inequalities.hpp"

namespace idmpc::python {

namespace {

/// What a Python constraint sees of a knot: t and copies of its variables.
struct PyKnot {
  double t;
  py::array_t<double> q, v, a, u, f;
  explicit PyKnot(const KnotPoint& x) : t(x.t), q(toArray(x.q)), v(toArray(x.v)), a(toArray(x.a)), u(toArray(x.u)), f(toArray(x.f)) {}
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Calls the Python override `name` of the constraint `self` (named `who` in messages) on the
/// knot, with the GIL taken: its value as a vector of `rows` (cols < 0) or a rows x cols matrix.
/// False, with the error recorded, when the class lacks the method, it raises, or its value
/// does not fit: nothing is thrown into the library.
template <class Base>
bool callOverride(const Base* self, const std::string& who, const char* name, const KnotPoint& x, Eigen::Index rows,
                  Eigen::Index cols, MatrixX& out) {
  py::gil_scoped_acquire gil;
  const std::string where = who + "." + name;
  try {
    const py::function fn = py::get_override(self, name);
    if (!fn) {
      recordCallbackError(where + ": the Python class defines no " + name + "(x)");
      return false;
    }
    const py::object r = fn(PyKnot(x));
    out = cols < 0 ? MatrixX(VectorArg(r, where.c_str(), "the value returned", rows).copy())
                   : matrixArg(r, where.c_str(), "the value returned", rows, cols);
    return true;
  } catch (py::error_already_set& e) {
    recordCallbackError(where + ": the Python method raised " + e.what());
  } catch (const std::exception& e) {
    recordCallbackError(where + ": " + e.what());
  }
  return false;
}

class PyInequality : public InequalityConstraint {
 public:
  PyInequality(int dim, std::string name, bool affine, std::vector<int> support)
      : dim_(dim), name_(std::move(name)), affine_(affine), support_(std::move(support)) {
    if (dim < 1) fail("InequalityConstraint: dim must be >= 1, got ", dim);
    std::vector<int> sorted = support_;
    std::sort(sorted.begin(), sorted.end());
    for (size_t k = 0; k < sorted.size(); ++k) {
      if (sorted[k] < 0) fail("InequalityConstraint: support names column ", sorted[k], ", which is negative");
      if (k > 0 && sorted[k] == sorted[k - 1]) fail("InequalityConstraint: support names column ", sorted[k], " twice");
    }
  }
  int dim() const override { return dim_; }
  std::string describe() const override { return name_; }
  bool affine() const override { return affine_; }
  std::vector<int> support(const KnotLayout& layout) const override {
    return support_.empty() ? InequalityConstraint::support(layout) : support_;
  }
  void value(const KnotPoint& x, Eigen::Ref<VectorX> g) const override {
    MatrixX out;
    if (call("value", x, dim_, -1, out)) {
      g = out.col(0);
    } else {
      g.setConstant(kNaN);
    }
  }
  void jacobian(const KnotPoint& x, Eigen::Ref<MatrixX> J) const override {
    MatrixX out;
    if (call("jacobian", x, dim_, J.cols(), out)) {
      J = out;
    } else {
      J.setConstant(kNaN);
    }
  }

 private:
  bool call(const char* name, const KnotPoint& x, Eigen::Index rows, Eigen::Index cols, MatrixX& out) const {
    return callOverride(static_cast<const InequalityConstraint*>(this), name_, name, x, rows, cols, out);
  }
  int dim_;
  std::string name_;
  bool affine_;
  std::vector<int> support_;  // empty: every column
};

class PyEquality : public EqualityConstraint {
 public:
  PyEquality(int dim, std::string name) : dim_(dim), name_(std::move(name)) {
    if (dim < 1) fail("EqualityConstraint: dim must be >= 1, got ", dim);
  }
  int dim() const override { return dim_; }
  void value(const KnotPoint& x, Eigen::Ref<VectorX> C) const override {
    MatrixX out;
    if (call("value", x, dim_, -1, out)) {
      C = out.col(0);
    } else {
      C.setConstant(kNaN);
    }
  }
  /// g += mu^T dC/dz from the Python Jacobian, block by block of z = [dq, v, a, u, f].
  void addVjp(const KnotPoint& x, const Eigen::Ref<const VectorX>& mu, KnotGradient& g) const override {
    const Eigen::Index nv = g.q.size(), nu = g.u.size(), nf = g.f.size();
    MatrixX J;
    if (!call("jacobian", x, dim_, 3 * nv + nu + nf, J)) {
      g.q.setConstant(kNaN);
      return;
    }
    const VectorX w = J.transpose() * mu;
    g.q += w.segment(0, nv);
    g.v += w.segment(nv, nv);
    g.a += w.segment(2 * nv, nv);
    g.u += w.segment(3 * nv, nu);
    g.f += w.segment(3 * nv + nu, nf);
  }

 private:
  bool call(const char* name, const KnotPoint& x, Eigen::Index rows, Eigen::Index cols, MatrixX& out) const {
    return callOverride(static_cast<const EqualityConstraint*>(this), name_, name, x, rows, cols, out);
  }
  int dim_;
  std::string name_;
};

}  // namespace

void bindConstraints(py::module_& m) {
  py::class_<PyKnot>(m, "KnotPoint", "What a constraint written in Python sees of a knot: t and its variables (copies).")
      .def_readonly("t", &PyKnot::t, "The knot's time, s.")
      .def_readonly("q", &PyKnot::q, "The configuration (nq).")
      .def_readonly("v", &PyKnot::v, "The velocity (nv).")
      .def_readonly("a", &PyKnot::a, "The acceleration (nv).")
      .def_readonly("u", &PyKnot::u, "The torque (nv in the ID formulation, the actuated ones in the FD one).")
      .def_readonly("f", &PyKnot::f, "The stacked contact forces.");
  py::class_<EqualityConstraint, PyEquality, std::shared_ptr<EqualityConstraint>>(
      m, "EqualityConstraint",
      "A user equality C(x) = 0 of every stage. Subclass it in Python: __init__ calls super().__init__(dim, name); "
      "value(x) returns C (dim), jacobian(x) returns dC/dz (dim x (3 nv + nu + nf), z = [dq, v, a, u, f]).")
      .def(py::init_alias<int, std::string>(), py::arg("dim"), py::arg("name") = "Python equality constraint",
           "A constraint of `dim` rows, named in messages.")
      .def_property_readonly("dim", &EqualityConstraint::dim, "Its rows.");
  py::class_<InequalityConstraint, PyInequality, std::shared_ptr<InequalityConstraint>>(
      m, "InequalityConstraint",
      "An inequality term g(x) >= 0 of every stage. Built-in terms derive from it; subclass it in Python as "
      "EqualityConstraint (value(x): g, jacobian(x): dg/dz).")
      .def(py::init_alias<int, std::string, bool, std::vector<int>>(), py::arg("dim"),
           py::arg("name") = "Python inequality constraint", py::arg("affine") = false,
           py::arg("support") = std::vector<int>{},
           "A term of `dim` rows, named in messages. affine=True declares g affine in z; support lists the columns "
           "of z where the Jacobian may be nonzero (empty: all). The Newton solver keeps the feasible rows of an "
           "affine term feasible where they read no condensed column, u in the ID formulation "
           "(docs/inequalities.md, \"Affine rows\").")
      .def_property_readonly("dim", &InequalityConstraint::dim, "Its rows.")
      .def_property_readonly("affine", &InequalityConstraint::affine, "Whether g is affine in z.")
      .def("describe", &InequalityConstraint::describe, "A short name for messages.");
}

}  // namespace idmpc::python
