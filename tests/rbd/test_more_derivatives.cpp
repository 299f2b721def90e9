// Forward-dynamics derivatives, configuration-space Jacobians and frame-kinematics
// derivatives against central finite differences on the manifold; their vector-Jacobian
// products and structured products against the dense matrices.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "support/finite_differences.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

constexpr int kStates = 50;
constexpr double kFdTol = 1e-6;

// Frames to check kinematics on: the feet, or the last frame and a mid body.
std::vector<int> testFrames(const Model& model) {
  std::vector<int> frames;
  for (const FrameForce& f : testForces(model)) frames.push_back(f.frame);
  return frames;
}

double vjpError(const VectorX& vjp, const MatrixX& A, const VectorX& w) {
  return (vjp - A.transpose() * w).norm() / ((1.0 + A.norm()) * (1.0 + w.norm()));
}

class MoreDerivatives : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = std::make_unique<Model>(loadModel(GetParam())); }
  std::unique_ptr<Model> model_;
};

TEST_P(MoreDerivatives, AbaDerivativesMatchFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX ddq_df(model.nv, nf);
  std::mt19937 rng(31);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau);
    auto ddq = [&](const VectorX& q, const VectorX& v, const VectorX& tau) -> VectorX {
      return aba(model, fd, q, v, tau);
    };
    ASSERT_LT(relativeError(data.ddq, ddq(x.q, x.v, x.tau)), 1e-12);
    ASSERT_LT(relativeError(data.ddq_dq, fdConfiguration(model, x.q, [&](const VectorX& q) {
                              return ddq(q, x.v, x.tau);
                            })),
              kFdTol)
        << "state " << s;
    ASSERT_LT(relativeError(data.ddq_dv,
                            fdVector(x.v, [&](const VectorX& v) { return ddq(x.q, v, x.tau); })),
              kFdTol);
    ASSERT_LT(relativeError(data.Minv, fdVector(x.tau, [&](const VectorX& t) {
                              return ddq(x.q, x.v, t);
                            })),
              kFdTol);
    // With forces.
    const VectorX f = randomVector(nf, rng, 10.0);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau, forces, f, ddq_df);
    auto ddqf = [&](const VectorX& q, const VectorX& v, const VectorX& ff) -> VectorX {
      return aba(model, fd, q, v, x.tau, forces, ff);
    };
    ASSERT_LT(relativeError(data.ddq_dq, fdConfiguration(model, x.q, [&](const VectorX& q) {
                              return ddqf(q, x.v, f);
                            })),
              kFdTol)
        << "state " << s;
    ASSERT_LT(relativeError(data.ddq_dv,
                            fdVector(x.v, [&](const VectorX& v) { return ddqf(x.q, v, f); })),
              kFdTol);
    ASSERT_LT(relativeError(ddq_df, fdVector(f, [&](const VectorX& ff) {
                              return ddqf(x.q, x.v, ff);
                            })),
              kFdTol);
  }
}

TEST_P(MoreDerivatives, AbaVjpEqualsFullMatrices) {
  const Model& model = *model_;
  Data data(model), vjp(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX ddq_df(model.nv, nf);
  VectorX wdq(model.nv), wdv(model.nv), wdt(model.nv), wdf(nf);
  std::mt19937 rng(32);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    const VectorX w = randomVector(model.nv, rng);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau);
    aba(model, vjp, x.q, x.v, x.tau);
    abaVjpAfterAba(model, vjp, w, wdq, wdv, wdt);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
    ASSERT_LT(relativeError(vjp.ddq, data.ddq), 1e-10);
    // abaVjpAfterAba keeps the factorisation of the aba pass.
    const VectorX w2 = randomVector(model.nv, rng);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w2), data.Minv * w2), 1e-10);
    abaVjpAfterAba(model, vjp, w2, wdq, wdv, wdt);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w2), 1e-10);
    ASSERT_LT(relativeError(minvTimes(model, vjp, x.q, w), data.Minv * w), 1e-10);
    // minvTimes leaves a factorisation at q too.
    ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w2), data.Minv * w2), 1e-10);
    const VectorX f = randomVector(nf, rng, 10.0);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau, forces, f, ddq_df);
    aba(model, vjp, x.q, x.v, x.tau, forces, f);
    abaVjpAfterAba(model, vjp, forces, f, w, wdq, wdv, wdt, wdf);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
    ASSERT_LT(vjpError(wdf, ddq_df, w), 1e-10);
  }
}

