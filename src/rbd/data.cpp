#include "idmpc/rbd/data.hpp"

#include <string>

#include "idmpc/util/memory.hpp"

namespace idmpc {

namespace {

// The model's body count, after refusing a Data the machine cannot hold (docs/layers.md,
// "Threads"): the six nv x nv matrices (M, Minv and the derivatives of RNEA and ABA) and
// M^-1's 6 x nv columns per body dominate.
int checkedBodies(const Model& model) {
  const double nv = model.nv, nb = model.nbodies;
  checkMemory("Data", "the workspace of a model of nv = " + std::to_string(model.nv) + " and " +
                          std::to_string(model.nbodies - 1) + " bodies",
              8.0 * (6 * nv * nv + 6 * nv * nb + 60 * nb));
  return model.nbodies;
}

}  // namespace

Data::Data(const Model& model)
    : liMi(checkedBodies(model)),
      oMi(model.nbodies),
      v(model.nbodies),
      a(model.nbodies),
      a_gf(model.nbodies),
      oMf(model.frames.size()),
      f(model.nbodies),
      fext(model.nbodies),
      Yaba(model.nbodies, Mat6::Zero()),
      pA(model.nbodies),
      c(model.nbodies),
      U(Matrix6X::Zero(6, model.nv)),
      Dinv(Matrix6X::Zero(6, model.nv)),
      u(VectorX::Zero(model.nv)),
      tau(VectorX::Zero(model.nv)),
      ddq(VectorX::Zero(model.nv)),
      nle(VectorX::Zero(model.nv)),
      g(VectorX::Zero(model.nv)),
      M(MatrixX::Zero(model.nv, model.nv)),
      Minv(MatrixX::Zero(model.nv, model.nv)),
      Ycrb(model.nbodies),
      Fcrb(Matrix6X::Zero(6, model.nv)),
      J(Matrix6X::Zero(6, model.nv)),
      tmp_nv(VectorX::Zero(model.nv)),
      minv{std::vector<Mat6>(model.nbodies, Mat6::Zero()), Matrix6X::Zero(6, model.nv),
           Matrix6X::Zero(6, model.nv),
           std::vector<Matrix6X>(model.nbodies, Matrix6X::Zero(6, model.nv))},
      ov(model.nbodies),
      oa_gf(model.nbodies),
      oa(model.nbodies),
      oY(model.nbodies),
      oh(model.nbodies),
      oF(model.nbodies),
      oBc(model.nbodies, Mat6::Zero()),
      oWc(model.nbodies, Mat6::Zero()),
      ofext(model.nbodies),
      dVdq(Matrix6X::Zero(6, model.nv)),
      dAdq(Matrix6X::Zero(6, model.nv)),
      dAdv(Matrix6X::Zero(6, model.nv)),
      dAdq_nog(Matrix6X::Zero(6, model.nv)),
      dtau_dq(MatrixX::Zero(model.nv, model.nv)),
      dtau_dv(MatrixX::Zero(model.nv, model.nv)),
      ddq_dq(MatrixX::Zero(model.nv, model.nv)),
      ddq_dv(MatrixX::Zero(model.nv, model.nv)),
      vjp_dq(VectorX::Zero(model.nv)),
      vjp_dv(VectorX::Zero(model.nv)),
      vjp_da(VectorX::Zero(model.nv)),
      tmp2_nv(VectorX::Zero(model.nv)),
      aba_v(VectorX::Zero(model.nv)),
      pB(model.nbodies),
      uB(VectorX::Zero(model.nv)),
      Ubar(Matrix6X::Zero(6, model.nv)),
      minv_w(VectorX::Zero(model.nv)),
      lsigma(model.nbodies),
      leta(model.nbodies),
      lbeta(model.nbodies, Vec3::Zero()),
      lomega(model.nbodies, Vec3::Zero()),
      placed_q(VectorX::Zero(model.nq)) {}

}  // namespace idmpc
