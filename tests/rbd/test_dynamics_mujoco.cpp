// The rigid-body algorithms against MuJoCo, an independent engine, on random states of every
// model: RNEA (with and without external forces), the mass matrix, the bias forces, ABA,
// frame positions, velocities and Jacobians, and the state map between the two layouts.

#include <gtest/gtest.h>

#include <random>

#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "support/mujoco_reference.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

constexpr int kStates = 100;
// MuJoCo compiles fullinertia with ~1e-10 absolute rounding; everything else agrees to ~1e-13.
constexpr double kTol = 1e-8;

class DynamicsVsMujoco : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = std::make_unique<Model>(loadModel(GetParam()));
    data_ = std::make_unique<Data>(*model_);
    mj_ = std::make_unique<MujocoReference>(*model_, mjcfFor(GetParam()));
  }
  std::unique_ptr<Model> model_;
  std::unique_ptr<Data> data_;
  std::unique_ptr<MujocoReference> mj_;
};

TEST_P(DynamicsVsMujoco, StateMapRoundTrips) {
  std::mt19937 rng(11);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    mj_->toMujoco(s.q, s.v);
    VectorX q, v;
    mj_->fromMujoco(q, v);
    EXPECT_LT(difference(*model_, s.q, q).norm(), 1e-12);
    EXPECT_LT((v - s.v).norm(), 1e-12);
  }
}

TEST_P(DynamicsVsMujoco, RneaMatchesInverse) {
  std::mt19937 rng(1);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    const VectorX tau = rnea(*model_, *data_, s.q, s.v, s.a);
    const VectorX ref = mj_->inverseDynamics(s.q, s.v, s.a);
    ASSERT_LT(relativeError(tau, ref), kTol) << "state " << k << "\nidmpc  " << tau.transpose()
                                             << "\nmujoco " << ref.transpose();
  }
}

TEST_P(DynamicsVsMujoco, MassMatrixMatchesFullM) {
  std::mt19937 rng(2);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    const MatrixX M = crba(*model_, *data_, s.q);
    const MatrixX ref = mj_->massMatrix(s.q);
    ASSERT_LT(relativeError(M, ref), kTol) << "state " << k;
  }
}

TEST_P(DynamicsVsMujoco, BiasMatchesNonlinearEffectsAndGravity) {
  std::mt19937 rng(3);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    ASSERT_LT(relativeError(nonLinearEffects(*model_, *data_, s.q, s.v), mj_->bias(s.q, s.v)),
              kTol)
        << "state " << k;
    ASSERT_LT(relativeError(computeGravity(*model_, *data_, s.q),
                            mj_->bias(s.q, VectorX::Zero(model_->nv))),
              kTol)
        << "state " << k;
  }
}

TEST_P(DynamicsVsMujoco, AbaMatchesForward) {
  std::mt19937 rng(4);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    const VectorX ddq = aba(*model_, *data_, s.q, s.v, s.tau);
    const VectorX ref = mj_->forwardDynamics(s.q, s.v, s.tau);
    ASSERT_LT(relativeError(ddq, ref), 1e3 * kTol) << "state " << k << "\nidmpc  "
                                                   << ddq.transpose() << "\nmujoco "
                                                   << ref.transpose();
    // The same through the inverse: RNEA of the computed acceleration gives tau back.
    ASSERT_LT(relativeError(rnea(*model_, *data_, s.q, s.v, ddq), s.tau), 1e-9);
  }
}

TEST_P(DynamicsVsMujoco, MinverseInvertsMassMatrix) {
  std::mt19937 rng(5);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    const MatrixX Minv = computeMinverse(*model_, *data_, s.q);
    const MatrixX ref = mj_->massMatrix(s.q);
    const MatrixX I = MatrixX::Identity(model_->nv, model_->nv);
    ASSERT_LT((Minv * ref - I).cwiseAbs().maxCoeff(), 1e-6) << "state " << k;
    ASSERT_LT(relativeError(Minv, ref.inverse()), 1e-6) << "state " << k;
  }
}

// The frames MuJoCo also has (bodies and sites of the same name).
std::vector<int> sharedFrames(const Model& model, const MujocoReference& mj) {
  std::vector<int> frames;
  for (size_t k = 1; k < model.frames.size(); ++k) {
    const Frame& fr = model.frames[k];
    if ((fr.kind == FrameKind::Body || fr.kind == FrameKind::Fixed ||
         fr.kind == FrameKind::Operational) &&
        mj.hasObject(fr.name)) {
      frames.push_back(static_cast<int>(k));
    }
  }
  return frames;
}

