// Cost terms on their own: sampled (trajectory) references interpolate as documented; costs
// with such references or with full weight matrices have the value 1/2 e^T W e and the
// gradient finite differences give; every library residual's vector-Jacobian product and
// Jacobian match finite differences of its value, on the manifold; the Gauss-Newton Hessian
// is J^T W J with J from finite differences (and the exact Hessian for linear residuals).

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "idmpc/error.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/spatial/lie.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/finite_differences.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

/// 1/2 e^T W e as a double sum (not the code's matrix-vector product).
double halfQuadraticBySum(const MatrixX& W, const VectorX& e) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    for (Eigen::Index j = 0; j < e.size(); ++j) s += e[i] * W(i, j) * e[j];
  }
  return 0.5 * s;
}

/// A random symmetric positive definite matrix with large off-diagonal entries.
MatrixX randomFullWeight(int n, std::mt19937& rng) {
  const MatrixX A = randomVector(n * n, rng).reshaped(n, n);
  return A * A.transpose() + 0.1 * MatrixX::Identity(n, n);
}

/// The piecewise-linear interpolant of (times, values), held outside, written out here.
VectorX interpolate(const std::vector<double>& times, const MatrixX& values, double t) {
  if (t <= times.front()) return values.col(0);
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    if (t <= times[k + 1]) {
      const double s = (t - times[k]) / (times[k + 1] - times[k]);
      return values.col(k) + s * (values.col(k + 1) - values.col(k));
    }
  }
  return values.col(values.cols() - 1);
}

/// A knot and its rigid-body pass (the world pass with columns, which every residual can
/// read), recomputed by point() so that finite differences see the perturbed kinematics.
struct Knot {
  const Model* model = nullptr;
  double t = 0.0;
  VectorX q, v, a, u, f;
  std::shared_ptr<Data> data;
  KnotPoint point() {
    computeKinematicsWorld(*model, *data, q, v, a);
    return {t, q, v, a, u, f, *data};
  }
  KnotLayout layout() const {
    return {static_cast<int>(v.size()), static_cast<int>(u.size()), static_cast<int>(f.size())};
  }
};

Knot randomKnot(const Model& model, int nf, std::mt19937& rng) {
  Knot k;
  k.model = &model;
  const State st = randomState(model, rng);
  k.q = st.q;
  k.v = st.v;
  k.a = st.a;
  k.u = st.tau;
  k.f = randomVector(nf, rng);
  k.data = std::make_shared<Data>(model);
  return k;
}

/// One term w * 1/2 r^T W r as a CostSum, with its data for the knot's sizes.
struct OneTerm {
  CostSum sum;
  CostData data;
  OneTerm(std::shared_ptr<const Residual> r, Weight W, const Knot& k, double weight = 1.0) {
    sum.add("term", std::move(r), std::move(W), weight);
    data = sum.createData(k.layout());
  }
  double value(Knot& k) { return sum.value(k.point(), data); }
  KnotGradient gradient(Knot& k) {
    const KnotLayout L = k.layout();
    KnotGradient g(L.nv, L.nu, L.nf);
    sum.addGradient(k.point(), data, g);
    return g;
  }
};

