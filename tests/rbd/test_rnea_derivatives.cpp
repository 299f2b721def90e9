// d rnea / d(q, v, a, f) against central finite differences on the manifold, and the O(n)
// vector-Jacobian products against w^T times the full matrices.

#include <gtest/gtest.h>

#include <cmath>

#include <functional>
#include <random>

#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "support/finite_differences.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

constexpr int kStates = 50;
constexpr double kFdTol = 1e-6;

class RneaDerivatives : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = std::make_unique<Model>(loadModel(GetParam())); }
  std::unique_ptr<Model> model_;
};

TEST_P(RneaDerivatives, MatchFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd_data(model);
  std::mt19937 rng(21);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    computeRneaDerivatives(model, data, x.q, x.v, x.a);
    auto tau = [&](const VectorX& q, const VectorX& v, const VectorX& a) -> VectorX {
      return rnea(model, fd_data, q, v, a);
    };
    const MatrixX dq = fdConfiguration(model, x.q, [&](const VectorX& q) { return tau(q, x.v, x.a); });
    const MatrixX dv = fdVector(x.v, [&](const VectorX& v) { return tau(x.q, v, x.a); });
    ASSERT_LT(relativeError(data.dtau_dq, dq), kFdTol) << "dq, state " << s;
    ASSERT_LT(relativeError(data.dtau_dv, dv), kFdTol) << "dv, state " << s;
    ASSERT_LT(relativeError(data.M, crba(model, fd_data, x.q)), 1e-12) << "M, state " << s;
    ASSERT_LT(relativeError(data.tau, tau(x.q, x.v, x.a)), 1e-12);
  }
}

TEST_P(RneaDerivatives, WithFrameForcesMatchFiniteDifferences) {
  const Model& model = *model_;
  Data data(model), fd_data(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX dtau_df(model.nv, nf);
  std::mt19937 rng(22);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    const VectorX f = randomVector(nf, rng, 30.0);
    computeRneaDerivatives(model, data, x.q, x.v, x.a, forces, f, dtau_df);
    auto tau = [&](const VectorX& q, const VectorX& v, const VectorX& ff) -> VectorX {
      return rnea(model, fd_data, q, v, x.a, forces, ff);
    };
    ASSERT_LT(relativeError(data.tau, tau(x.q, x.v, f)), 1e-12);
    const MatrixX dq = fdConfiguration(model, x.q, [&](const VectorX& q) { return tau(q, x.v, f); });
    const MatrixX dv = fdVector(x.v, [&](const VectorX& v) { return tau(x.q, v, f); });
    const MatrixX df = fdVector(f, [&](const VectorX& ff) { return tau(x.q, x.v, ff); });
    ASSERT_LT(relativeError(data.dtau_dq, dq), kFdTol) << "dq, state " << s;
    ASSERT_LT(relativeError(data.dtau_dv, dv), kFdTol) << "dv, state " << s;
    ASSERT_LT(relativeError(dtau_df, df), kFdTol) << "df, state " << s;
  }
}

// The ID products after rnea() against the dense matrices, with and without frame forces,
// and the world motions of that pass for the frame derivatives (worldMotionsFromLocal) against
// the world pass's.
TEST_P(RneaDerivatives, VectorJacobianProductsEqualFullMatrices) {
  const Model& model = *model_;
  Data data(model), vjp_data(model), ref(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX dtau_df(model.nv, nf);
  VectorX wdq(model.nv), wdv(model.nv), wda(model.nv), wdf(nf);
  std::mt19937 rng(24);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    const VectorX w = randomVector(model.nv, rng);
    // |vjp - A^T w| / (1 + |w|) against 1e-10 (1 + |A|).
    auto error = [&](const VectorX& vjp, const MatrixX& A) {
      return (vjp - A.transpose() * w).norm() / (1.0 + w.norm()) / (1.0 + A.norm());
    };
    // On fresh data and outputs, so that nothing passes on what an earlier call left.
    auto fresh = [&] {
      vjp_data = Data(model);
      for (VectorX* o : {&wdq, &wdv, &wda, &wdf}) o->setConstant(std::nan(""));
    };
    computeRneaDerivatives(model, data, x.q, x.v, x.a);
    fresh();
    ASSERT_LT(relativeError(rnea(model, vjp_data, x.q, x.v, x.a), data.tau), 1e-12);
    rneaVjp(model, vjp_data, x.v, x.a, w, wdq, wdv, wda);
    ASSERT_LT(error(wdq, data.dtau_dq), 1e-10) << "state " << s;
    ASSERT_LT(error(wdv, data.dtau_dv), 1e-10);
    ASSERT_LT(error(wda, data.M), 1e-10);
    // Several cotangents on one pass.
    const VectorX w2 = randomVector(model.nv, rng);
    rneaVjp(model, vjp_data, x.v, x.a, w2, wdq, wdv, wda);
    ASSERT_LT((wdq - data.dtau_dq.transpose() * w2).norm() / (1.0 + w2.norm()),
              1e-10 * (1.0 + data.dtau_dq.norm()));

    const VectorX f = randomVector(nf, rng, 30.0);
    computeRneaDerivatives(model, data, x.q, x.v, x.a, forces, f, dtau_df);
    fresh();
    ASSERT_LT(relativeError(rnea(model, vjp_data, x.q, x.v, x.a, forces, f),
                            rnea(model, ref, x.q, x.v, x.a, forces, f)),
              1e-12);
    rneaVjp(model, vjp_data, x.v, x.a, forces, f, w, wdq, wdv, wda, wdf);
    ASSERT_LT(error(wdq, data.dtau_dq), 1e-10) << "state " << s;
    ASSERT_LT(error(wdv, data.dtau_dv), 1e-10);
    ASSERT_LT(error(wda, data.M), 1e-10);
    ASSERT_LT(error(wdf, dtau_df), 1e-10);
    // computeRneaDerivatives left the world pass in data.
    worldMotionsFromLocal(model, vjp_data);
    for (int i = 1; i < model.nbodies; ++i) {
      const double scale_v = 1.0 + data.ov[i].toVector().norm();
      const double scale_a = 1.0 + data.oa[i].toVector().norm();
      ASSERT_LT((vjp_data.ov[i].toVector() - data.ov[i].toVector()).norm(), 1e-11 * scale_v);
      ASSERT_LT((vjp_data.oa[i].toVector() - data.oa[i].toVector()).norm(), 1e-11 * scale_a);
      ASSERT_LT((vjp_data.oa_gf[i].toVector() - data.oa_gf[i].toVector()).norm(), 1e-11 * scale_a);
      ASSERT_LT((vjp_data.oMi[i].p - data.oMi[i].p).norm(), 1e-12);
      ASSERT_LT((vjp_data.oMi[i].R - data.oMi[i].R).norm(), 1e-12);
    }
    ASSERT_LT((vjp_data.J - data.J).norm(), 1e-12 * (1.0 + data.J.norm()));
  }
}

std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(Models, RneaDerivatives, ::testing::ValuesIn(allModelNames()), paramName);

}  // namespace
}  // namespace idmpc::test