// computeAbaDerivatives leaves aba()'s factorisation in body axes (computeMinverse works in its
// own world-axes workspace), so the products after aba() also follow it, on the same data:
// before, computeMinverse overwrote Yaba, U and Dinv with world-axes values.
TEST_P(MoreDerivatives, AfterAbaProductsFollowAbaDerivatives) {
  const Model& model = *model_;
  Data data(model), ref(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX ddq_df(model.nv, nf);
  VectorX wdq(model.nv), wdv(model.nv), wdt(model.nv), wdf(nf);
  std::mt19937 rng(38);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    const VectorX w = randomVector(model.nv, rng);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau);
    const VectorX minv_w = minvTimes(model, ref, x.q, w);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, data, w), minv_w), 1e-12) << "state " << s;
    abaVjpAfterAba(model, data, w, wdq, wdv, wdt);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
    const VectorX f = randomVector(nf, rng, 10.0);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau, forces, f, ddq_df);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, data, w), minv_w), 1e-12);
    abaVjpAfterAba(model, data, forces, f, w, wdq, wdv, wdt, wdf);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdf, ddq_df, w), 1e-10);
    // computeMinverse at the same q between aba() and the products leaves them alone; at
    // another q it makes them throw.
    aba(model, data, x.q, x.v, x.tau);
    computeMinverse(model, ref, x.q);
    ASSERT_LT(relativeError(computeMinverse(model, data, x.q), ref.Minv), 1e-12);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, data, w), minv_w), 1e-12);
    const VectorX q2 = randomState(model, rng).q;
    computeMinverse(model, data, q2);
    EXPECT_THROW(minvTimesAfterAba(model, data, w), Error);
  }
}

// M^-1 w and the FD products on the factorisation of a preceding aba() call, against the dense
// matrices; several cotangents on one aba pass, and data.ddq left as FD.
TEST_P(MoreDerivatives, AfterAbaProductsEqualFullMatrices) {
  const Model& model = *model_;
  Data data(model), vjp(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX ddq_df(model.nv, nf);
  VectorX wdq(model.nv), wdv(model.nv), wdt(model.nv), wdf(nf);
  std::mt19937 rng(36);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau);
    const VectorX w0 = randomVector(model.nv, rng);
    // FD, then M^-1 w and the products on its factorisation.
    ASSERT_LT(relativeError(aba(model, vjp, x.q, x.v, x.tau), data.ddq), 1e-10);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w0), data.Minv * w0), 1e-10);
    abaVjpAfterAba(model, vjp, w0, wdq, wdv, wdt);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w0), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w0), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w0), 1e-10);
    const VectorX ddq = aba(model, vjp, x.q, x.v, x.tau);
    for (int r = 0; r < 2; ++r) {
      const VectorX w = randomVector(model.nv, rng);
      ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w), data.Minv * w), 1e-10)
          << "state " << s;
      abaVjpAfterAba(model, vjp, w, wdq, wdv, wdt);
      ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
      ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
      ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
      ASSERT_EQ(vjp.ddq, ddq);
    }
    const VectorX f = randomVector(nf, rng, 10.0);
    computeAbaDerivatives(model, data, x.q, x.v, x.tau, forces, f, ddq_df);
    ASSERT_LT(relativeError(aba(model, vjp, x.q, x.v, x.tau, forces, f), data.ddq), 1e-10);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w0), data.Minv * w0), 1e-10);
    abaVjpAfterAba(model, vjp, forces, f, w0, wdq, wdv, wdt, wdf);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w0), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w0), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w0), 1e-10);
    ASSERT_LT(vjpError(wdf, ddq_df, w0), 1e-10);
    const VectorX ddqf = aba(model, vjp, x.q, x.v, x.tau, forces, f);
    for (int r = 0; r < 2; ++r) {
      const VectorX w = randomVector(model.nv, rng);
      ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w), data.Minv * w), 1e-10);
      abaVjpAfterAba(model, vjp, forces, f, w, wdq, wdv, wdt, wdf);
      ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
      ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
      ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
      ASSERT_LT(vjpError(wdf, ddq_df, w), 1e-10);
      ASSERT_EQ(vjp.ddq, ddqf);
    }
  }
}