TEST(SampledReference, InterpolatesLinearlyAndHoldsOutsideTheSamples) {
  std::mt19937 rng(91);
  const std::vector<double> times = {-0.5, 0.1, 0.15, 1.0, 2.5};  // uneven spacing
  const MatrixX values = randomVector(3 * 5, rng, 2.0).reshaped(3, 5);
  const Reference ref = Reference::trajectory(times, values);
  EXPECT_EQ(ref.size(), 3);
  EXPECT_TRUE(ref.isTimeVarying());
  VectorX out(3);
  // At the samples: the sample.
  for (size_t k = 0; k < times.size(); ++k) {
    ref.evaluate(times[k], out);
    EXPECT_LT((out - values.col(k)).norm(), 1e-14) << "sample " << k;
  }
  // Between them: on the segment joining the neighbours, at the fraction of the interval.
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    for (double s : {0.25, 0.5, 0.9}) {
      const double t = times[k] + s * (times[k + 1] - times[k]);
      ref.evaluate(t, out);
      const VectorX expected = (1.0 - s) * values.col(k) + s * values.col(k + 1);
      EXPECT_LT((out - expected).norm(), 1e-14) << "interval " << k << ", s " << s;
    }
  }
  // Outside: held at the first and the last sample.
  for (double t : {-10.0, -0.5 - 1e-9}) {
    ref.evaluate(t, out);
    EXPECT_EQ(out, values.col(0)) << t;
  }
  for (double t : {2.5 + 1e-9, 100.0}) {
    ref.evaluate(t, out);
    EXPECT_EQ(out, values.col(4)) << t;
  }
  // Continuous at the samples.
  for (size_t k = 1; k + 1 < times.size(); ++k) {
    VectorX left(3), right(3);
    ref.evaluate(times[k] - 1e-10, left);
    ref.evaluate(times[k] + 1e-10, right);
    EXPECT_LT((left - right).norm(), 1e-8) << k;
  }
  // One sample: a constant.
  const Reference one = Reference::trajectory({0.3}, values.col(2));
  for (double t : {-1.0, 0.3, 7.0}) {
    one.evaluate(t, out);
    EXPECT_EQ(out, values.col(2));
  }
}

TEST(SampledReference, BadSamplesAreErrors) {
  const MatrixX values = MatrixX::Ones(2, 3);
  EXPECT_THROW(Reference::trajectory({}, MatrixX(2, 0)), Error);
  EXPECT_THROW(Reference::trajectory({0.0, 1.0}, values), Error);            // 2 times, 3 columns
  EXPECT_THROW(Reference::trajectory({0.0, 1.0, 1.0}, values), Error);       // not increasing
  EXPECT_THROW(Reference::trajectory({0.0, 2.0, 1.0}, values), Error);       // decreasing
  EXPECT_THROW(Reference::trajectory({0.0, std::nan(""), 1.0}, values), Error);
}

