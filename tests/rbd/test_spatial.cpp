// Spatial algebra: SE3 actions against their 6x6 matrices and the 4x4 homogeneous form,
// cross products against their matrices and the Lie bracket, and spatial inertias against
// clouds of point masses (an independent model of a rigid body).

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "idmpc/spatial/force.hpp"
#include "idmpc/spatial/inertia.hpp"
#include "idmpc/spatial/motion.hpp"
#include "idmpc/spatial/se3.hpp"
#include "support/random_state.hpp"

namespace idmpc {
namespace {

using test::randomVector;
using test::relativeError;

constexpr int kTrials = 50;
constexpr double kTol = 1e-12;

Vec3 randomVec3(std::mt19937& rng, double scale = 1.0) { return randomVector(3, rng, scale); }
Vec6 randomVec6(std::mt19937& rng, double scale = 1.0) { return randomVector(6, rng, scale); }

// A rotation uniform on SO(3): a normalised Gaussian quaternion (independent of exp3).
Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Quat q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

SE3 randomSE3(std::mt19937& rng) { return SE3(randomRotation(rng), randomVec3(rng, 2.0)); }
Motion randomMotion(std::mt19937& rng) { return Motion(randomVec6(rng)); }
Force randomForce(std::mt19937& rng) { return Force(randomVec6(rng)); }

// The 4x4 homogeneous matrix of a placement and of a twist (v, w): [[w]x v; 0 0].
Eigen::Matrix4d homogeneous(const SE3& M) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = M.R;
  T.topRightCorner<3, 1>() = M.p;
  return T;
}
Eigen::Matrix4d hat(const Motion& m) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = skew(m.w);
  X.topRightCorner<3, 1>() = m.v;
  return X;
}
Motion vee(const Eigen::Matrix4d& X) {
  return Motion(X.topRightCorner<3, 1>(), unskew(X.topLeftCorner<3, 3>()));
}

// A rigid body as a cloud of point masses m_k at positions r_k (in some frame).
struct PointCloud {
  std::vector<double> m;
  std::vector<Vec3> r;
};

PointCloud randomCloud(std::mt19937& rng, int n = 7) {
  std::uniform_real_distribution<double> mass(0.1, 2.0);
  PointCloud c;
  for (int k = 0; k < n; ++k) {
    c.m.push_back(mass(rng));
    c.r.push_back(randomVec3(rng, 0.5) + Vec3(0.3, -0.2, 0.1));
  }
  return c;
}

// Mass, first moment, rotational inertia about the frame origin: sums over the points.
Inertia cloudInertia(const PointCloud& c) {
  Inertia Y;
  for (size_t k = 0; k < c.m.size(); ++k) {
    Y.m += c.m[k];
    Y.h += c.m[k] * c.r[k];
    Y.I -= c.m[k] * skew(c.r[k]) * skew(c.r[k]);
  }
  return Y;
}

// The momentum (linear, angular about the origin) of the cloud moving with twist t.
Force cloudMomentum(const PointCloud& c, const Motion& t) {
  Force h;
  for (size_t k = 0; k < c.m.size(); ++k) {
    const Vec3 vk = t.v + t.w.cross(c.r[k]);  // velocity of point k
    h.f += c.m[k] * vk;
    h.n += c.r[k].cross(c.m[k] * vk);
  }
  return h;
}

double cloudKineticEnergy(const PointCloud& c, const Motion& t) {
  double e = 0.0;
  for (size_t k = 0; k < c.m.size(); ++k) {
    e += 0.5 * c.m[k] * (t.v + t.w.cross(c.r[k])).squaredNorm();
  }
  return e;
}

// A physically consistent inertia: positive mass, principal moments satisfying the triangle
// inequality, rotated principal axes, centre of mass off the origin.
Inertia randomPhysicalInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 1.0);
  const double mass = 0.5 + 3.0 * u(rng);
  // Principal moments of a box with sides a, b, c are positive and satisfy the triangle
  // inequality by construction.
  const double a = u(rng), b = u(rng), c = u(rng);
  const Vec3 principal = mass / 12.0 * Vec3(b * b + c * c, a * a + c * c, a * a + b * b);
  const Mat3 R = randomRotation(rng);
  const Mat3 Ic = R * principal.asDiagonal() * R.transpose();
  return Inertia::FromMassComInertia(mass, randomVec3(rng, 0.4), Ic);
}

// ------------------------------------------------------------------ SE3 actions