// A tree with the joint placements the test models lack: tilted axes under rotated placements,
// a prismatic joint and a free-flyer below the root, and a branch; contact frames on three bodies.
Model mixedJointsModel() {
  Model m;
  const auto inertia = [](double mass, const Vec3& com) {
    return Inertia::FromMassComInertia(mass, com, Vec3(0.02, 0.03, 0.025).asDiagonal());
  };
  const auto rotation = [](double angle, const Vec3& axis) {
    return Mat3(Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix());
  };
  const int b1 = m.addBody(0, JointKind::Revolute, Vec3(0.6, 0.0, 0.8),
                           SE3(rotation(0.4, Vec3(1, 2, 3)), Vec3(0.1, 0.0, 0.2)),
                           inertia(1.5, Vec3(0.0, 0.05, 0.1)), "j1", "b1");
  const int b2 = m.addBody(b1, JointKind::Prismatic, Vec3(0.0, 0.6, 0.8),
                           SE3(rotation(-0.7, Vec3(0, 1, 1)), Vec3(0.0, 0.1, 0.3)),
                           inertia(1.0, Vec3(0.02, 0.0, 0.05)), "j2", "b2");
  const int b3 = m.addBody(b2, JointKind::FreeFlyer, Vec3::UnitZ(),
                           SE3(rotation(0.3, Vec3(1, 0, 1)), Vec3(0.05, 0.0, 0.2)),
                           inertia(0.8, Vec3(0.0, 0.03, 0.0)), "j3", "b3");
  const int b4 = m.addBody(b3, JointKind::Revolute, Vec3::UnitX(),
                           SE3(Mat3::Identity(), Vec3(0.0, 0.0, 0.25)),
                           inertia(0.5, Vec3(0.0, 0.0, 0.1)), "j4", "b4");
  const int b5 = m.addBody(b1, JointKind::Prismatic, Vec3::UnitZ(),
                           SE3(Mat3::Identity(), Vec3(0.2, 0.0, 0.0)),
                           inertia(0.7, Vec3(0.1, 0.0, 0.0)), "j5", "b5");
  m.addFrame(
      Frame{"tip4", b4, SE3(Mat3::Identity(), Vec3(0.0, 0.05, 0.2)), FrameKind::Operational});
  m.addFrame(Frame{"pad3", b3, SE3(rotation(0.5, Vec3(0, 0, 1)), Vec3(0.1, 0.0, 0.0)),
                   FrameKind::Operational});
  m.addFrame(Frame{"tip5", b5, SE3(Mat3::Identity(), Vec3(0.0, 0.0, 0.1)), FrameKind::Operational});
  return m;
}