// A velocity cost and a configuration cost (ANYmal, coordinate and tangent forms) with
// sampled references: the value is 1/2 e^T W e with e from the interpolated reference, and the
// gradient is that of the value (finite differences, on the manifold for q).
TEST(SampledReference, CostsUsingItHaveTheRightValueAndGradient) {
  const Model model = loadModel("anymal");
  const int nq = model.nq, nv = model.nv;
  std::mt19937 rng(92);
  const std::vector<double> times = {0.0, 0.2, 0.5, 0.6};
  const MatrixX vsamples = randomVector(nv * 4, rng).reshaped(nv, 4);
  MatrixX qsamples(nq, 4);
  // The samples share one base orientation, so that their interpolants keep a unit
  // quaternion (the tangent form's difference needs one).
  for (int k = 0; k < 4; ++k) {
    qsamples.col(k) = randomConfiguration(model, rng);
    qsamples.col(k).segment<4>(3) = qsamples.col(0).segment<4>(3);
  }
  const Reference vref = Reference::trajectory(times, vsamples);
  const Reference qref = Reference::trajectory(times, qsamples);
  const VectorX wv = randomVector(nv, rng).cwiseAbs() + VectorX::Constant(nv, 0.1);
  const VectorX wq = randomVector(nq, rng).cwiseAbs() + VectorX::Constant(nq, 0.1);
  const VectorX wt = randomVector(nv, rng).cwiseAbs() + VectorX::Constant(nv, 0.1);
  Knot k = randomKnot(model, 0, rng);
  OneTerm vcost(std::make_shared<VariableResidual>(KnotVariable::Velocity, nv, vref), Weight::diagonal(wv), k);
  OneTerm qcost(std::make_shared<ConfigurationResidual>(model, qref, ConfigurationError::Coordinates),
                Weight::diagonal(wq), k);
  OneTerm tcost(std::make_shared<ConfigurationResidual>(model, qref, ConfigurationError::Tangent),
                Weight::diagonal(wt), k);

  for (double t : {-0.1, 0.0, 0.13, 0.2, 0.41, 0.59, 0.6, 0.9}) {
    k = randomKnot(model, 0, rng);
    k.t = t;
    const VectorX r_v = interpolate(times, vsamples, t);
    const VectorX r_q = interpolate(times, qsamples, t);
    // Values.
    const VectorX ev = k.v - r_v, eq = k.q - r_q;
    EXPECT_NEAR(vcost.value(k), halfQuadraticBySum(wv.asDiagonal().toDenseMatrix(), ev),
                1e-12 * (1.0 + ev.squaredNorm()))
        << t;
    EXPECT_NEAR(qcost.value(k), halfQuadraticBySum(wq.asDiagonal().toDenseMatrix(), eq),
                1e-12 * (1.0 + eq.squaredNorm()))
        << t;
    const VectorX et = difference(model, r_q, k.q);
    EXPECT_NEAR(tcost.value(k), halfQuadraticBySum(wt.asDiagonal().toDenseMatrix(), et),
                1e-12 * (1.0 + et.squaredNorm()))
        << t;
    // Gradients.
    const KnotGradient g = vcost.gradient(k);
    const MatrixX fd_v = fdVector(k.v, [&](const VectorX& v) {
      Knot kk = k;
      kk.v = v;
      return VectorX::Constant(1, vcost.value(kk));
    });
    EXPECT_LT(relativeError(g.v.transpose(), fd_v), 1e-8) << t;
    EXPECT_EQ(g.q.norm(), 0.0);
    for (OneTerm* cost : {&qcost, &tcost}) {
      const KnotGradient gq = cost->gradient(k);
      const MatrixX fd_q = fdConfiguration(model, k.q, [&](const VectorX& q) {
        Knot kk = k;
        kk.q = q;
        return VectorX::Constant(1, cost->value(kk));
      });
      EXPECT_LT(relativeError(gq.q.transpose(), fd_q), 1e-7)
          << t << (cost == &qcost ? " coordinates" : " tangent");
    }
  }
}

/// The gradient blocks of a KnotGradient side by side, as a row over z = [dq, v, a, u, f].
Eigen::RowVectorXd stacked(const KnotGradient& g) {
  Eigen::RowVectorXd row(g.q.size() + g.v.size() + g.a.size() + g.u.size() + g.f.size());
  row << g.q.transpose(), g.v.transpose(), g.a.transpose(), g.u.transpose(), g.f.transpose();
  return row;
}

