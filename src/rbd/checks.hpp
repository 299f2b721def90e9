#pragma once

// Size checks at the public entries of the rigid-body algorithms: a wrong size is an
// idmpc::Error naming the function, the argument and both sizes, in every build type.

#include <Eigen/Core>

#include <cmath>
#include <exception>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/data.hpp"

namespace idmpc::detail {

inline void checkSize(const char* function, const char* argument, Eigen::Index got,
                      Eigen::Index want) {
  if (got != want) {
    fail(function, ": ", argument, " has size ", got, ", expected ", want);
  }
}

/// A free-flyer root's quaternion must be a unit one, to within 0.1 (the algorithms read it as
/// it is; a zero quaternion would read as the identity). A NaN passes: it propagates to the
/// result, for a solver to report as a status (docs/layers.md, "Errors and statuses").
inline void checkRootQuaternion(const char* function, const Model& model, const Eigen::Ref<const VectorX>& q) {
  if (!model.hasFreeFlyerRoot()) return;
  const double n = q.segment<4>(3).norm();
  if (std::abs(n - 1.0) > 0.1) {
    fail(function, ": the free-flyer quaternion q[3:7] = (", q.segment<4>(3).transpose(), ") has norm ", n,
         "; a unit quaternion (x y z w) is expected");
  }
}

/// The state arguments of an algorithm: q (nq), v (nv) and a third nv vector, a or tau.
inline void checkState(const char* function, const Model& model,
                       const Eigen::Ref<const VectorX>& q, const Eigen::Ref<const VectorX>& v,
                       const Eigen::Ref<const VectorX>& x, const char* x_name = "a") {
  checkSize(function, "q", q.size(), model.nq);
  checkSize(function, "v", v.size(), model.nv);
  checkSize(function, x_name, x.size(), model.nv);
  checkRootQuaternion(function, model, q);
}

/// Records, when the algorithm that declares it returns (after the inner calls it makes), what
/// it has left valid in the data (Data::holds) and the q it was at. The passes that only write
/// placements and Jacobians (keep_at_same_q) write the same values as any pass before at the
/// same q, so what the data held then stays valid. A call that throws leaves nothing held.
class PassTag {
 public:
  PassTag(Data& data, unsigned holds, const Eigen::Ref<const VectorX>& q,
          bool keep_at_same_q = false)
      : data_(data), holds_(holds), q_(q), exceptions_(std::uncaught_exceptions()) {
    if (keep_at_same_q && data.holds != 0 && q.size() == data.placed_q.size() &&
        q == data.placed_q) {
      holds_ |= data.holds;
    }
  }
  ~PassTag() {
    if (std::uncaught_exceptions() > exceptions_) {
      data_.holds = 0;
      return;
    }
    data_.holds = holds_;
    data_.placed_q = q_;
  }
  PassTag(const PassTag&) = delete;
  PassTag& operator=(const PassTag&) = delete;

 private:
  Data& data_;
  unsigned holds_;
  const Eigen::Ref<const VectorX>& q_;
  int exceptions_;
};

/// What leaves the quantities of one bit of Data::holds, for the message of requireHolds.
inline const char* holdsMessage(unsigned bit) {
  switch (bit) {
    case Data::kPlacements:
      return "the body placements oMi (forwardKinematics, computeJointJacobians, crba, "
             "computeMinverse, a world pass, or rnea() or aba() with frame forces)";
    case Data::kVelocities:
      return "the body velocities v (forwardKinematics with v, rnea() or aba())";
    case Data::kAccelerations:
      return "the body accelerations a (forwardKinematics with v and a)";
    case Data::kJointJacobians:
      return "the joint Jacobian data.J (computeJointJacobians, crba, computeMinverse, a world "
             "pass or worldMotionsFromLocal)";
    case Data::kWorldMotions:
      return "the world motions ov, oa (computeRneaWorld, computeRneaDerivatives, "
             "computeKinematicsWorld, computeAbaDerivatives or worldMotionsFromLocal)";
    case Data::kWorldColumns:
      return "the per-dof derivative columns (computeRneaWorld, computeRneaDerivatives, "
             "computeKinematicsWorld or computeAbaDerivatives)";
    case Data::kRneaPass:
      return "the pass of rnea()";
    case Data::kAbaFactorisation:
      return "the articulated-body factorisation (aba(), minvTimes() or computeAbaDerivatives)";
    case Data::kAbaDynamics:
      return "the forward dynamics of aba() or computeAbaDerivatives";
    default:
      return "an algorithm's results";
  }
}

/// The precondition of a function that reads what another algorithm left ("after X"): every
/// bit of `needs` must be held, in every build type.
inline void requireHolds(const char* function, const Data& data, unsigned needs) {
  const unsigned missing = needs & ~data.holds;
  if (missing == 0) return;
  const unsigned bit = missing & (~missing + 1u);  // the lowest missing bit
  fail(function, ": needs ", holdsMessage(bit), ", but ",
       data.holds == 0 ? "no algorithm has run on this data"
                       : "the last algorithm on this data did not leave it");
}

/// The forces overloads of the *After* products: the pass they follow had the same frame forces
/// (oMi and fext), and the plain overloads follow a pass without any.
inline void requireSameForces(const char* function, const Data& data, bool with_forces) {
  if (((data.holds & Data::kFrameForces) != 0) != with_forces) {
    fail(function, with_forces ? ": has frame forces, but the pass it follows had none"
                               : ": has no frame forces, but the pass it follows had some "
                                 "(call the overload with the same forces)");
  }
}

/// A frame index of the model.
inline void checkFrame(const char* function, int frame, int nframes) {
  if (frame < 0 || frame >= nframes) {
    fail(function, ": frame index ", frame, " out of range (the model has ", nframes, " frames)");
  }
}

/// The frame forces of an algorithm: f stacks them (rnea.hpp), on frames of the model.
inline void checkFrameForces(const char* function, const Model& model,
                             const std::vector<FrameForce>& forces, Eigen::Index f_size) {
  checkSize(function, "f", f_size, totalDim(forces));
  for (const FrameForce& c : forces) {
    checkFrame(function, c.frame, static_cast<int>(model.frames.size()));
  }
}

}  // namespace idmpc::detail
