#include "idmpc/rbd/data.hpp"

namespace idmpc {

Data::Data(const Model& model)
    : liMi(model.nbodies),
      oMi(model.nbodies),
      v(model.nbodies),
      a(model.nbodies),
      a_gf(model.nbodies),
      oMf(model.frames.size()),
      f(model.nbodies),
      fext(model.nbodies),
      Ycrb(model.nbodies),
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
      Fcrb(Matrix6X::Zero(6, model.nv)),
      Fminv(model.nbodies, Matrix6X::Zero(6, model.nv)),
      Ftmp(Matrix6X::Zero(6, model.nv)),
      J(Matrix6X::Zero(6, model.nv)),
      tmp_nv(VectorX::Zero(model.nv)) {}

}  // namespace idmpc