// Full weights: 1/2 e^T W e with the off-diagonal entries, the gradient W e (finite
// differences), for each knot variable and for both configuration-error forms.
TEST(FullWeight, CostValueAndGradient) {
  const Model model = loadModel("anymal");
  const int nq = model.nq, nv = model.nv, nf = 12;
  std::mt19937 rng(93);
  for (int trial = 0; trial < 3; ++trial) {
    Knot k = randomKnot(model, nf, rng);
    k.t = 0.3 * trial;
    // v, a, u and f, each against a constant reference.
    const KnotVariable vars[] = {KnotVariable::Velocity, KnotVariable::Acceleration,
                                 KnotVariable::Torque, KnotVariable::Force};
    for (KnotVariable var : vars) {
      const int n = var == KnotVariable::Force ? nf : nv;
      const MatrixX W = randomFullWeight(n, rng);
      const VectorX r = randomVector(n, rng);
      OneTerm cost(std::make_shared<VariableResidual>(var, n, Reference::constant(r)), Weight::full(W), k);
      VectorX* x = var == KnotVariable::Velocity       ? &k.v
                   : var == KnotVariable::Acceleration ? &k.a
                   : var == KnotVariable::Torque       ? &k.u
                                                       : &k.f;
      const VectorX e = *x - r;
      EXPECT_NEAR(cost.value(k), halfQuadraticBySum(W, e), 1e-10 * (1.0 + halfQuadraticBySum(W, e)))
          << static_cast<int>(var);
      // ... which the diagonal alone would not give.
      EXPECT_GT(std::abs(cost.value(k) - halfQuadraticBySum(W.diagonal().asDiagonal().toDenseMatrix(), e)),
                1e-3);
      const KnotGradient g = cost.gradient(k);
      const VectorX x0 = *x;
      const MatrixX fd = fdVector(x0, [&](const VectorX& y) {
        *x = y;
        const double val = cost.value(k);
        *x = x0;
        return VectorX::Constant(1, val);
      });
      const VectorX& an = var == KnotVariable::Velocity       ? g.v
                          : var == KnotVariable::Acceleration ? g.a
                          : var == KnotVariable::Torque       ? g.u
                                                              : g.f;
      EXPECT_LT(relativeError(an.transpose(), fd), 1e-8) << static_cast<int>(var);
    }
    // Configuration: the coordinate form (nq x nq) and the tangent form (nv x nv).
    const VectorX qref = randomConfiguration(model, rng);
    const MatrixX Wq = randomFullWeight(nq, rng), Wt = randomFullWeight(nv, rng);
    OneTerm ccost(std::make_shared<ConfigurationResidual>(model, Reference::constant(qref),
                                                          ConfigurationError::Coordinates),
                  Weight::full(Wq), k);
    OneTerm tcost(std::make_shared<ConfigurationResidual>(model, Reference::constant(qref),
                                                          ConfigurationError::Tangent),
                  Weight::full(Wt), k);
    const VectorX ec = k.q - qref, et = difference(model, qref, k.q);
    EXPECT_NEAR(ccost.value(k), halfQuadraticBySum(Wq, ec), 1e-10 * (1.0 + halfQuadraticBySum(Wq, ec)));
    EXPECT_NEAR(tcost.value(k), halfQuadraticBySum(Wt, et), 1e-10 * (1.0 + halfQuadraticBySum(Wt, et)));
    for (OneTerm* cost : {&ccost, &tcost}) {
      const KnotGradient g = cost->gradient(k);
      const MatrixX fd = fdConfiguration(model, k.q, [&](const VectorX& q) {
        Knot kk = k;
        kk.q = q;
        return VectorX::Constant(1, cost->value(kk));
      });
      EXPECT_LT(relativeError(g.q.transpose(), fd), 1e-7) << (cost == &ccost ? "coordinates" : "tangent");
    }
  }
}

/// dr/dz by finite differences (q on the manifold), columns z = [dq, v, a, u, f].
MatrixX fdResidualJacobian(const Model& model, const Residual& res, ResidualData& d, Knot k) {
  auto r_of = [&](Knot& kk) -> VectorX {
    res.calc(kk.point(), d);
    return d.r;
  };
  const KnotLayout L = k.layout();
  MatrixX J(res.dim(), L.size());
  J.middleCols(L.q(), L.nv) = fdConfiguration(model, k.q, [&](const VectorX& q) {
    Knot kk = k;
    kk.q = q;
    return r_of(kk);
  });
  VectorX Knot::*members[] = {&Knot::v, &Knot::a, &Knot::u, &Knot::f};
  const int offsets[] = {L.v(), L.a(), L.u(), L.f()};
  for (int m = 0; m < 4; ++m) {
    VectorX& x = k.*members[m];
    if (x.size() == 0) continue;
    J.middleCols(offsets[m], x.size()) = fdVector(x, [&](const VectorX& y) {
      Knot kk = k;
      kk.*members[m] = y;
      return r_of(kk);
    });
  }
  return J;
}