TEST(SE3, ActOnMotionMatchesActionMatrix) {
  std::mt19937 rng(11);
  for (int t = 0; t < kTrials; ++t) {
    const SE3 aMb = randomSE3(rng);
    const Motion m = randomMotion(rng);
    const Mat6 X = aMb.toActionMatrix();
    EXPECT_LT(relativeError(aMb.act(m).toVector(), X * m.toVector()), kTol);
    EXPECT_LT(relativeError(aMb.actInv(m).toVector(), X.inverse() * m.toVector()), 1e-11);
    EXPECT_LT(relativeError(aMb.inverse().toActionMatrix(), X.inverse()), 1e-11);
    EXPECT_LT(relativeError(aMb.actInv(aMb.act(m)).toVector(), m.toVector()), kTol);
  }
}

TEST(SE3, ActOnMotionMatchesHomogeneousConjugation) {
  // A twist m given in b is T m^ T^-1 in a (T the 4x4 form of aMb): independent of the 6x6
  // matrix convention.
  std::mt19937 rng(12);
  for (int t = 0; t < kTrials; ++t) {
    const SE3 aMb = randomSE3(rng);
    const Motion m = randomMotion(rng);
    const Eigen::Matrix4d T = homogeneous(aMb);
    const Motion expected = vee(T * hat(m) * T.inverse());
    EXPECT_LT(relativeError(aMb.act(m).toVector(), expected.toVector()), 1e-11);
    // The 4x4 form must also be a genuine twist (last row zero, skew rotation block).
    const Eigen::Matrix4d A = T * hat(m) * T.inverse();
    EXPECT_LT(A.row(3).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((A.topLeftCorner<3, 3>() + A.topLeftCorner<3, 3>().transpose()).norm(), 1e-12);
  }
}

TEST(SE3, ActOnForceMatchesDualActionMatrix) {
  std::mt19937 rng(13);
  for (int t = 0; t < kTrials; ++t) {
    const SE3 aMb = randomSE3(rng);
    const Force f = randomForce(rng);
    const Mat6 X = aMb.toActionMatrix();
    const Mat6 Xd = aMb.toDualActionMatrix();
    // The force transform is the inverse transpose of the motion transform.
    EXPECT_LT(relativeError(Xd, X.inverse().transpose()), 1e-11);
    EXPECT_LT(relativeError(aMb.act(f).toVector(), Xd * f.toVector()), kTol);
    EXPECT_LT(relativeError(aMb.actInv(f).toVector(), Xd.inverse() * f.toVector()), 1e-11);
    EXPECT_LT(relativeError(aMb.inverse().toDualActionMatrix(), Xd.inverse()), 1e-11);
    EXPECT_LT(relativeError(aMb.actInv(aMb.act(f)).toVector(), f.toVector()), kTol);
  }
}

TEST(SE3, ActOnForceMovesTheMomentPoint) {
  // A pure force F through the origin of b: in a it is F' = R F, with moment p x F'.
  std::mt19937 rng(14);
  const SE3 aMb = randomSE3(rng);
  const Vec3 F = randomVec3(rng);
  const Force fa = aMb.act(Force(F, Vec3::Zero()));
  EXPECT_LT((fa.f - aMb.R * F).norm(), kTol);
  EXPECT_LT((fa.n - aMb.p.cross(aMb.R * F)).norm(), kTol);
}

TEST(SE3, CompositionAndInverse) {
  std::mt19937 rng(15);
  for (int t = 0; t < kTrials; ++t) {
    const SE3 aMb = randomSE3(rng);
    const SE3 bMc = randomSE3(rng);
    const SE3 aMc = aMb * bMc;
    // Against the 4x4 product.
    const Eigen::Matrix4d Tac = homogeneous(aMb) * homogeneous(bMc);
    EXPECT_LT(relativeError(homogeneous(aMc), Tac), kTol);
    EXPECT_LT(relativeError(homogeneous(aMb.inverse()), homogeneous(aMb).inverse()), 1e-11);
    EXPECT_TRUE((aMb * aMb.inverse()).isApprox(SE3::Identity(), 1e-12));
    EXPECT_TRUE((aMb.inverse() * aMb).isApprox(SE3::Identity(), 1e-12));
    EXPECT_TRUE(aMb.actInv(aMc).isApprox(bMc, 1e-12));
    EXPECT_TRUE(aMb.actInv(aMc).isApprox(aMb.inverse() * aMc, 1e-12));
    // The action matrices are a group homomorphism.
    EXPECT_LT(relativeError(aMc.toActionMatrix(), aMb.toActionMatrix() * bMc.toActionMatrix()),
              kTol);
    EXPECT_LT(relativeError(aMc.toDualActionMatrix(),
                            aMb.toDualActionMatrix() * bMc.toDualActionMatrix()),
              kTol);
    // Acting in two steps equals acting with the product.
    const Motion m = randomMotion(rng);
    const Force f = randomForce(rng);
    EXPECT_LT(relativeError(aMc.act(m).toVector(), aMb.act(bMc.act(m)).toVector()), kTol);
    EXPECT_LT(relativeError(aMc.act(f).toVector(), aMb.act(bMc.act(f)).toVector()), kTol);
    // Points.
    const Vec3 x = randomVec3(rng);
    const Eigen::Vector4d xh = homogeneous(aMb) * Eigen::Vector4d(x.x(), x.y(), x.z(), 1.0);
    EXPECT_LT((aMb.actPoint(x) - xh.head<3>()).norm(), kTol);
    EXPECT_LT((aMb.actInvPoint(aMb.actPoint(x)) - x).norm(), kTol);
  }
}

TEST(SE3, IsApproxDetectsDifferences) {
  std::mt19937 rng(16);
  const SE3 M = randomSE3(rng);
  SE3 moved = M;
  moved.p.x() += 1e-6;
  EXPECT_TRUE(M.isApprox(M));
  EXPECT_FALSE(M.isApprox(moved));
  SE3 turned = M;
  turned.R = turned.R * Eigen::AngleAxisd(1e-6, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(M.isApprox(turned));
}

TEST(SE3, PowerIsInvariant) {
  std::mt19937 rng(17);
  for (int t = 0; t < kTrials; ++t) {
    const SE3 aMb = randomSE3(rng);
    const Motion m = randomMotion(rng);
    const Force f = randomForce(rng);
    const double power_b = f.dot(m);
    EXPECT_NEAR(aMb.act(f).dot(aMb.act(m)), power_b, 1e-12 * (1.0 + std::abs(power_b)));
    EXPECT_NEAR(aMb.actInv(f).dot(aMb.actInv(m)), power_b, 1e-12 * (1.0 + std::abs(power_b)));
    // The pairing is the plain dot product of the linear-first 6-vectors.
    EXPECT_NEAR(power_b, f.toVector().dot(m.toVector()), 1e-14);
  }
}

// ------------------------------------------------------------------ cross products

TEST(Cross, MotionCrossMatchesMatrixAndLieBracket) {
  std::mt19937 rng(21);
  for (int t = 0; t < kTrials; ++t) {
    const Motion m = randomMotion(rng);
    const Motion n = randomMotion(rng);
    const Motion mxn = m.cross(n);
    EXPECT_LT(relativeError(mxn.toVector(), motionCrossMatrix(m) * n.toVector()), kTol);
    // m x n is the Lie bracket of the twists: [m^, n^] = (m x n)^.
    const Eigen::Matrix4d bracket = hat(m) * hat(n) - hat(n) * hat(m);
    EXPECT_LT(relativeError(mxn.toVector(), vee(bracket).toVector()), kTol);
    EXPECT_LT(relativeError(hat(mxn), bracket), kTol);
    // Antisymmetry.
    EXPECT_LT(relativeError(mxn.toVector(), -n.cross(m).toVector()), kTol);
    EXPECT_LT(m.cross(m).toVector().norm(), kTol);
  }
}

TEST(Cross, CrossDualMatchesMatrixAndIsMinusTranspose) {
  std::mt19937 rng(22);
  for (int t = 0; t < kTrials; ++t) {
    const Motion m = randomMotion(rng);
    const Force f = randomForce(rng);
    const Force mxf = crossDual(m, f);
    EXPECT_LT(relativeError(mxf.toVector(), forceCrossMatrix(m) * f.toVector()), kTol);
    EXPECT_LT(relativeError(forceCrossMatrix(m), -motionCrossMatrix(m).transpose()), kTol);
    EXPECT_LT(relativeError(mxf.toVector(), -motionCrossMatrix(m).transpose() * f.toVector()),
              kTol);
    // Duality: <m x n, f> + <n, m x* f> = 0.
    const Motion n = randomMotion(rng);
    EXPECT_NEAR(f.dot(m.cross(n)) + mxf.dot(n), 0.0, 1e-12);
  }
}

TEST(Cross, CrossIsTheDerivativeOfTheAction) {
  // d/dt X(exp(t m)) at t = 0 is (m x), and d/dt X*(exp(t m)) is (m x*). The exponential
  // here is the 4x4 one, so the check is independent of exp6.
  std::mt19937 rng(23);
  const Motion m = randomMotion(rng);
  const double eps = 1e-6;
  auto placement = [&](double s) {
    // exp of the 4x4 twist by its series (|s m| is tiny, 8 terms are exact in double).
    const Eigen::Matrix4d A = s * hat(m);
    Eigen::Matrix4d E = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
    for (int k = 1; k < 8; ++k) {
      term = term * A / k;
      E += term;
    }
    return SE3(E.topLeftCorner<3, 3>(), E.topRightCorner<3, 1>());
  };
  const Mat6 dX = (placement(eps).toActionMatrix() - placement(-eps).toActionMatrix()) / (2 * eps);
  const Mat6 dXd =
      (placement(eps).toDualActionMatrix() - placement(-eps).toDualActionMatrix()) / (2 * eps);
  EXPECT_LT(relativeError(dX, motionCrossMatrix(m)), 1e-8);
  EXPECT_LT(relativeError(dXd, forceCrossMatrix(m)), 1e-8);
}

// ------------------------------------------------------------------ inertia

TEST(Inertia, MatchesPointCloud) {
  std::mt19937 rng(31);
  for (int t = 0; t < kTrials; ++t) {
    const PointCloud cloud = randomCloud(rng);
    const Inertia Y = cloudInertia(cloud);
    const Motion v = randomMotion(rng);
    // Momentum and kinetic energy of the cloud, computed point by point.
    EXPECT_LT(relativeError((Y * v).toVector(), cloudMomentum(cloud, v).toVector()), 1e-12);
    const double e = cloudKineticEnergy(cloud, v);
    EXPECT_NEAR(0.5 * v.toVector().dot(Y.matrix() * v.toVector()), e, 1e-12 * (1.0 + e));
  }
}

TEST(Inertia, TimesMotionEqualsMatrix) {
  std::mt19937 rng(32);
  for (int t = 0; t < kTrials; ++t) {
    const Inertia Y = randomPhysicalInertia(rng);
    const Motion v = randomMotion(rng);
    EXPECT_LT(relativeError((Y * v).toVector(), Y.matrix() * v.toVector()), kTol);
  }
}

TEST(Inertia, MatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(33);
  for (int t = 0; t < kTrials; ++t) {
    const Inertia Y = randomPhysicalInertia(rng);
    const Mat6 M = Y.matrix();
    EXPECT_LT(relativeError(M, M.transpose()), 1e-15);
    const Eigen::SelfAdjointEigenSolver<Mat6> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << eig.eigenvalues().transpose();
  }
}

TEST(Inertia, ZeroInertiaHasZeroMatrix) {
  const Inertia Y = Inertia::Zero();
  EXPECT_EQ(Y.matrix(), Mat6::Zero());
  EXPECT_EQ(Y.com(), Vec3::Zero());
}

TEST(Inertia, TransformedByMatchesForceAndMotionTransforms) {
  std::mt19937 rng(34);
  for (int t = 0; t < kTrials; ++t) {
    const Inertia Yb = randomPhysicalInertia(rng);
    const SE3 aMb = randomSE3(rng);
    const Mat6 X = aMb.toActionMatrix();
    const Mat6 Xinv = X.inverse();
    const Mat6 expected = Xinv.transpose() * Yb.matrix() * Xinv;  // X^-T I X^-1
    EXPECT_LT(relativeError(Yb.transformedBy(aMb).matrix(), expected), 1e-11);
    // The same through the dual transform: Xd I Xd^T with Xd = X^-T.
    const Mat6 Xd = aMb.toDualActionMatrix();
    EXPECT_LT(relativeError(Yb.transformedBy(aMb).matrix(), Xd * Yb.matrix() * Xd.transpose()),
              1e-11);
  }
}

TEST(Inertia, TransformedByMatchesMovedPointCloud) {
  std::mt19937 rng(35);
  for (int t = 0; t < kTrials; ++t) {
    const PointCloud in_b = randomCloud(rng);
    const SE3 aMb = randomSE3(rng);
    PointCloud in_a = in_b;
    for (Vec3& r : in_a.r) r = aMb.actPoint(r);
    const Inertia expected = cloudInertia(in_a);
    const Inertia got = cloudInertia(in_b).transformedBy(aMb);
    EXPECT_NEAR(got.m, expected.m, 1e-13);
    EXPECT_LT(relativeError(got.h, expected.h), 1e-12);
    EXPECT_LT(relativeError(got.I, expected.I), 1e-12);
    // Back and forth is the identity.
    const Inertia back = got.transformedBy(aMb.inverse());
    EXPECT_LT(relativeError(back.matrix(), cloudInertia(in_b).matrix()), 1e-12);
  }
}

TEST(Inertia, TransformComposes) {
  std::mt19937 rng(36);
  const Inertia Yc = randomPhysicalInertia(rng);
  const SE3 aMb = randomSE3(rng);
  const SE3 bMc = randomSE3(rng);
  EXPECT_LT(relativeError(Yc.transformedBy(aMb * bMc).matrix(),
                          Yc.transformedBy(bMc).transformedBy(aMb).matrix()),
            1e-12);
}

TEST(Inertia, SumIsTheUnionOfBodies) {
  std::mt19937 rng(37);
  for (int t = 0; t < kTrials; ++t) {
    const PointCloud c1 = randomCloud(rng, 5);
    const PointCloud c2 = randomCloud(rng, 4);
    PointCloud both = c1;
    both.m.insert(both.m.end(), c2.m.begin(), c2.m.end());
    both.r.insert(both.r.end(), c2.r.begin(), c2.r.end());
    const Inertia Y1 = cloudInertia(c1);
    const Inertia Y2 = cloudInertia(c2);
    const Inertia sum = Y1 + Y2;
    EXPECT_LT(relativeError(sum.matrix(), cloudInertia(both).matrix()), 1e-12);
    EXPECT_LT(relativeError(sum.matrix(), Y1.matrix() + Y2.matrix()), kTol);
    Inertia acc = Y1;
    acc += Y2;
    EXPECT_LT(relativeError(acc.matrix(), sum.matrix()), kTol);
    // The combined centre of mass is the mass-weighted mean.
    const Vec3 com = (Y1.m * Y1.com() + Y2.m * Y2.com()) / (Y1.m + Y2.m);
    EXPECT_LT(relativeError(sum.com(), com), 1e-12);
    const Motion v = randomMotion(rng);
    EXPECT_LT(relativeError((sum * v).toVector(), (Y1 * v + Y2 * v).toVector()), kTol);
  }
}

TEST(Inertia, MassComInertiaRoundTrip) {
  std::mt19937 rng(38);
  std::uniform_real_distribution<double> mass(0.2, 5.0);
  for (int t = 0; t < kTrials; ++t) {
    const double m = mass(rng);
    const Vec3 c = randomVec3(rng, 0.5);
    const Mat3 R = randomRotation(rng);
    const Mat3 Ic = R * Vec3(0.3, 0.4, 0.5).asDiagonal() * R.transpose();
    const Inertia Y = Inertia::FromMassComInertia(m, c, Ic);
    EXPECT_DOUBLE_EQ(Y.m, m);
    EXPECT_LT(relativeError(Y.com(), c), 1e-14);
    EXPECT_LT(relativeError(Y.inertiaAboutCom(), Ic), 1e-13);
    // Parallel axis theorem written out: I_o = I_c + m (|c|^2 E - c c^T).
    const Mat3 Io = Ic + m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
    EXPECT_LT(relativeError(Y.I, Io), 1e-13);
  }
}

TEST(Inertia, MassComInertiaOfPointCloud) {
  // From a cloud: the mass, centre of mass and inertia about it, computed directly.
  std::mt19937 rng(39);
  const PointCloud cloud = randomCloud(rng);
  double m = 0.0;
  Vec3 c = Vec3::Zero();
  for (size_t k = 0; k < cloud.m.size(); ++k) {
    m += cloud.m[k];
    c += cloud.m[k] * cloud.r[k];
  }
  c /= m;
  Mat3 Ic = Mat3::Zero();
  for (size_t k = 0; k < cloud.m.size(); ++k) {
    const Vec3 d = cloud.r[k] - c;
    Ic += cloud.m[k] * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  const Inertia Y = cloudInertia(cloud);
  EXPECT_LT(relativeError(Y.com(), c), 1e-13);
  EXPECT_LT(relativeError(Y.inertiaAboutCom(), Ic), 1e-12);
  EXPECT_LT(relativeError(Inertia::FromMassComInertia(m, c, Ic).matrix(), Y.matrix()), 1e-12);
}

TEST(Inertia, KineticEnergyIsFrameInvariant) {
  std::mt19937 rng(40);
  for (int t = 0; t < kTrials; ++t) {
    const Inertia Yb = randomPhysicalInertia(rng);
    const SE3 aMb = randomSE3(rng);
    const Motion vb = randomMotion(rng);
    const Motion va = aMb.act(vb);
    const Inertia Ya = Yb.transformedBy(aMb);
    const double eb = 0.5 * (Yb * vb).dot(vb);
    const double ea = 0.5 * (Ya * va).dot(va);
    EXPECT_GT(eb, 0.0);
    EXPECT_NEAR(ea, eb, 1e-12 * (1.0 + eb));
    // The momentum transforms as a force.
    EXPECT_LT(relativeError((Ya * va).toVector(), aMb.act(Yb * vb).toVector()), 1e-12);
  }
}

}  // namespace
}  // namespace idmpc