TEST(MixedJoints, LocalProductsEqualFullMatrices) {
  const Model model = mixedJointsModel();
  Data data(model), vjp(model), fd(model);
  const std::vector<FrameForce> forces = {{model.frameIndex("tip4"), ContactType::Point},
                                          {model.frameIndex("pad3"), ContactType::Surface},
                                          {model.frameIndex("tip5"), ContactType::Point}};
  const int nf = totalDim(forces);
  MatrixX ddq_df(model.nv, nf), dtau_df(model.nv, nf);
  VectorX wdq(model.nv), wdv(model.nv), wdt(model.nv), wdf(nf);
  std::mt19937 rng(37);
  for (int s = 0; s < 20; ++s) {
    const State x = randomState(model, rng);
    const VectorX w = randomVector(model.nv, rng);
    const VectorX f = randomVector(nf, rng, 10.0);
    // The dense references on this model, against finite differences.
    computeAbaDerivatives(model, data, x.q, x.v, x.tau, forces, f, ddq_df);
    auto ddqf = [&](const VectorX& q, const VectorX& v, const VectorX& ff) -> VectorX {
      return aba(model, fd, q, v, x.tau, forces, ff);
    };
    ASSERT_LT(relativeError(data.ddq_dq, fdConfiguration(model, x.q, [&](const VectorX& q) {
                              return ddqf(q, x.v, f);
                            })),
              kFdTol);
    ASSERT_LT(relativeError(data.ddq_dv,
                            fdVector(x.v, [&](const VectorX& v) { return ddqf(x.q, v, f); })),
              kFdTol);
    ASSERT_LT(relativeError(ddq_df, fdVector(f, [&](const VectorX& ff) {
                              return ddqf(x.q, x.v, ff);
                            })),
              kFdTol);
    // FD products, with forces.
    aba(model, vjp, x.q, x.v, x.tau, forces, f);
    ASSERT_LT(relativeError(minvTimesAfterAba(model, vjp, w), data.Minv * w), 1e-10);
    abaVjpAfterAba(model, vjp, forces, f, w, wdq, wdv, wdt, wdf);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10) << "state " << s;
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
    ASSERT_LT(vjpError(wdf, ddq_df, w), 1e-10);
    // Without forces.
    computeAbaDerivatives(model, data, x.q, x.v, x.tau);
    aba(model, vjp, x.q, x.v, x.tau);
    abaVjpAfterAba(model, vjp, w, wdq, wdv, wdt);
    ASSERT_LT(vjpError(wdq, data.ddq_dq, w), 1e-10);
    ASSERT_LT(vjpError(wdv, data.ddq_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdt, data.Minv, w), 1e-10);
    // ID products, with and without forces.
    computeRneaDerivatives(model, data, x.q, x.v, x.a, forces, f, dtau_df);
    rnea(model, vjp, x.q, x.v, x.a, forces, f);
    rneaVjp(model, vjp, x.v, x.a, forces, f, w, wdq, wdv, wdt, wdf);
    ASSERT_LT(vjpError(wdq, data.dtau_dq, w), 1e-10);
    ASSERT_LT(vjpError(wdv, data.dtau_dv, w), 1e-10);
    ASSERT_LT(vjpError(wdt, data.M, w), 1e-10);
    ASSERT_LT(vjpError(wdf, dtau_df, w), 1e-10);
    computeRneaDerivatives(model, data, x.q, x.v, x.a);
    rnea(model, vjp, x.q, x.v, x.a);
    rneaVjp(model, vjp, x.v, x.a, w, wdq, wdv, wdt);
    ASSERT_LT(vjpError(wdq, data.dtau_dq, w), 1e-10);
    ASSERT_LT(vjpError(wdv, data.dtau_dv, w), 1e-10);
  }
}