// Every library residual, on ANYmal and on the odd-joint robot: calcJacobian equals the
// finite-difference Jacobian of calc, and addVjp equals J^T w for a random w; the residual
// reads only what reads() declares (zero columns elsewhere).
TEST(Residuals, VjpAndJacobianMatchFiniteDifferences) {
  for (const char* name : {"anymal", "odd"}) {
    const Model model = loadModel(name);
    const int nv = model.nv, nf = 6;
    std::mt19937 rng(95);
    const std::string frame = std::string(name) == "anymal" ? "RH_FOOT" : "tool_frame";
    const std::string body_frame = std::string(name) == "anymal" ? "LF_SHANK" : "hand";
    const Reference moving = Reference::function(7, [](double t, Eigen::Ref<VectorX> out) {
      out = placementToVector(SE3(exp3(Vec3(0.3, -0.2 * t, 0.5)), Vec3(0.2, -0.1, 0.3 + t)));
    });
    std::vector<std::shared_ptr<const Residual>> residuals = {
        std::make_shared<ConfigurationResidual>(model, Reference(randomConfiguration(model, rng)),
                                                ConfigurationError::Coordinates),
        std::make_shared<ConfigurationResidual>(model, Reference(randomConfiguration(model, rng)),
                                                ConfigurationError::Tangent),
        std::make_shared<VariableResidual>(KnotVariable::Velocity, nv, Reference(randomVector(nv, rng))),
        std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv),
        std::make_shared<VariableResidual>(KnotVariable::Torque, nv),
        std::make_shared<VariableResidual>(KnotVariable::Force, nf),
        std::make_shared<FramePlacementResidual>(model, frame, moving),
        std::make_shared<FrameTranslationResidual>(model, frame, Reference(Vec3(0.1, 0.2, -0.3))),
        std::make_shared<FrameVelocityResidual>(model, body_frame, Reference(randomVector(6, rng))),
        std::make_shared<CenterOfMassResidual>(model, Reference(Vec3(0.0, 0.1, 0.2)))};
    for (int trial = 0; trial < 2; ++trial) {
      Knot k = randomKnot(model, nf, rng);
      k.t = 0.4 + trial;
      for (const auto& res : residuals) {
        const std::string what = std::string(name) + " " + res->describe();
        std::unique_ptr<ResidualData> d = res->createData(k.layout());
        const MatrixX fd = fdResidualJacobian(model, *res, *d, k);
        const KnotPoint x = k.point();
        res->calc(x, *d);
        res->calcJacobian(x, *d);
        EXPECT_LT(relativeError(d->J, fd), 1e-7) << what;
        const VectorX w = randomVector(res->dim(), rng);
        const KnotLayout L = k.layout();
        KnotGradient g(L.nv, L.nu, L.nf);
        res->addVjp(x, *d, w, g);
        EXPECT_LT(relativeError(stacked(g), w.transpose() * fd), 1e-7) << what;
        // Declared reads: a block it does not read has zero columns.
        const ResidualReads reads = res->reads();
        const bool read[] = {reads.q, reads.v, reads.a, reads.u, reads.f};
        const int offsets[] = {L.q(), L.v(), L.a(), L.u(), L.f()};
        const int sizes[] = {L.nv, L.nv, L.nv, L.nu, L.nf};
        for (int b = 0; b < 5; ++b) {
          if (!read[b]) {
            EXPECT_EQ(fd.middleCols(offsets[b], sizes[b]).norm(), 0.0) << what << " block " << b;
          }
        }
        EXPECT_EQ(reads.kinematics, res->describe().find("frame") != std::string::npos ||
                                        res->describe() == "centre of mass")
            << what;
      }
    }
  }
}

