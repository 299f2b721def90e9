#include "idmpc/spatial/lie.hpp"

#include <algorithm>
#include <cmath>

namespace idmpc {
namespace {

// Below this angle the closed forms lose digits to cancellation; their Taylor series
// (to well beyond double precision at this size) are used instead.
constexpr double kSmallAngle = 0.1;
constexpr double kSmallAngleHigh = 0.2;  // for the coefficients divided by t^4 and t^5

// (1 - cos t) / t^2
double coefB(double t) {
  if (t < kSmallAngle) {
    const double t2 = t * t;
    return 0.5 - t2 / 24.0 + t2 * t2 / 720.0 - t2 * t2 * t2 / 40320.0;
  }
  return (1.0 - std::cos(t)) / (t * t);
}
// (t - sin t) / t^3
double coefC(double t) {
  if (t < kSmallAngle) {
    const double t2 = t * t;
    return 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0 - t2 * t2 * t2 / 362880.0;
  }
  return (t - std::sin(t)) / (t * t * t);
}
// sin t / t
double coefA(double t) {
  if (t < kSmallAngle) {
    const double t2 = t * t;
    return 1.0 - t2 / 6.0 + t2 * t2 / 120.0 - t2 * t2 * t2 / 5040.0;
  }
  return std::sin(t) / t;
}
// (cos t - 1 + t^2/2) / t^4
double coefD(double t) {
  if (t < kSmallAngleHigh) {
    const double t2 = t * t;
    return 1.0 / 24.0 - t2 / 720.0 + t2 * t2 / 40320.0 - t2 * t2 * t2 / 3628800.0;
  }
  const double t2 = t * t;
  return (std::cos(t) - 1.0 + 0.5 * t2) / (t2 * t2);
}
// (2t - 3 sin t + t cos t) / (2 t^5)
double coefE(double t) {
  if (t < kSmallAngleHigh) {
    const double t2 = t * t;
    return 1.0 / 120.0 - t2 / 2520.0 + t2 * t2 / 120960.0 - t2 * t2 * t2 / 9979200.0;
  }
  const double t2 = t * t;
  return (2.0 * t - 3.0 * std::sin(t) + t * std::cos(t)) / (2.0 * t2 * t2 * t);
}
// 1/t^2 - (1 + cos t) / (2 t sin t), the coefficient of [w]x^2 in Jlog3.
double coefLog(double t) {
  if (t < kSmallAngle) {
    const double t2 = t * t;
    return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0;
  }
  return 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
}

// The coupling block of the left Jacobian of SE(3) at (rho, phi) (Barfoot's Q).
Mat3 leftCoupling(const Vec3& rho, const Vec3& phi) {
  const double t = phi.norm();
  const Mat3 P = skew(phi);
  const Mat3 Rh = skew(rho);
  const Mat3 PR = P * Rh;
  const Mat3 RP = Rh * P;
  const Mat3 PRP = PR * P;
  return 0.5 * Rh + coefC(t) * (PR + RP + PRP) + coefD(t) * (P * PR + RP * P - 3.0 * PRP) +
         coefE(t) * (PRP * P + P * PRP);
}

}  // namespace

Mat3 exp3(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = skew(w);
  return Mat3::Identity() + coefA(t) * W + coefB(t) * W * W;
}

Vec3 log3(const Mat3& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const Vec3 axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin t u
  const double s = 0.5 * axis_sin.norm();
  // atan2 keeps the angle accurate where acos(c) or asin(s) alone would lose digits.
  const double t = std::atan2(s, c);
  if (t < 1e-4) {
    // t / sin t ~ 1 + t^2/6.
    return 0.5 * axis_sin * (1.0 + t * t / 6.0);
  }
  if (M_PI - t > 1e-4) {
    return axis_sin * (t / (2.0 * s));
  }
  // Near pi: recover the axis from the symmetric part R + R^T = 2 cos t E + 2 (1 - cos t) u u^T.
  const Mat3 S = 0.5 * (R + R.transpose()) - c * Mat3::Identity();
  Eigen::Index k;
  S.diagonal().maxCoeff(&k);
  Vec3 u = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
  u.normalize();
  if (u.dot(axis_sin) < 0.0) u = -u;
  return t * u;
}

Mat3 Jexp3(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = skew(w);
  return Mat3::Identity() - coefB(t) * W + coefC(t) * W * W;
}

Mat3 Jlog3(const Vec3& w) {
  const double t = w.norm();
  const Mat3 W = skew(w);
  return Mat3::Identity() + 0.5 * W + coefLog(t) * W * W;
}

SE3 exp6(const Motion& nu) {
  const double t = nu.w.norm();
  const Mat3 W = skew(nu.w);
  const Mat3 W2 = W * W;
  const Mat3 R = Mat3::Identity() + coefA(t) * W + coefB(t) * W2;
  const Mat3 V = Mat3::Identity() + coefB(t) * W + coefC(t) * W2;  // left Jacobian of SO(3)
  return SE3(R, V * nu.v);
}

Motion log6(const SE3& M) {
  const Vec3 w = log3(M.R);
  // v = Jl(w)^-1 p, with Jl^-1 = Jlog3(-w).
  return Motion(Jlog3(-w) * M.p, w);
}

Mat6 Jexp6(const Motion& nu) {
  // Jr(nu) = Jl(-nu).
  const Mat3 Jr = Jexp3(nu.w);
  Mat6 J;
  J.topLeftCorner<3, 3>() = Jr;
  J.topRightCorner<3, 3>() = leftCoupling(-nu.v, -nu.w);
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = Jr;
  return J;
}

Mat6 Jlog6(const Motion& nu) {
  const Mat3 Jinv = Jlog3(nu.w);
  Mat6 J;
  J.topLeftCorner<3, 3>() = Jinv;
  J.topRightCorner<3, 3>() = -Jinv * leftCoupling(-nu.v, -nu.w) * Jinv;
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = Jinv;
  return J;
}

}  // namespace idmpc
