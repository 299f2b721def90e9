#include "idmpc/rbd/rnea.hpp"

#include "checks.hpp"


#include "joint_kernels.hpp"

namespace idmpc {
namespace {

// Forward pass: placements, velocities, accelerations with gravity a_gf (the base is given the
// acceleration -g), and the body forces f_i = I_i a_i + v_i x* I_i v_i. With world == true it
// also fills oMi (needed to place world-aligned external forces).
template <bool kWorld>
void rneaForwardPass(const Model& model, Data& data, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  const Motion minus_gravity(-model.gravity, Vec3::Zero());
  for (int i = 1; i < model.nbodies; ++i) {
    const int p = model.parents[i];
    const JointModel& j = model.joints[i];
    const SE3& liMi = data.liMi[i] =
        kernels::bodyPlacement(j, model.joint_placements[i], q.data());
    if constexpr (kWorld) data.oMi[i] = p > 0 ? data.oMi[p] * liMi : liMi;
    const Motion vj = kernels::jointMotion(j, v.data());
    Motion& vi = data.v[i];
    Motion& ai = data.a_gf[i];
    if (p > 0) {
      vi = liMi.actInv(data.v[p]) + vj;
      ai = liMi.actInv(data.a_gf[p]) + kernels::jointMotion(j, a.data()) + vi.cross(vj);
    } else {
      vi = vj;
      ai = liMi.actInv(minus_gravity) + kernels::jointMotion(j, a.data());
    }
    const Inertia& Y = model.inertias[i];
    data.f[i] = Y * ai + crossDual(vi, Y * vi);
  }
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
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  rneaForwardPass<false>(model, data, q, v, a);
  rneaBackwardPass(model, data);
  return data.tau;
}

void frameForcesToBodies(const Model& model,
                         Data& data,
                         const std::vector<FrameForce>& forces,
                         ConstVecRef f) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "f", f.size(), totalDim(forces));
  for (int i = 0; i < model.nbodies; ++i) data.fext[i].setZero();
  int k = 0;
  for (const FrameForce& c : forces) {
    const Frame& fr = model.frames[c.frame];
    if (c.type == ContactType::Point) {
      // World-aligned force at the frame origin, moved into the body's axes and origin.
      const Vec3 fb = data.oMi[fr.body].R.transpose() * f.segment<3>(k);
      data.fext[fr.body] += Force(fb, fr.placement.p.cross(fb));
      k += 3;
    } else {
      data.fext[fr.body] += fr.placement.act(Force(f.segment<3>(k), f.segment<3>(k + 3)));
      k += 6;
    }
  }
}

const VectorX& rnea(const Model& model,
                    Data& data,
                    ConstVecRef q,
                    ConstVecRef v,
                    ConstVecRef a,
                    const std::vector<FrameForce>& forces,
                    ConstVecRef f) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  detail::checkSize(__func__, "q", q.size(), model.nq);
  detail::checkSize(__func__, "v", v.size(), model.nv);
  detail::checkSize(__func__, "a", a.size(), model.nv);
  rneaForwardPass<true>(model, data, q, v, a);
  frameForcesToBodies(model, data, forces, f);
  for (int i = 1; i < model.nbodies; ++i) data.f[i] -= data.fext[i];
  rneaBackwardPass(model, data);
  return data.tau;
}

const VectorX& nonLinearEffects(const Model& model, Data& data, ConstVecRef q, ConstVecRef v) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  data.tmp_nv.setZero();
  rnea(model, data, q, v, data.tmp_nv);
  data.nle = data.tau;
  return data.nle;
}

const VectorX& computeGravity(const Model& model, Data& data, ConstVecRef q) {
  const detail::PassTag pass_tag(data, Data::Pass::Other);
  data.tmp_nv.setZero();
  rnea(model, data, q, data.tmp_nv, data.tmp_nv);
  data.g = data.tau;
  return data.g;
}

}  // namespace idmpc