// The Gauss-Newton Hessian of a weighted sum: sum_k w_k J_k^T W_k J_k with J_k from finite
// differences, and, for residuals linear in z (v, a, u, f), the finite-difference Hessian of
// the value itself.
TEST(CostSum, GaussNewtonHessian) {
  const Model model = loadModel("odd");
  const int nv = model.nv, nf = 6;
  std::mt19937 rng(96);
  Knot k = randomKnot(model, nf, rng);
  const KnotLayout L = k.layout();
  CostSum linear, all;
  const MatrixX Wv = randomFullWeight(nv, rng);
  linear.add("v", std::make_shared<VariableResidual>(KnotVariable::Velocity, nv), Weight::full(Wv), 2.0);
  linear.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv), Weight::scaledIdentity(nv, 0.3));
  linear.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, nv, Reference(randomVector(nv, rng))),
             Weight::diagonal(randomVector(nv, rng).cwiseAbs()));
  linear.add("f", std::make_shared<VariableResidual>(KnotVariable::Force, nf), Weight::scaledIdentity(nf, 0.7));
  CostData ld = linear.createData(L);
  MatrixX H = MatrixX::Zero(L.size(), L.size());
  linear.addGaussNewtonHessian(k.point(), ld, H);
  // The Hessian of the value, by finite differences of the gradient in v, a, u, f.
  auto gradient = [&](const VectorX& z) {
    Knot kk = k;
    kk.v = z.segment(0, nv);
    kk.a = z.segment(nv, nv);
    kk.u = z.segment(2 * nv, nv);
    kk.f = z.segment(3 * nv, nf);
    KnotGradient g(L.nv, L.nu, L.nf);
    linear.addGradient(kk.point(), ld, g);
    return VectorX(stacked(g).transpose().tail(L.size() - nv));
  };
  VectorX z(L.size() - nv);
  z << k.v, k.a, k.u, k.f;
  const MatrixX fdH = fdVector(z, gradient);
  EXPECT_LT(relativeError(H.bottomRightCorner(L.size() - nv, L.size() - nv), fdH), 1e-7);
  EXPECT_EQ(H.topRows(nv).norm(), 0.0);

  // Nonlinear terms: J^T W J with the finite-difference Jacobians.
  const auto place = std::make_shared<FramePlacementResidual>(model, "tool_frame",
                                                              SE3(exp3(Vec3(0.1, 0.2, 0.3)), Vec3(0.3, 0.0, 0.5)));
  const auto com = std::make_shared<CenterOfMassResidual>(model, Reference(Vec3(0.1, 0.0, 0.2)));
  const auto vel = std::make_shared<FrameVelocityResidual>(model, "hand");
  const MatrixX Wp = randomFullWeight(6, rng);
  all.add("place", place, Weight::full(Wp), 1.5);
  all.add("com", com, Weight::scaledIdentity(3, 4.0));
  all.add("vel", vel, Weight::scaledIdentity(6, 0.5));
  CostData ad = all.createData(L);
  MatrixX Ha = MatrixX::Zero(L.size(), L.size());
  all.addGaussNewtonHessian(k.point(), ad, Ha);
  auto rd = place->createData(L);
  const MatrixX Jp = fdResidualJacobian(model, *place, *rd, k);
  auto cd = com->createData(L);
  const MatrixX Jc = fdResidualJacobian(model, *com, *cd, k);
  auto vd = vel->createData(L);
  const MatrixX Jv = fdResidualJacobian(model, *vel, *vd, k);
  const MatrixX expected = 1.5 * Jp.transpose() * Wp * Jp + 4.0 * Jc.transpose() * Jc + 0.5 * Jv.transpose() * Jv;
  EXPECT_LT(relativeError(Ha, expected), 1e-6);
  EXPECT_LT((Ha - Ha.transpose()).norm(), 1e-12 * (1.0 + Ha.norm()));
}

