#include "idmpc/ocp/inverse_dynamics_ocp.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "idmpc/error.hpp"
#include "idmpc/ocp/horizon.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "idmpc/spatial/lie.hpp"

namespace idmpc {

InverseDynamicsOcp::InverseDynamicsOcp(const Model& model,
                                       CostSum stage_cost,
                                       CostSum terminal_cost,
                                       InverseDynamicsOcpSettings settings,
                                       EqualityConstraints constraints)
    : model_(model),
      stage_cost_(std::move(stage_cost)),
      terminal_cost_(std::move(terminal_cost)),
      settings_(std::move(settings)),
      constraints_(std::move(constraints)),
      N_(settings_.N) {
  if (N_ < 1) fail("InverseDynamicsOcp: the number of stages N must be at least 1, got ", N_);
  if (!(settings_.terminal_ramp >= 0.0) || !std::isfinite(settings_.terminal_ramp)) {
    fail("InverseDynamicsOcp: terminal_ramp must be finite and >= 0 (0: off), got ", settings_.terminal_ramp);
  }
  const Baumgarte& b = settings_.baumgarte;
  if (!(b.k_v >= 0.0) || !(b.k_q >= 0.0) || !std::isfinite(b.k_v) || !std::isfinite(b.k_q)) {
    fail("InverseDynamicsOcp: Baumgarte gains must be finite and non-negative (k_v = ", b.k_v,
         ", k_q = ", b.k_q, ")");
  }
  // Every declared contact active at every stage until the user changes the schedule.
  schedule_ = ContactSchedule(model, settings_.contacts, N_);
  forces_ = schedule_.frameForces();
  bool surface_contact = false;
  for (const FrameForce& c : forces_) {
    contact_frames_.push_back(c.frame);
    if (c.type == ContactType::Surface) surface_contact = true;
  }
  nc_ = schedule_.dim();
  // The vector-Jacobian path runs RNEA and its products in local frames (rnea, rneaVjp); the
  // contact terms then read the world motions of that pass, unless a surface contact needs the
  // per-dof columns of a world pass.
  local_vjp_ = settings_.derivatives == DerivativeMode::VectorJacobian && !surface_contact;
  for (const auto& c : constraints_) {
    if (!c) fail("InverseDynamicsOcp: a user constraint is null");
    m_ += c->dim();
  }
  layout_.na = model.nv;
  layout_.nf = nc_;
  layout_.neta = nc_;
  layout_.nnu = model.npassive();
  layout_.nmu = m_;
  layout_.a = 0;
  layout_.f = layout_.a + layout_.na;
  layout_.eta = layout_.f + layout_.nf;
  layout_.nu = layout_.eta + layout_.neta;
  layout_.mu = layout_.nu + layout_.nnu;
  layout_.size = layout_.mu + layout_.nmu;

  stage_cost_.check(model, model.nv, nc_, false);
  terminal_cost_.check(model, model.nv, nc_, true);

  const int nv = model.nv;
  traj_ = StateTrajectory(model, N_);
  costates_ = CostateRecursion(nv);
  a_.assign(N_, VectorX::Zero(nv));
  f_.assign(N_, VectorX::Zero(nc_));
  u_.assign(N_, VectorX::Zero(nv));
  Psi_.assign(N_, VectorX::Zero(nc_));
  psi_.assign(N_, VectorX::Zero(nc_));
  C_.assign(N_, VectorX::Zero(m_));
  g_.assign(N_, KnotGradient(nv, nv, nc_));
  terminal_g_ = KnotGradient(nv, nv, nc_);
  tmp_nv_ = VectorX::Zero(nv);
  applied_ = VectorX::Zero(nv);

  int threads = settings_.threads;
  if (threads <= 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, N_);
  ws_.push_back(std::make_unique<Workspace>(model, nc_));
  ws_[0]->cost = stage_cost_;
  for (int k = 1; k < threads; ++k) {
    auto w = std::make_unique<Workspace>(model, nc_);
    if (!stage_cost_.cloneInto(w->cost)) break;  // a term that cannot be cloned: fewer threads
    ws_.push_back(std::move(w));
  }
  if (ws_.size() > 1) pool_ = std::make_unique<ParallelFor>(static_cast<int>(ws_.size()));
  disturbance_ = VectorX::Zero(nv);
  torque_ = VectorX::Zero(nv);
}

InverseDynamicsOcp::Workspace::Workspace(const Model& model, int nc)
    : data(model),
      beta(VectorX::Zero(model.nv)),
      tmp_f(VectorX::Zero(nc)),
      dtau_df(MatrixX::Zero(model.nv, nc)),
      d3a(Matrix3X::Zero(3, model.nv)),
      d3b(Matrix3X::Zero(3, model.nv)),
      d3c(Matrix3X::Zero(3, model.nv)),
      d3d(Matrix3X::Zero(3, model.nv)),
      d6a(Matrix6X::Zero(6, model.nv)),
      d6b(Matrix6X::Zero(6, model.nv)),
      d6c(Matrix6X::Zero(6, model.nv)),
      d6d(Matrix6X::Zero(6, model.nv)),
      Jl(Matrix6X::Zero(6, model.nv)) {}

void InverseDynamicsOcp::checkSizes(const VectorX& x, const VectorX& U, const char* function) const {
  if (x.size() != dimX() || U.size() != dimU()) {
    fail("InverseDynamicsOcp::", function, ": x has ", x.size(), " entries (nq + nv = ", dimX(), "), U has ",
         U.size(), " (dimU = ", dimU(), ")");
  }
}

void InverseDynamicsOcp::checkInputs(const VectorX& x, const VectorX& U) const {
  checkVector(x, dimX(), "InverseDynamicsOcp: state x = [q; v]");
  checkVector(U, dimU(), "InverseDynamicsOcp: decision vector U");
}

// The rollout (31)-(32) with a_i from U; f_i from U with the inactive contacts' slots zeroed.
void InverseDynamicsOcp::rollout(const VectorX& x, double dtau, const VectorX& U) {
  const StageLayout& L = layout_;
  auto acceleration = [&](int i, const VectorX&, const VectorX&) -> const VectorX& {
    const int off = i * L.size;
    a_[i] = U.segment(off + L.a, L.na);
    f_[i] = U.segment(off + L.f, L.nf);
    // An inactive contact applies no force: its slot of f is zero for RNEA and the costs.
    for (int c = 0; c < schedule_.numContacts(); ++c) {
      if (!schedule_.active(i, c)) {
        f_[i].segment(schedule_.offset(c), contactDim(forces_[c].type)).setZero();
      }
    }
    return a_[i];
  };
  idmpc::rollout(model_, x, dtau, acceleration, traj_, tmp_nv_);
}

// Baumgarte's stabilised contact constraint (20) with (12): Psi_i and psi_i from the world
// quantities in data_ (the world pass, or the local pass with worldMotionsFromLocal), and
// (with U) eta_i^T dPsi/dx into g_[i]. An inactive contact's slots are zero here; its rows of
// F are eta_c itself (see residual()).
void InverseDynamicsOcp::contactTerms(int i, const VectorX& U, Workspace& w) {
  Data& data_ = w.data;
  const double kv = settings_.baumgarte.k_v, kq = settings_.baumgarte.k_q;
  const int off = i * layout_.size + layout_.eta;
  KnotGradient& g = g_[i];
  int k = 0;
  for (size_t c = 0; c < forces_.size(); ++c) {
    const int ci = static_cast<int>(c);
    const int frame = contact_frames_[c];
    if (!schedule_.active(i, ci)) {
      const int d = contactDim(forces_[c].type);
      psi_[i].segment(k, d).setZero();
      Psi_[i].segment(k, d).setZero();
      k += d;
      continue;
    }
    if (forces_[c].type == ContactType::Point) {
      const Vec3 psi = framePointPosition(model_, data_, frame) - schedule_.pointReference(i, ci);
      psi_[i].segment<3>(k) = psi;
      Psi_[i].segment<3>(k) = framePointAcceleration(model_, data_, frame) +
                              kv * framePointVelocity(model_, data_, frame) + kq * psi;
      const Vec3 eta = U.segment<3>(off + k);
      if (settings_.derivatives == DerivativeMode::VectorJacobian) {
        framePointVjp(model_, data_, frame, eta, kq, kv, 1.0, g.q, g.v, g.a);
      } else {
        framePointDerivatives(model_, data_, frame, w.d3a, w.d3b, w.d3c, w.d3d);
        // Psi_q = k_q dp + k_v dpdot + dpddot, Psi_v = k_v dp + dpddot_v, Psi_a = dp.
        w.d3c += kq * w.d3a + kv * w.d3b;
        w.d3d += kv * w.d3a;
        g.q.noalias() += w.d3c.transpose() * eta;
        g.v.noalias() += w.d3d.transpose() * eta;
        g.a.noalias() += w.d3a.transpose() * eta;
      }
      k += 3;
    } else {
      const Frame& fr = model_.frames[frame];
      const SE3 oMf = data_.oMi[fr.body] * fr.placement;
      const Motion psi = log6(schedule_.surfaceReference(i, ci).actInv(oMf));
      const Vec6 psi6 = psi.toVector();
      psi_[i].segment<6>(k) = psi6;
      Psi_[i].segment<6>(k) = frameSurfaceAcceleration(model_, data_, frame).toVector() +
                              kv * frameSurfaceVelocity(model_, data_, frame).toVector() +
                              kq * psi6;
      const Vec6 eta = U.segment<6>(off + k);
      const Mat6 Jlog = Jlog6(psi);
      if (settings_.derivatives == DerivativeMode::VectorJacobian) {
        frameSurfaceVjp(model_, data_, frame, eta, 0.0, kv, 1.0, g.q, g.v, g.a);
        const Vec6 eta_pos = kq * (Jlog.transpose() * eta);
        frameSurfaceVjp(model_, data_, frame, eta_pos, 1.0, 0.0, 0.0, g.q, g.v, g.a);
      } else {
        frameSurfaceDerivatives(model_, data_, frame, w.d6a, w.d6b, w.d6c, w.d6d);
        // d psi / dq = Jlog6(psi) J_local, and w.d6b is J_local.
        w.Jl.noalias() = Jlog * w.d6b;
        w.d6c += kq * w.Jl + kv * w.d6a;
        w.d6d += kv * w.d6b;
        g.q.noalias() += w.d6c.transpose() * eta;
        g.v.noalias() += w.d6d.transpose() * eta;
        g.a.noalias() += w.d6b.transpose() * eta;
      }
      k += 6;
    }
  }
}

void InverseDynamicsOcp::evaluateStage(int i, double ti, const VectorX& U, Workspace& w) {
  Data& data_ = w.data;
  const StageLayout& L = layout_;
  const int off = i * L.size;
  KnotGradient& g = g_[i];
  g.setZero();
  // u_i = ID(q_i, v_i, a_i, f_i), keeping the pass the products below need.
  if (settings_.derivatives == DerivativeMode::VectorJacobian) {
    if (nc_ > 0) {
      u_[i] = rnea(model_, data_, traj_.q[i], traj_.v[i], a_[i], forces_, f_[i]);
    } else {
      u_[i] = rnea(model_, data_, traj_.q[i], traj_.v[i], a_[i]);
    }
  } else {
    if (nc_ > 0) {
      computeRneaDerivatives(model_, data_, traj_.q[i], traj_.v[i], a_[i], forces_, f_[i], w.dtau_df);
    } else {
      computeRneaDerivatives(model_, data_, traj_.q[i], traj_.v[i], a_[i]);
    }
    u_[i] = data_.tau;
  }
  if (has_disturbance_) u_[i] -= disturbance_;  // u = ID - d: see setDisturbance
  const KnotPoint x{ti, traj_.q[i], traj_.v[i], a_[i], u_[i], f_[i]};
  w.cost.addGradient(x, g);
  int k = 0;
  for (const auto& c : constraints_) {
    const int d = c->dim();
    c->value(x, C_[i].segment(k, d));
    c->addVjp(x, U.segment(off + L.mu + k, d), g);
    k += d;
  }
  // beta_i = L_u + Sbar nu_i + C_u^T mu_i (29); g.u holds L_u + C_u^T mu_i.
  VectorX& beta = w.beta;
  beta = g.u;
  for (int p = 0; p < L.nnu; ++p) beta[model_.passive_dofs[p]] += U[off + L.nu + p];
  // ID_x^T beta.
  if (settings_.derivatives == DerivativeMode::VectorJacobian) {
    if (nc_ > 0) {
      rneaVjp(model_, data_, traj_.v[i], a_[i], forces_, f_[i], beta, data_.vjp_dq, data_.vjp_dv,
              data_.vjp_da, w.tmp_f);
    } else {
      rneaVjp(model_, data_, traj_.v[i], a_[i], beta, data_.vjp_dq, data_.vjp_dv, data_.vjp_da);
    }
    if (nc_ > 0) g.f += w.tmp_f;
    g.q += data_.vjp_dq;
    g.v += data_.vjp_dv;
    g.a += data_.vjp_da;
  } else {
    g.q.noalias() += data_.dtau_dq.transpose() * beta;
    g.v.noalias() += data_.dtau_dv.transpose() * beta;
    g.a.noalias() += data_.M.transpose() * beta;
    if (nc_ > 0) g.f.noalias() += w.dtau_df.transpose() * beta;
  }
  if (nc_ > 0) {
    // The world motions of the local pass for the contact terms, or the world pass when a
    // surface contact needs its per-dof columns.
    if (local_vjp_) {
      worldMotionsFromLocal(model_, data_);
    } else if (settings_.derivatives == DerivativeMode::VectorJacobian) {
      computeKinematicsWorld(model_, data_, traj_.q[i], traj_.v[i], a_[i]);
    }
    contactTerms(i, U, w);
  }
  // The costate recursion's products over the interval (q_i, q_{i+1}), here where the stages
  // run in parallel rather than in the sequential recursion.
  computeIntervalMaps(model_, i, traj_);
}

void InverseDynamicsOcp::residual(double t, const VectorX& x, double horizon, const VectorX& U,
                                  VectorX& F) {
  checkSizes(x, U, "residual");
  const StageLayout& L = layout_;
  const double dtau = horizon / N_;
  rollout(x, dtau, U);
  if (pool_) {
    pool_->run(N_, [&](int i, int thread) { evaluateStage(i, t + i * dtau, U, *ws_[thread]); });
  } else {
    for (int i = 0; i < N_; ++i) evaluateStage(i, t + i * dtau, U, *ws_[0]);
  }

  // Terminal conditions of the costate recursion.
  terminal_g_.setZero();
  const KnotPoint xN{t + horizon, traj_.q[N_], traj_.v[N_], empty_, empty_, empty_};
  terminal_cost_.addGradient(xN, terminal_g_);
  const double w_phi = terminalWeight(horizon, settings_.terminal_ramp);
  if (w_phi != 1.0) {
    terminal_g_.q *= w_phi;
    terminal_g_.v *= w_phi;
  }
  costates_.terminal(model_, traj_, terminal_g_.q, terminal_g_.v);

  F.resize(dimU());
  for (int i = N_ - 1; i >= 0; --i) {
    // The rows of stage i (28), (30), (20), (21), (22) read gamma_{i+1}.
    const int off = i * L.size;
    const KnotGradient& g = g_[i];
    F.segment(off + L.a, L.na) = g.a + costates_.gamma();
    F.segment(off + L.f, L.nf) = g.f;
    F.segment(off + L.eta, L.neta) = Psi_[i];
    // An inactive contact's rows pin its force and multiplier to zero: f_c = 0, eta_c = 0.
    for (int c = 0; c < schedule_.numContacts(); ++c) {
      if (schedule_.active(i, c)) continue;
      const int o = schedule_.offset(c), d = contactDim(forces_[c].type);
      F.segment(off + L.f + o, d) = U.segment(off + L.f + o, d);
      F.segment(off + L.eta + o, d) = U.segment(off + L.eta + o, d);
    }
    for (int p = 0; p < L.nnu; ++p) F[off + L.nu + p] = u_[i][model_.passive_dofs[p]];
    F.segment(off + L.mu, L.nmu) = C_[i];
    if (i == 0) break;
    // g.q, g.v hold L_x + ID_x^T beta_i + Psi_x^T eta_i + C_x^T mu_i.
    costates_.step(model_, traj_, i, dtau, g.q, g.v);
  }
}

double InverseDynamicsOcp::augmentedCost(double t, const VectorX& x, double horizon,
                                         const VectorX& U) {
  checkSizes(x, U, "augmentedCost");
  Workspace& w = *ws_[0];
  Data& data_ = w.data;
  const StageLayout& L = layout_;
  const double dtau = horizon / N_;
  rollout(x, dtau, U);
  double J = 0.0;
  for (int i = 0; i < N_; ++i) {
    const int off = i * L.size;
    const double ti = t + i * dtau;
    if (nc_ > 0) {
      u_[i] = computeRneaWorld(model_, data_, traj_.q[i], traj_.v[i], a_[i], forces_, f_[i]);
    } else {
      u_[i] = computeRneaWorld(model_, data_, traj_.q[i], traj_.v[i], a_[i]);
    }
    if (has_disturbance_) u_[i] -= disturbance_;
    const KnotPoint xi{ti, traj_.q[i], traj_.v[i], a_[i], u_[i], f_[i]};
    double Ji = stage_cost_.value(xi);
    if (nc_ > 0) {
      // Psi_i from the same world pass (the VJP part of contactTerms is not needed here).
      g_[i].setZero();
      contactTerms(i, U, w);
      Ji += U.segment(off + L.eta, L.neta).dot(Psi_[i]);  // zero on inactive slots
      // The inactive slots' rows f_c and eta_c are the gradient of this term.
      for (int c = 0; c < schedule_.numContacts(); ++c) {
        if (schedule_.active(i, c)) continue;
        const int o = schedule_.offset(c), d = contactDim(forces_[c].type);
        Ji += 0.5 * (U.segment(off + L.f + o, d).squaredNorm() +
                     U.segment(off + L.eta + o, d).squaredNorm());
      }
    }
    for (int p = 0; p < L.nnu; ++p) Ji += U[off + L.nu + p] * u_[i][model_.passive_dofs[p]];
    int k = 0;
    for (const auto& c : constraints_) {
      const int d = c->dim();
      c->value(xi, C_[i].segment(k, d));
      Ji += U.segment(off + L.mu + k, d).dot(C_[i].segment(k, d));
      k += d;
    }
    J += Ji * dtau;
  }
  const KnotPoint xN{t + horizon, traj_.q[N_], traj_.v[N_], empty_, empty_, empty_};
  return J + terminalWeight(horizon, settings_.terminal_ramp) * terminal_cost_.value(xN);
}

void InverseDynamicsOcp::predictState(const VectorX& x, const VectorX& U, double h,
                                      VectorX& x_next) {
  checkSizes(x, U, "predictState");
  const int nq = model_.nq, nv = model_.nv;
  x_next.resize(nq + nv);
  tmp_nv_ = h * x.tail(nv);
  integrate(model_, x.head(nq), tmp_nv_, x_next.head(nq));
  x_next.tail(nv) = x.tail(nv) + h * U.segment(layout_.a, nv);
}

const VectorX& InverseDynamicsOcp::torque(const Eigen::Ref<const VectorX>& q,
                                          const Eigen::Ref<const VectorX>& v, const VectorX& U) {
  if (q.size() != model_.nq || v.size() != model_.nv || U.size() != dimU()) {
    fail("InverseDynamicsOcp::torque: q, v, U have ", q.size(), ", ", v.size(), ", ", U.size(),
         " entries (expected ", model_.nq, ", ", model_.nv, ", ", dimU(), ")");
  }
  Data& data_ = ws_[0]->data;
  a_[0] = U.segment(layout_.a, layout_.na);
  f_[0] = U.segment(layout_.f, layout_.nf);
  torque_ = nc_ > 0 ? rnea(model_, data_, q, v, a_[0], forces_, f_[0]) : rnea(model_, data_, q, v, a_[0]);
  if (has_disturbance_) torque_ -= disturbance_;
  return torque_;
}

void InverseDynamicsOcp::setDisturbance(const VectorX& d) {
  if (d.size() != model_.nv || !d.allFinite()) {
    fail("InverseDynamicsOcp::setDisturbance: need ", model_.nv, " finite entries, got ", d.size());
  }
  disturbance_ = d;
  has_disturbance_ = !d.isZero(0.0);
}

const VectorX& InverseDynamicsOcp::appliedTorque(const VectorX& x, const VectorX& U) {
  checkSizes(x, U, "appliedTorque");
  applied_ = torque(x.head(model_.nq), x.tail(model_.nv), U);
  for (int k : model_.passive_dofs) applied_[k] = 0.0;
  return applied_;
}

ResidualNorms InverseDynamicsOcp::residualNorms(const VectorX& F) const {
  ResidualNorms n;
  double total = 0.0, baum = 0.0, passive = 0.0;
  for (int i = 0; i < N_; ++i) {
    const int off = i * layout_.size;
    baum += F.segment(off + layout_.eta, layout_.neta).squaredNorm();
    passive += F.segment(off + layout_.nu, layout_.nnu).squaredNorm();
  }
  total = F.squaredNorm();
  n.total = std::sqrt(total);
  n.baumgarte = std::sqrt(baum);
  n.without_baumgarte = std::sqrt(std::max(0.0, total - baum));
  n.passive = std::sqrt(passive);
  return n;
}

double InverseDynamicsOcp::maxContactError() const {
  double e = 0.0;
  for (int i = 0; i < N_; ++i) e = std::max(e, psi_[i].norm());
  return e;
}

}  // namespace idmpc