TEST_P(DynamicsVsMujoco, FramePlacementsVelocitiesJacobians) {
  const std::vector<int> frames = sharedFrames(*model_, *mj_);
  ASSERT_GE(frames.size(), static_cast<size_t>(model_->nbodies - 1));
  std::mt19937 rng(6);
  Matrix6X J(6, model_->nv);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    forwardKinematics(*model_, *data_, s.q, s.v);
    updateFramePlacements(*model_, *data_);
    computeJointJacobians(*model_, *data_, s.q);
    mj_->update(s.q, s.v);
    for (int f : frames) {
      const std::string& name = model_->frames[f].name;
      const SE3& oMf = data_->oMf[f];
      ASSERT_LT((oMf.p - mj_->position(name)).norm(), 1e-12) << name;
      ASSERT_LT((oMf.R - mj_->rotation(name)).norm(), 1e-12) << name;
      const Motion vf = frameVelocity(*model_, *data_, f, ReferenceFrame::LocalWorldAligned);
      const Motion ref = mj_->velocityWorldAligned(name);
      ASSERT_LT((vf.v - ref.v).norm() + (vf.w - ref.w).norm(), 1e-11) << name;
      getFrameJacobian(*model_, *data_, f, ReferenceFrame::LocalWorldAligned, J);
      ASSERT_LT((J - mj_->jacobianWorldAligned(name)).cwiseAbs().maxCoeff(), 1e-12) << name;
      ASSERT_LT((J * s.v - vf.toVector()).norm(), 1e-11) << name;
    }
  }
}

TEST_P(DynamicsVsMujoco, RneaAndAbaWithFrameForces) {
  // Point forces at (up to) four frames and one surface wrench, as mj_applyFT applies them.
  const std::vector<int> frames = sharedFrames(*model_, *mj_);
  std::vector<FrameForce> forces;
  for (size_t k = 0; k < frames.size() && forces.size() < 4; k += std::max<size_t>(1, frames.size() / 4)) {
    forces.push_back({frames[frames.size() - 1 - k], ContactType::Point});
  }
  forces.push_back({frames.back(), ContactType::Surface});
  std::mt19937 rng(7);
  for (int k = 0; k < kStates; ++k) {
    const State s = randomState(*model_, rng);
    const VectorX f = randomVector(totalDim(forces), rng, 20.0);
    const VectorX jtf = mj_->frameForcesGeneralized(*model_, s.q, forces, f);
    const VectorX tau = rnea(*model_, *data_, s.q, s.v, s.a, forces, f);
    const VectorX ref = mj_->inverseDynamics(s.q, s.v, s.a) - jtf;
    ASSERT_LT(relativeError(tau, ref), kTol) << "state " << k;
    const VectorX ddq = aba(*model_, *data_, s.q, s.v, s.tau, forces, f);
    const VectorX ddq_ref = mj_->forwardDynamics(s.q, s.v, s.tau + jtf);
    ASSERT_LT(relativeError(ddq, ddq_ref), 1e3 * kTol) << "state " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, DynamicsVsMujoco, ::testing::ValuesIn(allModelNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace idmpc::test

namespace idmpc::test {
namespace {

// The classical acceleration of a frame point is the time derivative of its world-aligned
// velocity along q(t) = q (+) (v t + a t^2 / 2), v(t) = v + a t (central differences).
class FrameAcceleration : public ::testing::TestWithParam<std::string> {};

TEST_P(FrameAcceleration, ClassicalAccelerationIsVelocityDerivative) {
  const Model model = loadModel(GetParam());
  Data data(model);
  std::mt19937 rng(8);
  const double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    const State s = randomState(model, rng);
    forwardKinematics(model, data, s.q, s.v, s.a);
    for (size_t f = 1; f < model.frames.size(); f += 3) {
      const int fr = static_cast<int>(f);
      const Motion acc = frameClassicalAcceleration(model, data, fr, ReferenceFrame::LocalWorldAligned);
      Vec6 vel[2];
      for (int side = 0; side < 2; ++side) {
        const double t = side == 0 ? -h : h;
        const VectorX qt = integrate(model, s.q, s.v * t + 0.5 * t * t * s.a);
        const VectorX vt = s.v + t * s.a;
        Data d2(model);
        forwardKinematics(model, d2, qt, vt);
        vel[side] = frameVelocity(model, d2, fr, ReferenceFrame::LocalWorldAligned).toVector();
      }
      const Vec6 fd = (vel[1] - vel[0]) / (2.0 * h);
      ASSERT_LT((fd - acc.toVector()).norm(), 1e-6 * (1.0 + fd.norm()))
          << model.frames[f].name << " state " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, FrameAcceleration, ::testing::ValuesIn(allModelNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace idmpc::test
