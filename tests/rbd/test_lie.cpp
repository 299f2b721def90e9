// Lie groups: exp/log of SO(3) and SE(3) against Eigen's AngleAxis and a matrix exponential,
// their right Jacobians against central finite differences on the manifold, and the
// configuration-space operations (integrate, difference, neutral, random, normalize) over
// every test model.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/spatial/lie.hpp"
#include "support/random_state.hpp"

namespace idmpc {
namespace {

using test::randomVector;
using test::relativeError;

// Small angles around the series/closed-form switches of the implementation, and angles
// close to pi where log3 changes method.
const std::vector<double> kTinyAngles = {1e-9, 1e-6, 1e-3, 0.05, 0.15, 0.3};
const std::vector<double> kNearPiAngles = {M_PI - 1e-3, M_PI - 1e-6};  // for exp3

Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Vec3(normal(rng), normal(rng), normal(rng)).normalized();
}

// A rotation vector with a random axis and an angle uniform in (0, max_angle).
Vec3 randomRotationVector(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> angle(0.0, max_angle);
  return angle(rng) * randomUnit(rng);
}

// A rotation uniform on SO(3), from a normalised Gaussian quaternion (independent of exp3).
Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Quat(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
}

Vec6 toVec(const Motion& m) { return m.toVector(); }

// exp of a 4x4 matrix by scaling and squaring of its Taylor series: a reference for exp6
// that shares nothing with the closed forms.
Eigen::Matrix4d expm(const Eigen::Matrix4d& A) {
  int s = 0;
  double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.125) {
    norm *= 0.5;
    ++s;
  }
  const Eigen::Matrix4d B = A / std::pow(2.0, s);
  Eigen::Matrix4d E = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int k = 1; k <= 20; ++k) {
    term = (term * B / k).eval();
    E += term;
  }
  for (int k = 0; k < s; ++k) E = (E * E).eval();
  return E;
}

Eigen::Matrix4d hat(const Vec6& nu) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = skew(nu.tail<3>());
  X.topRightCorner<3, 1>() = nu.head<3>();
  return X;
}

double rotationError(const Mat3& A, const Mat3& B) { return (A - B).cwiseAbs().maxCoeff(); }

void expectRotation(const Mat3& R, double tol = 1e-14) {
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(), tol);
  EXPECT_NEAR(R.determinant(), 1.0, tol);
}

// Jr(x) by central differences of the definition exp(x + dx) = exp(x) exp(Jr(x) dx):
// column k is [log(exp(x)^-1 exp(x + eps e_k)) - log(exp(x)^-1 exp(x - eps e_k))] / (2 eps).
Mat3 numericJexp3(const Vec3& x, double eps = 1e-6) {
  Mat3 J;
  const Mat3 Rt = exp3(x).transpose();
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = eps * Vec3::Unit(k);
    J.col(k) = (log3(Rt * exp3(x + e)) - log3(Rt * exp3(x - e))) / (2.0 * eps);
  }
  return J;
}
Mat6 numericJexp6(const Vec6& x, double eps = 1e-6) {
  Mat6 J;
  const SE3 Minv = exp6(x).inverse();
  for (int k = 0; k < 6; ++k) {
    const Vec6 e = eps * Vec6::Unit(k);
    J.col(k) = (toVec(log6(Minv * exp6(Vec6(x + e)))) - toVec(log6(Minv * exp6(Vec6(x - e))))) /
               (2.0 * eps);
  }
  return J;
}
// Jlog(x): the derivative of log(exp(x) exp(d)) at d = 0.
Mat3 numericJlog3(const Vec3& x, double eps = 1e-6) {
  Mat3 J;
  const Mat3 R = exp3(x);
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = eps * Vec3::Unit(k);
    J.col(k) = (log3(R * exp3(e)) - log3(R * exp3(-e))) / (2.0 * eps);
  }
  return J;
}
Mat6 numericJlog6(const Vec6& x, double eps = 1e-6) {
  Mat6 J;
  const SE3 M = exp6(x);
  for (int k = 0; k < 6; ++k) {
    const Vec6 e = eps * Vec6::Unit(k);
    J.col(k) = (toVec(log6(M * exp6(e))) - toVec(log6(M * exp6(Vec6(-e))))) / (2.0 * eps);
  }
  return J;
}

