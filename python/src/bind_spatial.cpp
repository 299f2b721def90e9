// Spatial algebra: SE3, Motion, Force, Inertia and the exponential maps (linear part first).

#include <pybind11/operators.h>

#include <cmath>
#include <sstream>

#include "common.hpp"
#include "idmpc/error.hpp"
#include "idmpc/spatial/inertia.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc::python {

namespace {

template <class T>
std::string pairRepr(const char* name, const Vec3& a, const Vec3& b) {
  std::ostringstream os;
  os.precision(6);
  os << name << "([" << a.transpose() << "], [" << b.transpose() << "])";
  return os.str();
}

/// A 3-vector argument that may be None (zero).
Vec3 optionalVec3(py::handle x, const char* function, const char* name) {
  return x.is_none() ? Vec3(Vec3::Zero()) : vec3Arg(x, function, name);
}

}  // namespace

void bindSpatial(py::module_& m) {
  py::class_<Motion>(m, "Motion", "A spatial motion (twist or acceleration): linear part first, then angular.")
      .def(py::init([](py::handle linear, py::handle angular) {
             return Motion(optionalVec3(linear, "Motion", "linear"), optionalVec3(angular, "Motion", "angular"));
           }),
           py::arg("linear") = py::none(), py::arg("angular") = py::none(),
           "A motion from its linear and angular parts (3 each).")
      .def_static("from_vector", [](py::handle x) { return Motion(Vec6(VectorArg(x, "Motion.from_vector", "x", 6).ref())); },
                  py::arg("x"), "A motion from its 6-vector [linear; angular].")
      .def_property("linear", [](const Motion& s) { return toArray(s.v); },
                    [](Motion& s, py::handle x) { s.v = vec3Arg(x, "Motion.linear", "value"); }, "The linear part (3).")
      .def_property("angular", [](const Motion& s) { return toArray(s.w); },
                    [](Motion& s, py::handle x) { s.w = vec3Arg(x, "Motion.angular", "value"); }, "The angular part (3).")
      .def("vector", [](const Motion& s) { return toArray(s.toVector()); }, "The 6-vector [linear; angular].")
      .def("cross", &Motion::cross, py::arg("other"), "The motion cross product self x other.")
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(py::self * double())
      .def("__repr__", [](const Motion& s) { return pairRepr<Motion>("Motion", s.v, s.w); });

  py::class_<Force>(m, "Force", "A spatial force (wrench or momentum): force first, then moment.")
      .def(py::init([](py::handle linear, py::handle angular) {
             return Force(optionalVec3(linear, "Force", "linear"), optionalVec3(angular, "Force", "angular"));
           }),
           py::arg("linear") = py::none(), py::arg("angular") = py::none(),
           "A force from its force and moment parts (3 each).")
      .def_static("from_vector", [](py::handle x) { return Force(Vec6(VectorArg(x, "Force.from_vector", "x", 6).ref())); },
                  py::arg("x"), "A force from its 6-vector [force; moment].")
      .def_property("linear", [](const Force& s) { return toArray(s.f); },
                    [](Force& s, py::handle x) { s.f = vec3Arg(x, "Force.linear", "value"); }, "The force (3).")
      .def_property("angular", [](const Force& s) { return toArray(s.n); },
                    [](Force& s, py::handle x) { s.n = vec3Arg(x, "Force.angular", "value"); }, "The moment (3).")
      .def("vector", [](const Force& s) { return toArray(s.toVector()); }, "The 6-vector [force; moment].")
      .def("dot", &Force::dot, py::arg("motion"), "The power pairing <motion, force>.")
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(py::self * double())
      .def("__repr__", [](const Force& s) { return pairRepr<Force>("Force", s.f, s.n); });

  py::class_<SE3>(m, "SE3", "A rigid transform aMb: rotation R (b to a) and translation p (b's origin in a).")
      .def(py::init([](py::handle R, py::handle p) { return SE3(R.is_none() ? Mat3(Mat3::Identity()) : rotationArg(R, "SE3", "rotation"), optionalVec3(p, "SE3", "translation")); }),
           py::arg("rotation") = py::none(), py::arg("translation") = py::none(),
           "A placement from a rotation matrix (3x3) and a translation (3).")
      .def_static("identity", &SE3::Identity, "The identity placement.")
      .def_static("from_quaternion",
                  [](py::handle xyzw, py::handle p) {
                    const Vec4 quat = VectorArg(xyzw, "SE3.from_quaternion", "xyzw", 4).ref();
                    if (!(quat.norm() > 1e-12) || !quat.allFinite()) {
                      fail("SE3.from_quaternion: xyzw = (", quat.transpose(), ") is zero or not finite");
                    }
                    return SE3(quatToRotation(quat),
                               optionalVec3(p, "SE3.from_quaternion", "translation"));
                  },
                  py::arg("xyzw"), py::arg("translation") = py::none(),
                  "A placement from a quaternion (x, y, z, w; normalised here) and a translation.")
      .def_property("rotation", [](const SE3& M) { return toMatrix(M.R); },
                    [](SE3& M, py::handle R) { M.R = rotationArg(R, "SE3.rotation", "value"); }, "The rotation matrix (3x3).")
      .def_property("translation", [](const SE3& M) { return toArray(M.p); },
                    [](SE3& M, py::handle p) { M.p = vec3Arg(p, "SE3.translation", "value"); }, "The translation (3).")
      .def("quaternion", [](const SE3& M) { return toArray(rotationToQuat(M.R)); }, "The rotation as a quaternion (x, y, z, w), w >= 0.")
      .def("homogeneous", [](const SE3& M) {
             Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
             H.topLeftCorner<3, 3>() = M.R;
             H.topRightCorner<3, 1>() = M.p;
             return toMatrix(H);
           }, "The 4x4 homogeneous matrix.")
      .def("inverse", &SE3::inverse, "The inverse placement bMa.")
      .def("act_point", [](const SE3& M, py::handle x) { return toArray(M.actPoint(vec3Arg(x, "SE3.act_point", "point"))); },
           py::arg("point"), "R x + p: a point given in b, in a.")
      .def("act_inv_point", [](const SE3& M, py::handle x) { return toArray(M.actInvPoint(vec3Arg(x, "SE3.act_inv_point", "point"))); },
           py::arg("point"), "R^T (x - p): a point given in a, in b.")
      .def("act", py::overload_cast<const Motion&>(&SE3::act, py::const_), py::arg("motion"), "A motion given in b, expressed in a.")
      .def("act", py::overload_cast<const Force&>(&SE3::act, py::const_), py::arg("force"), "A force given in b, expressed in a.")
      .def("act_inv", py::overload_cast<const Motion&>(&SE3::actInv, py::const_), py::arg("motion"), "A motion given in a, expressed in b.")
      .def("act_inv", py::overload_cast<const Force&>(&SE3::actInv, py::const_), py::arg("force"), "A force given in a, expressed in b.")
      .def("action_matrix", [](const SE3& M) { return toMatrix(M.toActionMatrix()); }, "The 6x6 motion transform of act.")
      .def("dual_action_matrix", [](const SE3& M) { return toMatrix(M.toDualActionMatrix()); }, "The 6x6 force transform of act.")
      .def("is_approx", &SE3::isApprox, py::arg("other"), py::arg("tol") = 1e-12, "Whether two placements agree to tol.")
      .def(py::self * py::self)
      .def("__repr__", [](const SE3& M) {
        std::ostringstream os;
        os.precision(6);
        os << "SE3(rotation=[[" << M.R.row(0) << "], [" << M.R.row(1) << "], [" << M.R.row(2) << "]], translation=["
           << M.p.transpose() << "])";
        return os.str();
      });

  py::class_<Inertia>(m, "Inertia", "A spatial inertia: mass, first moment h = m c and rotational inertia about the frame origin.")
      .def(py::init<>(), "The zero inertia.")
      .def_static("from_mass_com_inertia",
                  [](double mass, py::handle com, py::handle I) {
                    const Vec3 c = vec3Arg(com, "Inertia.from_mass_com_inertia", "com");
                    const Mat3 Ic = mat3Arg(I, "Inertia.from_mass_com_inertia", "inertia");
                    if (!(mass >= 0.0) || !std::isfinite(mass)) {
                      fail("Inertia.from_mass_com_inertia: mass must be finite and >= 0, got ", mass);
                    }
                    if (!c.allFinite() || !Ic.allFinite() || !Ic.isApprox(Ic.transpose(), 1e-12)) {
                      fail("Inertia.from_mass_com_inertia: com and inertia must be finite, the inertia symmetric");
                    }
                    return Inertia::FromMassComInertia(mass, c, Ic);
                  },
                  py::arg("mass"), py::arg("com"), py::arg("inertia"),
                  "An inertia from the mass, the centre of mass and the rotational inertia about the centre of mass.")
      .def_property_readonly("mass", [](const Inertia& Y) { return Y.m; }, "The mass (kg).")
      .def_property_readonly("com", [](const Inertia& Y) { return toArray(Y.com()); }, "The centre of mass (3).")
      .def("inertia_about_com", [](const Inertia& Y) { return toMatrix(Y.inertiaAboutCom()); }, "The rotational inertia about the centre of mass (3x3).")
      .def("matrix", [](const Inertia& Y) { return toMatrix(Y.matrix()); }, "The 6x6 matrix [[m E, -[h]x], [[h]x, I]].")
      .def("transformed_by", &Inertia::transformedBy, py::arg("aMb"), "This inertia, given in b, expressed in a.")
      .def(py::self + py::self)
      .def(py::self * Motion())
      .def("__repr__", [](const Inertia& Y) {
        std::ostringstream os;
        os << "Inertia(mass=" << Y.m << ", com=[" << Y.com().transpose() << "])";
        return os.str();
      });

  m.def("exp3", [](py::handle w) { return toMatrix(exp3(vec3Arg(w, "exp3", "w"))); }, py::arg("w"),
        "The rotation matrix of the rotation vector w (Rodrigues).");
  m.def("log3", [](py::handle R) { return toArray(log3(mat3Arg(R, "log3", "R"))); }, py::arg("R"),
        "The rotation vector of R, angle in [0, pi].");
  m.def("jexp3", [](py::handle w) { return toMatrix(Jexp3(vec3Arg(w, "jexp3", "w"))); }, py::arg("w"),
        "The right Jacobian of exp3 at w.");
  m.def("jlog3", [](py::handle w) { return toMatrix(Jlog3(vec3Arg(w, "jlog3", "w"))); }, py::arg("w"),
        "The inverse of the right Jacobian of exp3 at w.");
  m.def("exp6", [](py::handle nu) { return exp6(Vec6(VectorArg(nu, "exp6", "nu", 6).ref())); }, py::arg("nu"),
        "The placement of the body twist nu = (v, w) integrated over unit time.");
  m.def("log6", [](const SE3& M) { return toArray(log6(M).toVector()); }, py::arg("M"),
        "The twist nu (6: linear, angular) with exp6(nu) = M.");
  m.def("jexp6", [](py::handle nu) { return toMatrix(Jexp6(Vec6(VectorArg(nu, "jexp6", "nu", 6).ref()))); }, py::arg("nu"),
        "The right Jacobian of exp6 at nu (6x6).");
  m.def("jlog6", [](py::handle nu) { return toMatrix(Jlog6(Vec6(VectorArg(nu, "jlog6", "nu", 6).ref()))); }, py::arg("nu"),
        "The inverse of the right Jacobian of exp6 at nu (6x6).");
}

}  // namespace idmpc::python
