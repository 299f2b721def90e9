#include "idmpc/rbd/rnea.hpp"

#include "checks.hpp"
#include "forward_pass.hpp"

namespace idmpc {
namespace {

// The forward pass (forward_pass.hpp) with the accelerations with gravity a_gf (the base is
// given the acceleration -g), and the body forces f_i = I_i a_i + v_i x* I_i v_i
// (Featherstone 2008, Table 5.1). With kWorld it also fills oMi (to place world-aligned
// external forces).
template <bool kWorld>
IDMPC_FLATTEN void rneaForwardPass(const Model& model, Data& data, ConstVecRef q, ConstVecRef v,
                                   ConstVecRef a) {
  kernels::localForwardPass<kernels::Order::Acceleration, kWorld, true>(
      model, data, q.data(), v.data(), a.data(), data.a_gf, [&](int i, const Motion&) {
        const Inertia& Y = model.inertias[i];
        data.f[i] = Y * data.a_gf[i] + crossDual(data.v[i], Y * data.v[i]);
      });
}

// Backward pass: tau_i = S_i^T f_i, f_parent += liMi f_i.
void rneaBackwardPass(const Model& model, Data& data) {
  for (int i = model.nbodies - 1; i > 0; --i) {
    kernels::projectForce(model.joints[i], data.f[i], data.tau.data());
    const int p = model.parents[i];
    if (p > 0) data.f[p] += data.liMi[i].act(data.f[i]);
  }
}

}  // namespace

const VectorX& rnea(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  const detail::PassTag pass_tag(data, Data::kVelocities | Data::kRneaPass, q);
  detail::checkState(__func__, model, q, v, a);
  rneaForwardPass<false>(model, data, q, v, a);
  rneaBackwardPass(model, data);
  return data.tau;
}

void detail::addFrameForcesToBodies(const Model& model, Data& data,
                                    const std::vector<FrameForce>& forces, const double* f) {
  for (int i = 0; i < model.nbodies; ++i) data.fext[i].setZero();
  int k = 0;
  for (const FrameForce& c : forces) {
    const Frame& fr = model.frames[c.frame];
    const Eigen::Map<const Vec3> f_lin(f + k);
    if (c.type == ContactType::Point) {
      // World-aligned force at the frame origin, moved into the body's axes and origin.
      const Vec3 fb = data.oMi[fr.body].R.transpose() * f_lin;
      data.fext[fr.body] += Force(fb, fr.placement.p.cross(fb));
      k += 3;
    } else {
      data.fext[fr.body] += fr.placement.act(Force(f_lin, Eigen::Map<const Vec3>(f + k + 3)));
      k += 6;
    }
  }
}

void frameForcesToBodies(const Model& model, Data& data, const std::vector<FrameForce>& forces,
                         ConstVecRef f) {
  detail::checkFrameForces(__func__, model, forces, f.size());
  for (const FrameForce& c : forces) {
    if (c.type == ContactType::Point) detail::requireHolds(__func__, data, Data::kPlacements);
  }
  detail::addFrameForcesToBodies(model, data, forces, f.data());
}

const VectorX& rnea(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a,
                    const std::vector<FrameForce>& forces, ConstVecRef f) {
  const detail::PassTag pass_tag(data, Data::kPlacements | Data::kVelocities | Data::kRneaPass |
                                           (forces.empty() ? 0u : Data::kFrameForces), q);
  detail::checkState(__func__, model, q, v, a);
  detail::checkFrameForces(__func__, model, forces, f.size());
  rneaForwardPass<true>(model, data, q, v, a);
  detail::addFrameForcesToBodies(model, data, forces, f.data());
  for (int i = 1; i < model.nbodies; ++i) data.f[i] -= data.fext[i];
  rneaBackwardPass(model, data);
  return data.tau;
}

const VectorX& nonLinearEffects(const Model& model, Data& data, ConstVecRef q, ConstVecRef v) {
  data.tmp_nv.setZero();
  rnea(model, data, q, v, data.tmp_nv);
  data.nle = data.tau;
  return data.nle;
}

const VectorX& computeGravity(const Model& model, Data& data, ConstVecRef q) {
  data.tmp_nv.setZero();
  rnea(model, data, q, data.tmp_nv, data.tmp_nv);
  data.g = data.tau;
  return data.g;
}

}  // namespace idmpc
