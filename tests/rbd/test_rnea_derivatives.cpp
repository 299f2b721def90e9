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

TEST_P(RneaDerivatives, VectorJacobianProductsEqualFullMatrices) {
  const Model& model = *model_;
  Data data(model), vjp_data(model);
  const std::vector<FrameForce> forces = testForces(model);
  const int nf = totalDim(forces);
  MatrixX dtau_df(model.nv, nf);
  VectorX wdq(model.nv), wdv(model.nv), wda(model.nv), wdf(nf);
  std::mt19937 rng(23);
  for (int s = 0; s < kStates; ++s) {
    const State x = randomState(model, rng);
    const VectorX w = randomVector(model.nv, rng);
    // Without external forces.
    computeRneaDerivatives(model, data, x.q, x.v, x.a);
    computeRneaWorld(model, vjp_data, x.q, x.v, x.a);
    rneaVjp(model, vjp_data, w, wdq, wdv, wda);
    const double scale = 1.0 + w.norm();
    ASSERT_LT((wdq - data.dtau_dq.transpose() * w).norm() / scale, 1e-10 * (1 + data.dtau_dq.norm()));
    ASSERT_LT((wdv - data.dtau_dv.transpose() * w).norm() / scale, 1e-10 * (1 + data.dtau_dv.norm()));
    ASSERT_LT((wda - data.M.transpose() * w).norm() / scale, 1e-10 * (1 + data.M.norm()));
    // With external forces.
    const VectorX f = randomVector(nf, rng, 30.0);
    computeRneaDerivatives(model, data, x.q, x.v, x.a, forces, f, dtau_df);
    computeRneaWorld(model, vjp_data, x.q, x.v, x.a, forces, f);
    rneaVjp(model, vjp_data, forces, f, w, wdq, wdv, wda, wdf);
    ASSERT_LT((wdq - data.dtau_dq.transpose() * w).norm() / scale, 1e-10 * (1 + data.dtau_dq.norm()))
        << "state " << s;
    ASSERT_LT((wdv - data.dtau_dv.transpose() * w).norm() / scale, 1e-10 * (1 + data.dtau_dv.norm()));
    ASSERT_LT((wda - data.M.transpose() * w).norm() / scale, 1e-10 * (1 + data.M.norm()));
    ASSERT_LT((wdf - dtau_df.transpose() * w).norm() / scale, 1e-10 * (1 + dtau_df.norm()));
  }
}

// The local-frame ID products against the dense matrices, and tau against rnea(): in one call
// (rneaWithVjpLocal) and in two steps (computeRneaLocal, then rneaVjpLocalAfterRnea), whose
// world motions for the frame derivatives (worldMotionsFromLocal) must equal the world pass's.
TEST_P(RneaDerivatives, LocalVectorJacobianProductsEqualFullMatrices) {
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
    // |vjp - A^T w| / (1 + |w|) against 1e-10 (1 + |A|), as above.
    auto error = [&](const VectorX& vjp, const MatrixX& A) {
      return (vjp - A.transpose() * w).norm() / (1.0 + w.norm()) / (1.0 + A.norm());
    };
    // Each way on fresh data and outputs, so that neither can pass on what the other left.
    auto fresh = [&] {
      vjp_data = Data(model);
      for (VectorX* o : {&wdq, &wdv, &wda, &wdf}) o->setConstant(std::nan(""));
    };
    computeRneaDerivatives(model, data, x.q, x.v, x.a);
    const VectorX tau = rnea(model, ref, x.q, x.v, x.a);
    for (bool two_step : {true, false}) {
      fresh();
      if (two_step) {
        ASSERT_LT(relativeError(computeRneaLocal(model, vjp_data, x.q, x.v, x.a), tau), 1e-12);
        rneaVjpLocalAfterRnea(model, vjp_data, x.v, x.a, w, wdq, wdv, wda);
      } else {
        ASSERT_LT(relativeError(rneaWithVjpLocal(model, vjp_data, x.q, x.v, x.a, w, wdq, wdv, wda), tau),
                  1e-12);
      }
      ASSERT_LT(error(wdq, data.dtau_dq), 1e-10) << "state " << s << " two-step " << two_step;
      ASSERT_LT(error(wdv, data.dtau_dv), 1e-10);
      ASSERT_LT(error(wda, data.M), 1e-10);
    }
    const VectorX f = randomVector(nf, rng, 30.0);
    computeRneaDerivatives(model, data, x.q, x.v, x.a, forces, f, dtau_df);
    const VectorX tauf = rnea(model, ref, x.q, x.v, x.a, forces, f);
    for (bool two_step : {false, true}) {  // the two-step pass last: its world motions below
      fresh();
      if (two_step) {
        ASSERT_LT(relativeError(computeRneaLocal(model, vjp_data, x.q, x.v, x.a, forces, f), tauf), 1e-12);
        rneaVjpLocalAfterRnea(model, vjp_data, x.v, x.a, forces, f, w, wdq, wdv, wda, wdf);
      } else {
        ASSERT_LT(relativeError(rneaWithVjpLocal(model, vjp_data, x.q, x.v, x.a, forces, f, w, wdq,
                                                 wdv, wda, wdf),
                                tauf),
                  1e-12);
      }
      ASSERT_LT(error(wdq, data.dtau_dq), 1e-10) << "state " << s << " two-step " << two_step;
      ASSERT_LT(error(wdv, data.dtau_dv), 1e-10);
      ASSERT_LT(error(wda, data.M), 1e-10);
      ASSERT_LT(error(wdf, dtau_df), 1e-10);
    }
    // computeRneaDerivatives left the world pass in data; the two-step pass with forces is
    // the last in vjp_data.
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
