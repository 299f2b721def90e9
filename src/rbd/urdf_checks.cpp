#include "urdf_checks.hpp"

#include <Eigen/Eigenvalues>

#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/rnea.hpp"

namespace idmpc::detail {
namespace {

// Each moving body, with every link merged into it, must have a positive semi-definite
// rotational inertia about its centre of mass (docs/conventions.md, "Models and URDF").
void checkMergedInertias(const Model& model, const std::vector<std::vector<std::string>>& body_links,
                         const std::string& source) {
  for (int i = 1; i < model.nbodies; ++i) {
    const Mat3 Ic = model.inertias[i].inertiaAboutCom();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(Ic);
    const Vec3 l = eig.eigenvalues();
    const double scale = model.inertias[i].I.cwiseAbs().maxCoeff();
    if (l[0] < -1e-10 * scale) {
      std::ostringstream links;
      for (const std::string& name : body_links[i - 1]) links << " '" << name << "'";
      fail("URDF '", source, "': the moving body '", model.body_names[i], "' (joint '",
           model.joint_names[i], "'; links", links.str(), ") has mass ", model.inertias[i].m,
           " and a rotational inertia that is not positive semi-definite (principal moments ",
           l.transpose(), ")");
    }
  }
}

// Every moving body must carry inertia (a mass, or a massless link's rotational inertia)
// somewhere in its subtree, else M is singular. Bodies come after their parents, so one
// backward sweep sums the subtrees (O(n)).
void checkSubtreeMasses(const Model& model, const std::string& source) {
  std::vector<double> subtree_mass(static_cast<size_t>(model.nbodies), 0.0);
  for (int i = model.nbodies - 1; i > 0; --i) {
    subtree_mass[i] += model.inertias[i].m + model.inertias[i].I.cwiseAbs().sum();
    subtree_mass[model.parents[i]] += subtree_mass[i];
    if (!(subtree_mass[i] > 0.0)) {
      fail("URDF '", source, "': the moving body '", model.body_names[i], "' (joint '",
           model.joint_names[i], "') and its subtree have no mass; the mass matrix would be singular");
    }
  }
}

// The mass matrix must be positive definite, which a mass in every moving subtree does not
// ensure: a free-flyer root without inertia of its own carrying one revolute child, or a
// massless link between two coaxial joints, leaves a direction of motion without inertia.
// The articulated-body pass of ABA (Featherstone, Rigid Body Dynamics Algorithms, sec. 7.3)
// at the neutral configuration finds it in O(n): D_i = S_i^T IA_i S_i of every 1-dof joint
// must be positive relative to the composite inertia S_i^T IC_i S_i it is bounded by, and the
// free-flyer's 6x6 IA must be positive definite. Spatial vectors are linear first; a child's
// 6x6 inertia I enters its parent's frame as X I X^T with X = [[R, 0], [[p]x R, R]] (the
// force transform of liMi = (R, p)); at the neutral configuration liMi is the joint placement.
void checkMassMatrix(const Model& model, const std::string& source) {
  constexpr double kRelative = 1e-10;
  const size_t n = static_cast<size_t>(model.nbodies);
  std::vector<Mat6> IA(n, Mat6::Zero()), IC(n, Mat6::Zero());
  for (size_t i = 1; i < n; ++i) IA[i] = IC[i] = model.inertias[i].matrix();
  for (int i = model.nbodies - 1; i > 0; --i) {
    const JointModel& j = model.joints[i];
    const int p = model.parents[i];
    if (j.nv == 1) {
      const Vec6 S = model.motion_subspace.col(j.idx_v);
      const Vec6 U = IA[i] * S;
      const double D = S.dot(U);
      const double bound = S.dot(IC[i] * S);
      if (!(D > kRelative * bound)) {
        fail("URDF '", source, "': joint '", model.joint_names[i], "' (link '", model.body_names[i],
             "') moves no inertia of its own along its axis (articulated inertia ", D,
             " of at most ", bound, "), so the mass matrix is singular; a link without "
             "<inertial> between two joints of the same axis does this");
      }
      if (p > 0) {
        const Mat6 Ia = IA[i] - U * U.transpose() / D;
        const SE3& X = model.joint_placements[i];
        Mat6 F = Mat6::Zero();
        F.topLeftCorner<3, 3>() = X.R;
        F.bottomRightCorner<3, 3>() = X.R;
        Mat3 P;
        P << 0, -X.p.z(), X.p.y(), X.p.z(), 0, -X.p.x(), -X.p.y(), X.p.x(), 0;
        F.bottomLeftCorner<3, 3>() = P * X.R;
        IA[p] += F * Ia * F.transpose();
        IC[p] += F * IC[i] * F.transpose();
      }
    } else {
      const Eigen::SelfAdjointEigenSolver<Mat6> eig(IA[i], Eigen::EigenvaluesOnly);
      const auto l = eig.eigenvalues();  // ascending
      if (!(l[0] > kRelative * l[5])) {
        fail("URDF '", source, "': the free-flyer root link '", model.body_names[i],
             "' and what it carries have no inertia in some direction of motion (smallest "
             "articulated inertia ", l[0], " of ", l[5], "), so the mass matrix is singular; "
             "give the root link an <inertial> or fix a link with one to it");
      }
    }
  }
}

// The dynamics at the neutral configuration, at rest, must be finite, with a positive
// definite M: huge or denormal numbers pass every check above and still make CRBA or ABA
// overflow (a mass of 1e308, a joint origin at 1e308, a mass of 1e-320). The message names
// the extreme values of the file, one of which is the cause.
void checkNeutralDynamics(const Model& model, const std::string& source) {
  Data data(model);
  const VectorX q = neutralConfiguration(model);
  const VectorX zero = VectorX::Zero(model.nv);
  const char* failed = nullptr;
  if (!rnea(model, data, q, zero, zero).allFinite()) {
    failed = "the gravity torque (RNEA) is not finite";
  } else if (!crba(model, data, q).allFinite()) {
    failed = "the mass matrix (CRBA) is not finite";
  } else if (Eigen::LLT<MatrixX>(data.M.selfadjointView<Eigen::Upper>()).info() != Eigen::Success) {
    failed = "the mass matrix (CRBA) is not positive definite";
  } else if (!aba(model, data, q, zero, zero).allFinite()) {
    failed = "the free fall acceleration (ABA) is not finite";
  }
  if (failed == nullptr) return;
  int heaviest = 1, lightest = 1, farthest = 1;
  for (int i = 1; i < model.nbodies; ++i) {
    const double m = model.inertias[i].m;
    if (m > model.inertias[heaviest].m) heaviest = i;
    if (m > 0.0 && (model.inertias[lightest].m <= 0.0 || m < model.inertias[lightest].m)) lightest = i;
    if (model.joint_placements[i].p.norm() > model.joint_placements[farthest].p.norm()) farthest = i;
  }
  fail("URDF '", source, "': at the neutral configuration ", failed, "; the file's extreme values: "
       "the heaviest body '", model.body_names[heaviest], "' has ", model.inertias[heaviest].m,
       " kg, the lightest '", model.body_names[lightest], "' ", model.inertias[lightest].m,
       " kg, and joint '", model.joint_names[farthest], "' is placed ",
       model.joint_placements[farthest].p.norm(), " m from its parent");
}

}  // namespace

void checkLoadedModel(const Model& model, const std::vector<std::vector<std::string>>& body_links,
                      const std::string& source) {
  checkMergedInertias(model, body_links, source);
  checkSubtreeMasses(model, source);
  checkMassMatrix(model, source);
  checkNeutralDynamics(model, source);
}

}  // namespace idmpc::detail