TEST_P(MoreDerivatives, ConfigurationJacobiansMatchFiniteDifferences) {
  const Model& model = *model_;
  const int nv = model.nv;
  MatrixX J(nv, nv), Jp(nv, nv), Jm(nv, nv);
  VectorX out(nv);
  std::mt19937 rng(33);
  for (int s = 0; s < kStates; ++s) {
    const VectorX q = randomConfiguration(model, rng);
    const VectorX v = randomVector(nv, rng);
    const VectorX q1 = integrate(model, q, randomVector(nv, rng));
    // d (q (+) v)/dq and /dv: differences taken at the result, in its tangent space.
    const VectorX qv = integrate(model, q, v);
    dIntegrateDq(model, q, v, J);
    ASSERT_LT(relativeError(J, fdConfiguration(model, q, [&](const VectorX& qq) {
                              return difference(model, qv, integrate(model, qq, v));
                            })),
              kFdTol);
    dIntegrateDv(model, q, v, J);
    ASSERT_LT(relativeError(J, fdVector(v, [&](const VectorX& vv) {
                              return difference(model, qv, integrate(model, q, vv));
                            })),
              kFdTol);
    dDifferenceDq0(model, q, q1, Jm);
    ASSERT_LT(relativeError(Jm, fdConfiguration(model, q, [&](const VectorX& qq) {
                              return difference(model, qq, q1);
                            })),
              kFdTol);
    dDifferenceDq1(model, q, q1, Jp);
    ASSERT_LT(relativeError(Jp, fdConfiguration(model, q1, [&](const VectorX& qq) {
                              return difference(model, q, qq);
                            })),
              kFdTol);
    // The costate products against the dense matrices.
    const VectorX x = randomVector(nv, rng);
    dDifferenceDq1InverseTransposeTimes(model, q, q1, x, out);
    ASSERT_LT((out - Jp.transpose().lu().solve(x)).norm(), 1e-10 * (1.0 + x.norm()));
    dDifferenceDq0TransposeTimes(model, q, q1, x, out);
    ASSERT_LT((out - Jm.transpose() * x).norm(), 1e-10 * (1.0 + x.norm()));
  }
}

TEST_P(MoreDerivatives, FramePointDerivativesMatchFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd(model);
  const int nv = model.nv;
  Matrix3X dp(3, nv), dpd(3, nv), dpdd(3, nv), dpddv(3, nv);
  VectorX odq(nv), odv(nv), oda(nv);
  std::mt19937 rng(34);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    computeKinematicsWorld(model, data, x.q, x.v, x.a);
    for (int frame : testFrames(model)) {
      auto point = [&](const VectorX& q, const VectorX& v, const VectorX& a, int what) -> VectorX {
        computeKinematicsWorld(model, fd, q, v, a);
        if (what == 0) return framePointPosition(model, fd, frame);
        if (what == 1) return framePointVelocity(model, fd, frame);
        return framePointAcceleration(model, fd, frame);
      };
      // Values against the local-frame algorithms.
      forwardKinematics(model, fd, x.q, x.v, x.a);
      ASSERT_LT((framePointVelocity(model, data, frame) -
                 frameVelocity(model, fd, frame, ReferenceFrame::LocalWorldAligned).v)
                    .norm(),
                1e-12);
      ASSERT_LT((framePointAcceleration(model, data, frame) -
                 frameClassicalAcceleration(model, fd, frame, ReferenceFrame::LocalWorldAligned).v)
                    .norm(),
                1e-10);
      framePointDerivatives(model, data, frame, dp, dpd, dpdd, dpddv);
      const auto fq = [&](int what) {
        return fdConfiguration(model, x.q, [&](const VectorX& q) { return point(q, x.v, x.a, what); });
      };
      ASSERT_LT(relativeError(dp, fq(0)), kFdTol) << model.frames[frame].name;
      ASSERT_LT(relativeError(dpd, fq(1)), kFdTol) << model.frames[frame].name;
      ASSERT_LT(relativeError(dpdd, fq(2)), kFdTol) << model.frames[frame].name;
      ASSERT_LT(relativeError(dp, fdVector(x.v, [&](const VectorX& v) { return point(x.q, v, x.a, 1); })),
                kFdTol);
      ASSERT_LT(relativeError(dpddv, fdVector(x.v, [&](const VectorX& v) { return point(x.q, v, x.a, 2); })),
                kFdTol);
      ASSERT_LT(relativeError(dp, fdVector(x.a, [&](const VectorX& a) { return point(x.q, x.v, a, 2); })),
                kFdTol);
      // The Baumgarte-weighted VJP against the matrices.
      const Vec3 w = randomVector(3, rng);
      const double cp = 400.0, cv = 20.0, ca = 1.0;
      odq.setZero();
      odv.setZero();
      oda.setZero();
      framePointVjp(model, data, frame, w, cp, cv, ca, odq, odv, oda);
      const MatrixX Dq = cp * dp + cv * dpd + ca * dpdd;
      const MatrixX Dv = cv * dp + ca * dpddv;
      ASSERT_LT(vjpError(odq, Dq, w), 1e-10);
      ASSERT_LT(vjpError(odv, Dv, w), 1e-10);
      ASSERT_LT(vjpError(oda, ca * dp, w), 1e-10);
    }
  }
}