// The points at which the Jacobians are checked: random vectors, and tiny-angle ones.
std::vector<Vec3> jacobianPoints3(std::mt19937& rng) {
  std::vector<Vec3> points;
  for (int t = 0; t < 20; ++t) points.push_back(randomRotationVector(rng, 2.8));
  for (double a : kTinyAngles) points.push_back(a * randomUnit(rng));
  points.push_back(Vec3::Zero());
  return points;
}
std::vector<Vec6> jacobianPoints6(std::mt19937& rng) {
  std::vector<Vec6> points;
  for (const Vec3& w : jacobianPoints3(rng)) {
    Vec6 nu;
    nu << randomVector(3, rng, 2.0), w;
    points.push_back(nu);
  }
  return points;
}

// ------------------------------------------------------------------ SO(3)

TEST(Exp3, IsARotationMatchingAngleAxis) {
  std::mt19937 rng(101);
  std::vector<Vec3> ws;
  for (int t = 0; t < 50; ++t) ws.push_back(randomRotationVector(rng, 3.0 * M_PI));
  for (double a : kTinyAngles) ws.push_back(a * randomUnit(rng));
  for (double a : kNearPiAngles) ws.push_back(a * randomUnit(rng));
  for (const Vec3& w : ws) {
    const Mat3 R = exp3(w);
    expectRotation(R);
    const Mat3 expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT(rotationError(R, expected), 1e-14) << "w = " << w.transpose();
  }
  EXPECT_EQ(exp3(Vec3::Zero()), Mat3::Identity());
}