// The fused pass of the Newton linearisation (CostSum::linearize) gives what value(),
// addGradient() and addGaussNewtonHessian() give separately: on a floating base (the
// configuration term through its Jacobian) and on a fixed one (nq = nv: through its identity
// block, like the v, a, u and f terms), with frame terms, full weights and term weights.
TEST(CostSum, FusedPassEqualsTheSeparateOnes) {
  const std::string odd = modelDirectory() + "/test/odd_joints.urdf";
  for (const std::string& spec : {odd + "@floating", odd}) {
    const Model model = loadModel(spec);
    const int nv = model.nv, nf = 6;
    std::mt19937 rng(97);
    Knot k = randomKnot(model, nf, rng);
    const KnotLayout L = k.layout();
    CostSum sum;
    sum.add("q", std::make_shared<ConfigurationResidual>(model, Reference(randomConfiguration(model, rng))),
            Weight::diagonal(randomVector(model.nq, rng).cwiseAbs()), 0.7);
    sum.add("qt", std::make_shared<ConfigurationResidual>(model, Reference(randomConfiguration(model, rng)),
                                                          ConfigurationError::Tangent),
            Weight::full(randomFullWeight(nv, rng)));
    sum.add("v", std::make_shared<VariableResidual>(KnotVariable::Velocity, nv, Reference(randomVector(nv, rng))),
            Weight::full(randomFullWeight(nv, rng)), 2.0);
    sum.add("a", std::make_shared<VariableResidual>(KnotVariable::Acceleration, nv), Weight::scaledIdentity(nv, 0.3));
    sum.add("u", std::make_shared<VariableResidual>(KnotVariable::Torque, nv), Weight::diagonal(randomVector(nv, rng).cwiseAbs()));
    sum.add("f", std::make_shared<VariableResidual>(KnotVariable::Force, nf), Weight::scaledIdentity(nf, 0.7), 3.0);
    sum.add("place", std::make_shared<FramePlacementResidual>(model, "tool_frame", SE3(exp3(Vec3(0.1, 0.2, 0.3)), Vec3(0.3, 0.0, 0.5))),
            Weight::full(randomFullWeight(6, rng)), 1.5);
    sum.add("com", std::make_shared<CenterOfMassResidual>(model, Reference(Vec3(0.1, 0.0, 0.2))), Weight::scaledIdentity(3, 4.0));
    sum.add("vel", std::make_shared<FrameVelocityResidual>(model, "hand"), Weight::scaledIdentity(6, 0.5));
    CostData sd = sum.createData(L), fd = sum.createData(L);
    const KnotPoint x = k.point();
    const double value = sum.value(x, sd);
    KnotGradient g(L.nv, L.nu, L.nf), gf(L.nv, L.nu, L.nf);
    sum.addGradient(x, sd, g);
    MatrixX H = MatrixX::Zero(L.size(), L.size()), Hf = MatrixX::Zero(L.size(), L.size());
    sum.addGaussNewtonHessian(x, sd, H);
    const double fused = sum.linearize(x, fd, gf, Hf);
    EXPECT_LT(std::abs(fused - value), 1e-12 * (1.0 + std::abs(value))) << spec;
    EXPECT_LT((stacked(gf) - stacked(g)).norm(), 1e-12 * (1.0 + stacked(g).norm())) << spec;
    EXPECT_LT((Hf - H).norm(), 1e-12 * (1.0 + H.norm())) << spec;
  }
}

// A term whose residual does not fit its block of the knot is an error in the fused pass, as
// the stages' checks make it at setup.
TEST(CostSum, FusedPassRefusesATermOfTheWrongSize) {
  const Model model = loadModel("odd");
  std::mt19937 rng(98);
  Knot k = randomKnot(model, 0, rng);
  const KnotLayout L = k.layout();
  CostSum sum;
  sum.add("v", std::make_shared<VariableResidual>(KnotVariable::Velocity, model.nv + 1),
          Weight::scaledIdentity(model.nv + 1, 1.0));
  CostData d = sum.createData(L);
  KnotGradient g(L.nv, L.nu, L.nf);
  MatrixX H = MatrixX::Zero(L.size(), L.size());
  EXPECT_THROW(sum.linearize(k.point(), d, g, H), Error);
}