TEST_P(MoreDerivatives, FrameSurfaceDerivativesMatchFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd(model);
  const int nv = model.nv;
  Matrix6X dVq(6, nv), dVv(6, nv), dAq(6, nv), dAv(6, nv), Jl(6, nv);
  VectorX odq(nv), odv(nv), oda(nv);
  std::mt19937 rng(35);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    computeKinematicsWorld(model, data, x.q, x.v, x.a);
    for (int frame : testFrames(model)) {
      auto motion = [&](const VectorX& q, const VectorX& v, const VectorX& a, bool acc) -> VectorX {
        computeKinematicsWorld(model, fd, q, v, a);
        return (acc ? frameSurfaceAcceleration(model, fd, frame) : frameSurfaceVelocity(model, fd, frame))
            .toVector();
      };
      forwardKinematics(model, fd, x.q, x.v, x.a);
      ASSERT_LT((frameSurfaceVelocity(model, data, frame).toVector() -
                 frameVelocity(model, fd, frame, ReferenceFrame::Local).toVector())
                    .norm(),
                1e-12);
      ASSERT_LT((frameSurfaceAcceleration(model, data, frame).toVector() -
                 frameAcceleration(model, fd, frame, ReferenceFrame::Local).toVector())
                    .norm(),
                1e-10);
      frameSurfaceDerivatives(model, data, frame, dVq, dVv, dAq, dAv);
      computeFrameJacobian(model, fd, x.q, frame, ReferenceFrame::Local, Jl);
      ASSERT_LT(relativeError(dVv, Jl), 1e-12);
      ASSERT_LT(relativeError(dVq, fdConfiguration(model, x.q, [&](const VectorX& q) {
                                return motion(q, x.v, x.a, false);
                              })),
                kFdTol);
      ASSERT_LT(relativeError(dAq, fdConfiguration(model, x.q, [&](const VectorX& q) {
                                return motion(q, x.v, x.a, true);
                              })),
                kFdTol);
      ASSERT_LT(relativeError(dAv, fdVector(x.v, [&](const VectorX& v) { return motion(x.q, v, x.a, true); })),
                kFdTol);
      ASSERT_LT(relativeError(Jl, fdVector(x.a, [&](const VectorX& a) { return motion(x.q, x.v, a, true); })),
                kFdTol);
      const Vec6 w = randomVector(6, rng);
      const double cp = 400.0, cv = 20.0, ca = 1.0;
      odq.setZero();
      odv.setZero();
      oda.setZero();
      frameSurfaceVjp(model, data, frame, w, cp, cv, ca, odq, odv, oda);
      ASSERT_LT(vjpError(odq, cp * Jl + cv * dVq + ca * dAq, w), 1e-10);
      ASSERT_LT(vjpError(odv, cv * Jl + ca * dAv, w), 1e-10);
      ASSERT_LT(vjpError(oda, ca * Jl, w), 1e-10);
    }
  }
}

std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(Models, MoreDerivatives, ::testing::ValuesIn(allModelNames()), paramName);

}  // namespace
}  // namespace idmpc::test