TEST(Exp3, RotatesAboutItsAxis) {
  // A quarter turn about +y takes +z to +x; about +z takes +x to +y.
  EXPECT_LT((exp3(M_PI_2 * Vec3::UnitY()) * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-15);
  EXPECT_LT((exp3(M_PI_2 * Vec3::UnitZ()) * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  std::mt19937 rng(102);
  const Vec3 w = randomRotationVector(rng, 3.0);
  EXPECT_LT((exp3(w) * w - w).norm(), 1e-14);
}

// The log is ill-conditioned near angle pi: a rounding error e in R moves the angle by about
// e / sin(angle) ~ e / delta, delta = pi - angle. A correct double-precision log3 stays
// within a small multiple of eps / delta; this is the bound the tests allow (with a margin
// of about 500 eps), plus an absolute floor.
double logTolerance(double angle) {
  const double delta = std::max(M_PI - angle, 1e-300);
  return 1e-13 * (1.0 + 1.0 / delta);
}

// The angle of R, from Eigen (independent of log3).
double angleOf(const Mat3& R) { return Eigen::AngleAxisd(R).angle(); }

// Distances from pi at which the near-pi tests check log3: on both sides of the
// implementation's 1e-4 switch and up to where the plain formula is well conditioned.
const std::vector<double> kNearPiDeltas = {1e-7, 1e-6, 1e-5, 5e-5, 1.1e-4, 2e-4,
                                           1e-3, 3e-3, 1e-2, 3e-2};

TEST(Log3, InvertsExp3) {
  // Angles up to pi - 0.05 here; closer to pi in Log3NearPi.
  std::mt19937 rng(103);
  for (int t = 0; t < 100; ++t) {
    const Vec3 w = randomRotationVector(rng, M_PI - 0.05);
    EXPECT_LT((log3(exp3(w)) - w).norm(), logTolerance(w.norm())) << "w = " << w.transpose();
  }
}

TEST(Log3, InvertsExp3AtTinyAngles) {
  std::mt19937 rng(104);
  for (double a : kTinyAngles) {
    for (int t = 0; t < 10; ++t) {
      const Vec3 w = a * randomUnit(rng);
      const Vec3 back = log3(exp3(w));
      // Relative to |w|: the tiny angles must keep all their digits.
      EXPECT_LT((back - w).norm(), 1e-12 * w.norm()) << "angle " << a;
    }
  }
  EXPECT_EQ(log3(Mat3::Identity()), Vec3::Zero());
}

TEST(Log3, Exp3InvertsLog3) {
  // Rotations uniform on SO(3) with angle below pi - 0.05 (closer to pi: Log3NearPi), and
  // tiny angles.
  std::mt19937 rng(106);
  std::vector<Mat3> rotations;
  while (rotations.size() < 100) {
    const Mat3 R = randomRotation(rng);
    if (angleOf(R) < M_PI - 0.05) rotations.push_back(R);
  }
  for (double a : kTinyAngles) {
    rotations.push_back(Eigen::AngleAxisd(a, randomUnit(rng)).toRotationMatrix());
  }
  for (const Mat3& R : rotations) {
    const Vec3 w = log3(R);
    EXPECT_LE(w.norm(), M_PI + 1e-12);
    EXPECT_NEAR(w.norm(), angleOf(R), logTolerance(angleOf(R)));
    EXPECT_LT(rotationError(exp3(w), R), logTolerance(angleOf(R)))
        << "R =\n" << R << "\nlog3 = " << w.transpose();
  }
}

TEST(Log3NearPi, InvertsExp3) {
  std::mt19937 rng(105);
  for (double delta : kNearPiDeltas) {
    double worst = 0.0;
    Vec3 worst_w = Vec3::Zero();
    for (int t = 0; t < 20; ++t) {
      const Vec3 w = (M_PI - delta) * randomUnit(rng);
      const double err = (log3(exp3(w)) - w).norm();
      if (err > worst) {
        worst = err;
        worst_w = w;
      }
      EXPECT_LE(log3(exp3(w)).norm(), M_PI + 1e-12);
    }
    EXPECT_LT(worst, logTolerance(M_PI - delta))
        << "|log3(exp3(w)) - w| at angle pi - " << delta << ", w = " << worst_w.transpose();
  }
}

TEST(Log3NearPi, Exp3InvertsLog3) {
  std::mt19937 rng(107);
  for (double delta : kNearPiDeltas) {
    double worst = 0.0;
    for (int t = 0; t < 20; ++t) {
      const Mat3 R = Eigen::AngleAxisd(M_PI - delta, randomUnit(rng)).toRotationMatrix();
      worst = std::max(worst, rotationError(exp3(log3(R)), R));
    }
    EXPECT_LT(worst, logTolerance(M_PI - delta))
        << "|exp3(log3(R)) - R| at angle pi - " << delta;
  }
}

TEST(Log3NearPi, ExactHalfTurn) {
  // At exactly pi the axis sign is free, but exp3 must give back the rotation.
  std::mt19937 rng(108);
  std::vector<Vec3> axes = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                            Vec3(1.0, 1.0, 0.0).normalized(), Vec3(0.0, -1.0, 1.0).normalized()};
  for (int t = 0; t < 10; ++t) axes.push_back(randomUnit(rng));
  for (const Vec3& u : axes) {
    const Mat3 R = Eigen::AngleAxisd(M_PI, u).toRotationMatrix();
    const Vec3 w = log3(R);
    EXPECT_NEAR(w.norm(), M_PI, 1e-7) << "axis " << u.transpose();
    EXPECT_NEAR(std::abs(w.normalized().dot(u)), 1.0, 1e-12) << "axis " << u.transpose();
    EXPECT_LT(rotationError(exp3(w), R), 1e-7) << "axis " << u.transpose();
  }
}

TEST(Jexp3, MatchesFiniteDifferences) {
  std::mt19937 rng(111);
  for (const Vec3& x : jacobianPoints3(rng)) {
    EXPECT_LT(relativeError(Jexp3(x), numericJexp3(x)), 1e-6) << "x = " << x.transpose();
  }
}

TEST(Jexp3, IsTheRightJacobian) {
  // First order: exp(x + dx) = exp(x) exp(Jr dx), with the error second order in dx.
  std::mt19937 rng(112);
  const Vec3 x = randomRotationVector(rng, 2.5);
  const Vec3 d = randomUnit(rng);
  const double e1 = rotationError(exp3(x + 1e-3 * d), exp3(x) * exp3(Jexp3(x) * (1e-3 * d)));
  const double e2 = rotationError(exp3(x + 2e-3 * d), exp3(x) * exp3(Jexp3(x) * (2e-3 * d)));
  EXPECT_LT(e1, 1e-5);
  EXPECT_NEAR(e2 / e1, 4.0, 0.2);  // quadratic in the step
  // The left Jacobian (exp(x + dx) = exp(Jl dx) exp(x)) is Jr(-x): Jr(x) != Jr(-x) here.
  EXPECT_GT(relativeError(Jexp3(x), Jexp3(Vec3(-x))), 1e-2);
}

TEST(Jlog3, InvertsJexp3) {
  std::mt19937 rng(113);
  for (const Vec3& x : jacobianPoints3(rng)) {
    const Mat3 product = Jlog3(x) * Jexp3(x);
    EXPECT_LT(relativeError(product, Mat3::Identity()), 1e-12) << "x = " << x.transpose();
  }
}

TEST(Jlog3, MatchesFiniteDifferences) {
  std::mt19937 rng(114);
  for (const Vec3& x : jacobianPoints3(rng)) {
    EXPECT_LT(relativeError(Jlog3(x), numericJlog3(x)), 1e-6) << "x = " << x.transpose();
  }
}

// ------------------------------------------------------------------ SE(3)

TEST(Exp6, MatchesMatrixExponential) {
  std::mt19937 rng(201);
  std::vector<Vec6> nus;
  for (int t = 0; t < 50; ++t) {
    Vec6 nu;
    nu << randomVector(3, rng, 2.0), randomRotationVector(rng, 3.0);
    nus.push_back(nu);
  }
  for (double a : kTinyAngles) {
    Vec6 nu;
    nu << randomVector(3, rng, 2.0), a * randomUnit(rng);
    nus.push_back(nu);
  }
  for (const Vec6& nu : nus) {
    const SE3 M = exp6(nu);
    const Eigen::Matrix4d E = expm(hat(nu));
    expectRotation(M.R);
    EXPECT_LT(rotationError(M.R, E.topLeftCorner<3, 3>()), 1e-13) << nu.transpose();
    EXPECT_LT((M.p - E.topRightCorner<3, 1>()).norm(), 1e-13) << nu.transpose();
    EXPECT_LT(rotationError(M.R, exp3(nu.tail<3>())), 1e-15);
  }
}

TEST(Exp6, PureTranslationAndPureRotation) {
  const Vec3 v(0.3, -1.2, 2.0);
  Vec6 nu;
  nu << v, Vec3::Zero();
  EXPECT_TRUE(exp6(nu).isApprox(SE3(Mat3::Identity(), v), 1e-15));
  // A rotation about z with a velocity along z: a screw, advancing by v_z along the axis.
  nu << 0.0, 0.0, 0.7, 0.0, 0.0, 1.1;
  const SE3 M = exp6(nu);
  EXPECT_LT((M.p - Vec3(0.0, 0.0, 0.7)).norm(), 1e-15);
  EXPECT_LT(rotationError(M.R, Eigen::AngleAxisd(1.1, Vec3::UnitZ()).toRotationMatrix()), 1e-15);
}

TEST(Log6, InvertsExp6) {
  std::mt19937 rng(202);
  std::vector<Vec6> nus;
  for (int t = 0; t < 100; ++t) {
    Vec6 nu;
    nu << randomVector(3, rng, 2.0), randomRotationVector(rng, M_PI - 0.05);
    nus.push_back(nu);
  }
  for (double a : kTinyAngles) {
    Vec6 nu;
    nu << randomVector(3, rng, 2.0), a * randomUnit(rng);
    nus.push_back(nu);
  }
  for (const Vec6& nu : nus) {
    const double tol = logTolerance(nu.tail<3>().norm()) * (1.0 + nu.norm());
    EXPECT_LT((toVec(log6(exp6(nu))) - nu).norm(), tol) << nu.transpose();
  }
  EXPECT_EQ(toVec(log6(SE3::Identity())), Vec6::Zero());
}

TEST(Log6, Exp6InvertsLog6) {
  std::mt19937 rng(203);
  int count = 0;
  while (count < 100) {
    const SE3 M(randomRotation(rng), randomVector(3, rng, 3.0));
    if (angleOf(M.R) > M_PI - 0.05) continue;  // near pi: Log6NearPi
    ++count;
    const SE3 back = exp6(log6(M));
    const double tol = logTolerance(angleOf(M.R));
    EXPECT_LT(rotationError(back.R, M.R), tol);
    EXPECT_LT((back.p - M.p).norm(), tol * (1.0 + M.p.norm()));
  }
  for (double a : kTinyAngles) {
    const SE3 M(Eigen::AngleAxisd(a, randomUnit(rng)).toRotationMatrix(), randomVector(3, rng));
    EXPECT_TRUE(exp6(log6(M)).isApprox(M, 1e-12)) << "angle " << a;
  }
}

TEST(Log6NearPi, RoundTrips) {
  std::mt19937 rng(208);
  for (double delta : kNearPiDeltas) {
    double worst_nu = 0.0, worst_M = 0.0;
    for (int t = 0; t < 20; ++t) {
      Vec6 nu;
      nu << randomVector(3, rng, 1.0), (M_PI - delta) * randomUnit(rng);
      worst_nu = std::max(worst_nu, (toVec(log6(exp6(nu))) - nu).norm() / (1.0 + nu.norm()));
      const SE3 M(Eigen::AngleAxisd(M_PI - delta, randomUnit(rng)).toRotationMatrix(),
                  randomVector(3, rng, 1.0));
      const SE3 back = exp6(log6(M));
      worst_M = std::max(worst_M, std::max(rotationError(back.R, M.R),
                                           (back.p - M.p).norm() / (1.0 + M.p.norm())));
    }
    EXPECT_LT(worst_nu, logTolerance(M_PI - delta))
        << "|log6(exp6(nu)) - nu| / (1 + |nu|) at angle pi - " << delta;
    EXPECT_LT(worst_M, logTolerance(M_PI - delta)) << "exp6(log6(M)) vs M at angle pi - " << delta;
  }
}

TEST(Jexp6, MatchesFiniteDifferences) {
  std::mt19937 rng(204);
  for (const Vec6& x : jacobianPoints6(rng)) {
    EXPECT_LT(relativeError(Jexp6(x), numericJexp6(x)), 1e-6) << "x = " << x.transpose();
  }
}

TEST(Jexp6, IsBlockTriangularWithJexp3OnTheDiagonal) {
  std::mt19937 rng(205);
  Vec6 x;
  x << randomVector(3, rng), randomRotationVector(rng, 2.0);
  const Mat6 J = Jexp6(x);
  const Mat3 Jr = Jexp3(x.tail<3>());
  EXPECT_LT(relativeError(J.topLeftCorner<3, 3>(), Jr), 1e-15);
  EXPECT_LT(relativeError(J.bottomRightCorner<3, 3>(), Jr), 1e-15);
  EXPECT_EQ(Mat3(J.bottomLeftCorner<3, 3>()), Mat3::Zero());
}

TEST(Jlog6, InvertsJexp6) {
  std::mt19937 rng(206);
  for (const Vec6& x : jacobianPoints6(rng)) {
    EXPECT_LT(relativeError(Jlog6(x) * Jexp6(x), Mat6::Identity()), 1e-12)
        << "x = " << x.transpose();
    EXPECT_LT(relativeError(Jexp6(x) * Jlog6(x), Mat6::Identity()), 1e-12)
        << "x = " << x.transpose();
  }
}

TEST(Jlog6, MatchesFiniteDifferences) {
  std::mt19937 rng(207);
  for (const Vec6& x : jacobianPoints6(rng)) {
    EXPECT_LT(relativeError(Jlog6(x), numericJlog6(x)), 1e-6) << "x = " << x.transpose();
  }
}

// ------------------------------------------------------------------ configuration space

class ConfigurationTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = loadModel(GetParam()); }

  // Placements of every joint's q block: 1-dof values, or position and rotation matrix.
  void expectSameConfiguration(const VectorX& a, const VectorX& b, double tol) const {
    ASSERT_EQ(a.size(), model_.nq);
    ASSERT_EQ(b.size(), model_.nq);
    for (int i = 1; i < model_.nbodies; ++i) {
      const JointModel& j = model_.joints[i];
      if (j.kind == JointKind::FreeFlyer) {
        EXPECT_LT((a.segment<3>(j.idx_q) - b.segment<3>(j.idx_q)).norm(), tol)
            << model_.joint_names[i];
        const Mat3 Ra = quatToRotation(a.segment<4>(j.idx_q + 3));
        const Mat3 Rb = quatToRotation(b.segment<4>(j.idx_q + 3));
        EXPECT_LT(rotationError(Ra, Rb), tol) << model_.joint_names[i];
      } else {
        EXPECT_NEAR(a[j.idx_q], b[j.idx_q], tol) << model_.joint_names[i];
      }
    }
  }

  Model model_;
};