TEST(FullWeight, NonSymmetricOrWronglySizedWeightsAreErrors) {
  const Model model = loadModel("anymal");
  const int nq = model.nq, nv = model.nv;
  std::mt19937 rng(94);
  MatrixX W = randomFullWeight(nv, rng);
  W(0, 3) += 0.5;  // no longer symmetric
  try {
    Weight::full(W);
    FAIL() << "a non-symmetric weight was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("symmetric"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Weight::full(MatrixX::Identity(nv, nv + 1)), Error);  // not square
  MatrixX Wnan = MatrixX::Identity(nv, nv);
  Wnan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Weight::full(Wnan), Error);
  // Symmetric but indefinite.
  MatrixX Wneg = MatrixX::Identity(3, 3);
  Wneg(0, 1) = Wneg(1, 0) = 2.0;
  try {
    Weight::full(Wneg);
    FAIL() << "an indefinite weight was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("positive semidefinite"), std::string::npos) << e.what();
  }
  // A weight of the wrong size for the residual it weighs.
  const Reference qref = Reference::constant(neutralConfiguration(model));
  CostSum sum;
  EXPECT_THROW(sum.add("q", std::make_shared<ConfigurationResidual>(model, qref, ConfigurationError::Coordinates),
                       Weight::full(MatrixX::Identity(nv, nv))),
               Error);  // needs nq x nq
  EXPECT_THROW(sum.add("q", std::make_shared<ConfigurationResidual>(model, qref, ConfigurationError::Tangent),
                       Weight::full(MatrixX::Identity(nq, nq))),
               Error);  // needs nv x nv
  EXPECT_THROW(VariableResidual(KnotVariable::Velocity, nv, Reference::constant(VectorX::Zero(nv - 1))),
               Error);  // reference and residual disagree
  // Kinematic residuals: an unknown frame, a reference of the wrong size.
  EXPECT_THROW(FramePlacementResidual(model, "no_such_frame", SE3::Identity()), Error);
  EXPECT_THROW(FrameTranslationResidual(model, "LF_FOOT", Reference(VectorX::Zero(4))), Error);
  EXPECT_THROW(FrameVelocityResidual(model, "LF_FOOT", Reference(VectorX::Zero(3))), Error);
  EXPECT_THROW(CenterOfMassResidual(model, Reference(VectorX::Zero(2))), Error);
  EXPECT_THROW(FramePlacementResidual(model, "LF_FOOT", Reference(VectorX::Zero(6))), Error);
  // A torque residual of the wrong size is refused by the problem that would use it.
  OcpCase c = makeOcpCase("anymal");
  InverseDynamicsOcpSettings s;
  s.N = 3;
  s.contacts = c.contacts;
  CostSum stage = c.stage;
  stage.add("u_full", std::make_shared<VariableResidual>(KnotVariable::Torque, nv - 6),
            Weight::full(MatrixX::Identity(nv - 6, nv - 6)));
  EXPECT_THROW(InverseDynamicsOcp(*c.model, stage, c.terminal, s), Error);
  // The right size is accepted.
  CostSum good = c.stage;
  good.add("u_full", std::make_shared<VariableResidual>(KnotVariable::Torque, nv), Weight::full(randomFullWeight(nv, rng)));
  EXPECT_NO_THROW(InverseDynamicsOcp(*c.model, good, c.terminal, s));
  // A kinematic term in the terminal cost is fine; a control term is not.
  CostSum terminal = c.terminal;
  terminal.add("foot", std::make_shared<FrameTranslationResidual>(*c.model, "LF_FOOT", Reference(Vec3::Zero())),
               Weight::scaledIdentity(3, 1.0));
  EXPECT_NO_THROW(InverseDynamicsOcp(*c.model, c.stage, terminal, s));
}

}  // namespace
}  // namespace idmpc::test
