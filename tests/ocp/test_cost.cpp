// Cost terms on their own: sampled (trajectory) references interpolate as documented, and
// costs with such references or with full weight matrices have the value 1/2 e^T W e and the
// gradient finite differences give.

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "idmpc/error.hpp"
#include "idmpc/ocp/cost.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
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

struct Knot {
  double t = 0.0;
  VectorX q, v, a, u, f;
  KnotPoint point() const { return {t, q, v, a, u, f}; }
};

Knot randomKnot(const Model& model, int nf, std::mt19937& rng) {
  Knot k;
  const State st = randomState(model, rng);
  k.q = st.q;
  k.v = st.v;
  k.a = st.a;
  k.u = st.tau;
  k.f = randomVector(nf, rng);
  return k;
}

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
  const QuadraticCost vcost(KnotVariable::Velocity, Weight::diagonal(wv), vref);
  const ConfigurationCost qcost(model, Weight::diagonal(wq), qref, ConfigurationError::Coordinates);
  const ConfigurationCost tcost(model, Weight::diagonal(wt), qref, ConfigurationError::Tangent);

  for (double t : {-0.1, 0.0, 0.13, 0.2, 0.41, 0.59, 0.6, 0.9}) {
    Knot k = randomKnot(model, 0, rng);
    k.t = t;
    const VectorX r_v = interpolate(times, vsamples, t);
    const VectorX r_q = interpolate(times, qsamples, t);
    // Values.
    const VectorX ev = k.v - r_v, eq = k.q - r_q;
    EXPECT_NEAR(vcost.value(k.point()), halfQuadraticBySum(wv.asDiagonal().toDenseMatrix(), ev),
                1e-12 * (1.0 + ev.squaredNorm()))
        << t;
    EXPECT_NEAR(qcost.value(k.point()), halfQuadraticBySum(wq.asDiagonal().toDenseMatrix(), eq),
                1e-12 * (1.0 + eq.squaredNorm()))
        << t;
    const VectorX et = difference(model, r_q, k.q);
    EXPECT_NEAR(tcost.value(k.point()), halfQuadraticBySum(wt.asDiagonal().toDenseMatrix(), et),
                1e-12 * (1.0 + et.squaredNorm()))
        << t;
    // Gradients.
    KnotGradient g(nv, nv, 0);
    vcost.addGradient(k.point(), g);
    const MatrixX fd_v = fdVector(k.v, [&](const VectorX& v) {
      Knot kk = k;
      kk.v = v;
      return VectorX::Constant(1, vcost.value(kk.point()));
    });
    EXPECT_LT(relativeError(g.v.transpose(), fd_v), 1e-8) << t;
    EXPECT_EQ(g.q.norm(), 0.0);
    for (const ConfigurationCost* cost : {&qcost, &tcost}) {
      KnotGradient gq(nv, nv, 0);
      cost->addGradient(k.point(), gq);
      const MatrixX fd_q = fdConfiguration(model, k.q, [&](const VectorX& q) {
        Knot kk = k;
        kk.q = q;
        return VectorX::Constant(1, cost->value(kk.point()));
      });
      EXPECT_LT(relativeError(gq.q.transpose(), fd_q), 1e-7)
          << t << (cost == &qcost ? " coordinates" : " tangent");
    }
  }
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
      const QuadraticCost cost(var, Weight::full(W), Reference::constant(r));
      VectorX* x = var == KnotVariable::Velocity       ? &k.v
                   : var == KnotVariable::Acceleration ? &k.a
                   : var == KnotVariable::Torque       ? &k.u
                                                       : &k.f;
      const VectorX e = *x - r;
      EXPECT_NEAR(cost.value(k.point()), halfQuadraticBySum(W, e), 1e-10 * (1.0 + halfQuadraticBySum(W, e)))
          << static_cast<int>(var);
      // ... which the diagonal alone would not give.
      EXPECT_GT(std::abs(cost.value(k.point()) -
                         halfQuadraticBySum(W.diagonal().asDiagonal().toDenseMatrix(), e)),
                1e-3);
      KnotGradient g(nv, nv, nf);
      cost.addGradient(k.point(), g);
      const VectorX x0 = *x;
      const MatrixX fd = fdVector(x0, [&](const VectorX& y) {
        *x = y;
        const double val = cost.value(k.point());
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
    const ConfigurationCost ccost(model, Weight::full(Wq), Reference::constant(qref),
                                  ConfigurationError::Coordinates);
    const ConfigurationCost tcost(model, Weight::full(Wt), Reference::constant(qref),
                                  ConfigurationError::Tangent);
    const VectorX ec = k.q - qref, et = difference(model, qref, k.q);
    EXPECT_NEAR(ccost.value(k.point()), halfQuadraticBySum(Wq, ec), 1e-10 * (1.0 + halfQuadraticBySum(Wq, ec)));
    EXPECT_NEAR(tcost.value(k.point()), halfQuadraticBySum(Wt, et), 1e-10 * (1.0 + halfQuadraticBySum(Wt, et)));
    for (const ConfigurationCost* cost : {&ccost, &tcost}) {
      KnotGradient g(nv, nv, nf);
      cost->addGradient(k.point(), g);
      const MatrixX fd = fdConfiguration(model, k.q, [&](const VectorX& q) {
        Knot kk = k;
        kk.q = q;
        return VectorX::Constant(1, cost->value(kk.point()));
      });
      EXPECT_LT(relativeError(g.q.transpose(), fd), 1e-7)
          << (cost == &ccost ? "coordinates" : "tangent");
    }
  }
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
  // A symmetric weight of the wrong size for the error it weighs.
  const Reference qref = Reference::constant(neutralConfiguration(model));
  EXPECT_THROW(ConfigurationCost(model, Weight::full(MatrixX::Identity(nv, nv)), qref,
                                 ConfigurationError::Coordinates),
               Error);  // needs nq x nq
  EXPECT_THROW(ConfigurationCost(model, Weight::full(MatrixX::Identity(nq, nq)), qref,
                                 ConfigurationError::Tangent),
               Error);  // needs nv x nv
  EXPECT_THROW(QuadraticCost(KnotVariable::Velocity, Weight::full(MatrixX::Identity(nv, nv)),
                             Reference::constant(VectorX::Zero(nv - 1))),
               Error);  // reference and weight disagree
  // A torque weight of the wrong size is refused by the problem that would use it.
  OcpCase c = makeOcpCase("anymal");
  InverseDynamicsOcpSettings s;
  s.N = 3;
  s.contacts = c.contacts;
  CostSum stage = c.stage;
  stage.add("u_full", std::make_shared<QuadraticCost>(KnotVariable::Torque,
                                                      Weight::full(MatrixX::Identity(nv - 6, nv - 6))));
  EXPECT_THROW(InverseDynamicsOcp(*c.model, stage, c.terminal, s), Error);
  // The right size is accepted.
  CostSum good = c.stage;
  good.add("u_full", std::make_shared<QuadraticCost>(KnotVariable::Torque,
                                                     Weight::full(randomFullWeight(nv, rng))));
  EXPECT_NO_THROW(InverseDynamicsOcp(*c.model, good, c.terminal, s));
}

}  // namespace
}  // namespace idmpc::test