TEST_P(ConfigurationTest, IntegrateDifferenceReachesTarget) {
  std::mt19937 rng(301);
  for (int t = 0; t < 20; ++t) {
    const VectorX q0 = randomConfiguration(model_, rng);
    const VectorX q1 = randomConfiguration(model_, rng);
    const VectorX v = difference(model_, q0, q1);
    ASSERT_EQ(v.size(), model_.nv);
    expectSameConfiguration(integrate(model_, q0, v), q1, 1e-11);
    // The same through the world placements of every body.
    Data d1(model_), d2(model_);
    forwardKinematics(model_, d1, q1);
    forwardKinematics(model_, d2, integrate(model_, q0, v));
    for (int i = 1; i < model_.nbodies; ++i) {
      EXPECT_TRUE(d2.oMi[i].isApprox(d1.oMi[i], 1e-10)) << model_.body_names[i];
    }
  }
}

TEST_P(ConfigurationTest, DifferenceOfIntegrateIsTheVelocity) {
  std::mt19937 rng(302);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomConfiguration(model_, rng);
    const VectorX v = randomVector(model_.nv, rng, 1.0);  // free-flyer |w| <= sqrt(3) < pi
    const VectorX q1 = integrate(model_, q, v);
    EXPECT_LT(relativeError(difference(model_, q, q1), v), 1e-12);
  }
}

TEST_P(ConfigurationTest, IntegrateOfFreeFlyerIsBodyFrameExponential) {
  // The free-flyer moves by M exp6(v) with v in the local frame (checked against the 4x4
  // matrix exponential); other joints add v to q.
  std::mt19937 rng(303);
  const VectorX q = randomConfiguration(model_, rng);
  const VectorX v = randomVector(model_.nv, rng, 1.0);
  const VectorX q1 = integrate(model_, q, v);
  for (int i = 1; i < model_.nbodies; ++i) {
    const JointModel& j = model_.joints[i];
    if (j.kind != JointKind::FreeFlyer) {
      EXPECT_NEAR(q1[j.idx_q], q[j.idx_q] + v[j.idx_v], 1e-15);
      continue;
    }
    Eigen::Matrix4d T0 = Eigen::Matrix4d::Identity();
    T0.topLeftCorner<3, 3>() = quatToRotation(q.segment<4>(j.idx_q + 3));
    T0.topRightCorner<3, 1>() = q.segment<3>(j.idx_q);
    const Eigen::Matrix4d T1 = T0 * expm(hat(v.segment<6>(j.idx_v)));
    EXPECT_LT((q1.segment<3>(j.idx_q) - T1.topRightCorner<3, 1>()).norm(), 1e-12);
    EXPECT_LT(rotationError(quatToRotation(q1.segment<4>(j.idx_q + 3)), T1.topLeftCorner<3, 3>()),
              1e-12);
    EXPECT_NEAR(q1.segment<4>(j.idx_q + 3).norm(), 1.0, 1e-14);
  }
}

TEST_P(ConfigurationTest, DifferenceWithItselfIsZero) {
  std::mt19937 rng(304);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomConfiguration(model_, rng);
    EXPECT_LT(difference(model_, q, q).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_EQ(integrate(model_, q, VectorX::Zero(model_.nv)).size(), model_.nq);
    expectSameConfiguration(integrate(model_, q, VectorX::Zero(model_.nv)), q, 1e-15);
  }
}

TEST_P(ConfigurationTest, DifferenceIsAntisymmetricForSmallSteps) {
  // difference(q1, q0) = -difference(q0, q1) when the step is small (it is exact for the
  // 1-dof joints, and for the free-flyer log6(M^-1) = -log6(M)).
  std::mt19937 rng(305);
  for (int t = 0; t < 20; ++t) {
    const VectorX q0 = randomConfiguration(model_, rng);
    const VectorX q1 = integrate(model_, q0, randomVector(model_.nv, rng, 0.5));
    EXPECT_LT(relativeError(difference(model_, q1, q0), -difference(model_, q0, q1)), 1e-12);
  }
}

TEST_P(ConfigurationTest, NeutralConfigurationIsValid) {
  const VectorX q = neutralConfiguration(model_);
  ASSERT_EQ(q.size(), model_.nq);
  EXPECT_TRUE(q.allFinite());
  for (int i = 1; i < model_.nbodies; ++i) {
    const JointModel& j = model_.joints[i];
    if (j.kind == JointKind::FreeFlyer) {
      EXPECT_EQ(Vec3(q.segment<3>(j.idx_q)), Vec3::Zero());
      EXPECT_EQ(Vec4(q.segment<4>(j.idx_q + 3)), Vec4(0.0, 0.0, 0.0, 1.0));  // x y z w
    } else {
      EXPECT_EQ(q[j.idx_q], 0.0);
    }
  }
  // Every body sits at its joint placement.
  Data data(model_);
  forwardKinematics(model_, data, q);
  for (int i = 1; i < model_.nbodies; ++i) {
    EXPECT_TRUE(data.liMi[i].isApprox(model_.joint_placements[i], 1e-15)) << model_.body_names[i];
  }
  EXPECT_LT(difference(model_, q, q).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_P(ConfigurationTest, RandomConfigurationRespectsLimits) {
  std::mt19937 rng(306);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomConfiguration(model_, rng);
    ASSERT_EQ(q.size(), model_.nq);
    ASSERT_TRUE(q.allFinite());
    for (int i = 1; i < model_.nbodies; ++i) {
      const JointModel& j = model_.joints[i];
      if (j.kind == JointKind::FreeFlyer) {
        EXPECT_LE(q.segment<3>(j.idx_q).cwiseAbs().maxCoeff(), 1.0);
        EXPECT_NEAR(q.segment<4>(j.idx_q + 3).norm(), 1.0, 1e-14);
        continue;
      }
      const double x = q[j.idx_q];
      EXPECT_GE(x, model_.lower_position_limit[j.idx_q]) << model_.joint_names[i];
      EXPECT_LE(x, model_.upper_position_limit[j.idx_q]) << model_.joint_names[i];
      const double bound = j.kind == JointKind::Revolute ? M_PI : 1.0;
      EXPECT_LE(std::abs(x), bound) << model_.joint_names[i];
    }
  }
}

TEST_P(ConfigurationTest, RandomConfigurationIsSeededAndVaries) {
  std::mt19937 a(307), b(307);
  const VectorX qa = randomConfiguration(model_, a);
  const VectorX qb = randomConfiguration(model_, b);
  EXPECT_EQ(qa, qb);  // same seed, same draw
  const VectorX qc = randomConfiguration(model_, a);
  EXPECT_GT((qa - qc).cwiseAbs().maxCoeff(), 0.0);  // the next draw differs
}

TEST_P(ConfigurationTest, NormalizeConfigurationMakesQuaternionsUnit) {
  std::mt19937 rng(308);
  std::uniform_real_distribution<double> scale(0.3, 3.0);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomConfiguration(model_, rng);
    VectorX scaled = q;
    for (int i = 1; i < model_.nbodies; ++i) {
      const JointModel& j = model_.joints[i];
      if (j.kind == JointKind::FreeFlyer) scaled.segment<4>(j.idx_q + 3) *= scale(rng);
    }
    VectorX n = scaled;
    normalizeConfiguration(model_, n);
    for (int i = 1; i < model_.nbodies; ++i) {
      const JointModel& j = model_.joints[i];
      if (j.kind == JointKind::FreeFlyer) {
        EXPECT_NEAR(n.segment<4>(j.idx_q + 3).norm(), 1.0, 1e-15);
        EXPECT_LT((n.segment<4>(j.idx_q + 3) - q.segment<4>(j.idx_q + 3)).norm(), 1e-14);
        EXPECT_EQ(Vec3(n.segment<3>(j.idx_q)), Vec3(q.segment<3>(j.idx_q)));
      } else {
        EXPECT_EQ(n[j.idx_q], q[j.idx_q]);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels,
                         ConfigurationTest,
                         ::testing::ValuesIn(test::allModelNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace idmpc
