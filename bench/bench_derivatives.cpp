// Derivative benchmarks: idmpc's analytical RNEA/ABA derivatives, their O(n) vector-Jacobian
// products, M^-1 w and the point-frame kinematics derivatives on the paper's chains and on
// ANYmal, against what a derivative costs in MuJoCo without analytical derivatives (finite
// differences of mj_inverse, and mjd_transitionFD) on the same models in the same process.
// Each call works on its own pre-drawn random state; nothing is allocated in a timed loop.

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"

namespace {

using idmpc::Matrix3X;
using idmpc::MatrixX;
using idmpc::Vec3;
using idmpc::VectorX;
using idmpc_bench::Inputs;
using idmpc_bench::inputs;
using idmpc_bench::kModels;
using idmpc_bench::kStates;
using idmpc_bench::runIdmpc;
using idmpc_bench::setCounters;

const std::vector<std::string> kFeet = {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};

// Baumgarte weights of a point-contact constraint cp p + cv pdot + ca pddot.
constexpr double kCp = 400.0, kCv = 20.0, kCa = 1.0;

// What the derivative benchmarks need on top of inputs(name): the contact frames (the four
// feet for ANYmal, "tip" for the chains), point forces at the feet, and random cotangents, all
// pre-drawn per state from their own generator (inputs(name)'s states are those of bench_rbd).
struct Extras {
  std::vector<int> frames;                // point frames of frame_point_*
  std::vector<idmpc::FrameForce> forces;  // point forces at the feet (ANYmal only)
  std::vector<VectorX> w;                 // nv cotangents
  std::vector<VectorX> f;                 // stacked forces (3 per foot)
  std::vector<std::vector<Vec3>> wp;      // a 3-D cotangent per frame
};

const Extras& extras(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Extras>> cache;
  auto& slot = cache[name];
  if (!slot) {
    const idmpc::Model& model = inputs(name).model;
    slot = std::make_unique<Extras>();
    if (name == "anymal") {
      for (const std::string& foot : kFeet) {
        slot->frames.push_back(model.frameIndex(foot));
        slot->forces.push_back(
            idmpc::FrameForce{model.frameIndex(foot), idmpc::ContactType::Point});
      }
    } else {
      slot->frames.push_back(model.frameIndex("tip"));
    }
    const int nf = idmpc::totalDim(slot->forces);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&](int n) {
      VectorX x(n);
      for (int k = 0; k < n; ++k) x[k] = u(rng);
      return x;
    };
    for (int k = 0; k < kStates; ++k) {
      slot->w.push_back(vec(model.nv));
      slot->f.push_back(100.0 * vec(nf));
      std::vector<Vec3> wp;
      for (std::size_t i = 0; i < slot->frames.size(); ++i) wp.push_back(Vec3(vec(3)));
      slot->wp.push_back(wp);
    }
  }
  return *slot;
}

// Reference: one plain RNEA call (the denominator of the ratios).
void BM_rnea(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::rnea(in.model, d, in.q[k], in.v[k], in.a[k]).data());
  });
}

// One plain ABA call (what the forward-dynamics rollout pays per stage anyway).
void BM_aba(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::aba(in.model, d, in.q[k], in.v[k], in.tau[k]).data());
  });
}

// Full nv x nv partials of inverse dynamics.
void BM_rnea_derivatives(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    idmpc::computeRneaDerivatives(in.model, d, in.q[k], in.v[k], in.a[k]);
    benchmark::DoNotOptimize(d.dtau_dq.data());
    benchmark::DoNotOptimize(d.dtau_dv.data());
    benchmark::DoNotOptimize(d.M.data());
  });
}
void BM_rnea_derivatives_feet(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  MatrixX dtau_df(inputs(name).model.nv, idmpc::totalDim(ex.forces));
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    idmpc::computeRneaDerivatives(in.model, d, in.q[k], in.v[k], in.a[k], ex.forces, ex.f[k],
                                  dtau_df);
    benchmark::DoNotOptimize(d.dtau_dq.data());
    benchmark::DoNotOptimize(d.dtau_dv.data());
    benchmark::DoNotOptimize(dtau_df.data());
  });
}

// Full nv x nv partials of forward dynamics.
void BM_aba_derivatives(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    idmpc::computeAbaDerivatives(in.model, d, in.q[k], in.v[k], in.tau[k]);
    benchmark::DoNotOptimize(d.ddq_dq.data());
    benchmark::DoNotOptimize(d.ddq_dv.data());
    benchmark::DoNotOptimize(d.Minv.data());
  });
}
void BM_aba_derivatives_feet(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  MatrixX ddq_df(inputs(name).model.nv, idmpc::totalDim(ex.forces));
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    idmpc::computeAbaDerivatives(in.model, d, in.q[k], in.v[k], in.tau[k], ex.forces, ex.f[k],
                                 ddq_df);
    benchmark::DoNotOptimize(d.ddq_dq.data());
    benchmark::DoNotOptimize(d.ddq_dv.data());
    benchmark::DoNotOptimize(ddq_df.data());
  });
}

// What a stage pays for the inverse-dynamics costate: rnea() and the O(n) vector-Jacobian
// products on its pass (rneaVjp).
void BM_rnea_two_step(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  const int nv = inputs(name).model.nv;
  VectorX wdq(nv), wdv(nv), wda(nv);
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::rnea(in.model, d, in.q[k], in.v[k], in.a[k]).data());
    idmpc::rneaVjp(in.model, d, in.v[k], in.a[k], ex.w[k], wdq, wdv, wda);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wda.data());
  });
}
// The inverse-dynamics OCP's stage kernel with feet: tau first, then the products, plus the
// world motions the contact terms read (rnea, worldMotionsFromLocal, rneaVjp).
void BM_rnea_two_step_feet(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  const int nv = inputs(name).model.nv;
  VectorX wdq(nv), wdv(nv), wda(nv), wdf(idmpc::totalDim(ex.forces));
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(
        idmpc::rnea(in.model, d, in.q[k], in.v[k], in.a[k], ex.forces, ex.f[k]).data());
    idmpc::worldMotionsFromLocal(in.model, d);
    idmpc::rneaVjp(in.model, d, in.v[k], in.a[k], ex.forces, ex.f[k], ex.w[k], wdq, wdv, wda,
                   wdf);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wda.data());
    benchmark::DoNotOptimize(wdf.data());
  });
}

// rneaVjp alone, on the rnea() pass of one fixed state done before the loop (w still cycles).
void BM_rnea_vjp_after_rnea(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  const Extras& ex = extras(name);
  idmpc::Data d(in.model);
  const int nv = in.model.nv;
  VectorX wdq(nv), wdv(nv), wda(nv);
  idmpc::rnea(in.model, d, in.q[0], in.v[0], in.a[0]);
  int k = 0;
  for (auto _ : state) {
    idmpc::rneaVjp(in.model, d, in.v[0], in.a[0], ex.w[k], wdq, wdv, wda);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wda.data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}

// Vector-Jacobian products of forward dynamics, as an FD stage pays them: aba(), then M^-1 w
// and the RNEA products at ddq on its factorisation (abaVjpAfterAba).
void BM_aba_then_vjp(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  const int nv = inputs(name).model.nv;
  VectorX wdq(nv), wdv(nv), wdtau(nv);
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::aba(in.model, d, in.q[k], in.v[k], in.tau[k]).data());
    idmpc::abaVjpAfterAba(in.model, d, ex.w[k], wdq, wdv, wdtau);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wdtau.data());
  });
}
void BM_aba_then_vjp_feet(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  const int nv = inputs(name).model.nv;
  VectorX wdq(nv), wdv(nv), wdtau(nv), wdf(idmpc::totalDim(ex.forces));
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(
        idmpc::aba(in.model, d, in.q[k], in.v[k], in.tau[k], ex.forces, ex.f[k]).data());
    idmpc::abaVjpAfterAba(in.model, d, ex.forces, ex.f[k], ex.w[k], wdq, wdv, wdtau, wdf);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wdtau.data());
    benchmark::DoNotOptimize(wdf.data());
  });
}

// The FD products given the forward dynamics: abaVjpAfterAba on the aba pass of one fixed
// state done before the loop (w still cycles), i.e. what a stage pays on top of its aba.
void BM_aba_vjp_after_aba(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  const Extras& ex = extras(name);
  idmpc::Data d(in.model);
  const int nv = in.model.nv;
  VectorX wdq(nv), wdv(nv), wdtau(nv);
  idmpc::aba(in.model, d, in.q[0], in.v[0], in.tau[0]);
  int k = 0;
  for (auto _ : state) {
    idmpc::abaVjpAfterAba(in.model, d, ex.w[k], wdq, wdv, wdtau);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wdtau.data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}
void BM_aba_vjp_after_aba_feet(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  const Extras& ex = extras(name);
  idmpc::Data d(in.model);
  const int nv = in.model.nv;
  VectorX wdq(nv), wdv(nv), wdtau(nv), wdf(idmpc::totalDim(ex.forces));
  idmpc::aba(in.model, d, in.q[0], in.v[0], in.tau[0], ex.forces, ex.f[0]);
  int k = 0;
  for (auto _ : state) {
    idmpc::abaVjpAfterAba(in.model, d, ex.forces, ex.f[0], ex.w[k], wdq, wdv, wdtau, wdf);
    benchmark::DoNotOptimize(wdq.data());
    benchmark::DoNotOptimize(wdv.data());
    benchmark::DoNotOptimize(wdtau.data());
    benchmark::DoNotOptimize(wdf.data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}

// M^-1 w on the factorisation of one fixed aba pass done before the loop (w cycles).
void BM_minv_times_after_aba(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  const Extras& ex = extras(name);
  idmpc::Data d(in.model);
  idmpc::aba(in.model, d, in.q[0], in.v[0], in.tau[0]);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(idmpc::minvTimesAfterAba(in.model, d, ex.w[k]).data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}

void BM_minv_times(benchmark::State& state, const std::string& name) {
  const Extras& ex = extras(name);
  runIdmpc(state, name, [&](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::minvTimes(in.model, d, in.q[k], ex.w[k]).data());
  });
}

// Baumgarte-combined contact VJPs of all point frames, on one world pass done before the loop.
void BM_frame_point_vjp(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  const Extras& ex = extras(name);
  idmpc::Data d(in.model);
  const int nv = in.model.nv;
  VectorX out_dq = VectorX::Zero(nv), out_dv = VectorX::Zero(nv), out_da = VectorX::Zero(nv);
  idmpc::computeKinematicsWorld(in.model, d, in.q[0], in.v[0], in.a[0]);
  int k = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < ex.frames.size(); ++i) {
      idmpc::framePointVjp(in.model, d, ex.frames[i], ex.wp[k][i], kCp, kCv, kCa, out_dq, out_dv,
                           out_da);
    }
    benchmark::DoNotOptimize(out_dq.data());
    benchmark::DoNotOptimize(out_dv.data());
    benchmark::DoNotOptimize(out_da.data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
  state.counters["frames"] = static_cast<double>(ex.frames.size());
}

// Full 3 x nv partials of all point frames, on one world pass done before the loop.
void BM_frame_point_derivatives(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  const Extras& ex = extras(name);
  idmpc::Data d(in.model);
  const int nv = in.model.nv;
  const std::size_t nf = ex.frames.size();
  std::vector<Matrix3X> dp_dq(nf, Matrix3X(3, nv)), dpdot_dq(nf, Matrix3X(3, nv)),
      dpddot_dq(nf, Matrix3X(3, nv)), dpddot_dv(nf, Matrix3X(3, nv));
  idmpc::computeKinematicsWorld(in.model, d, in.q[0], in.v[0], in.a[0]);
  for (auto _ : state) {
    for (std::size_t i = 0; i < nf; ++i) {
      idmpc::framePointDerivatives(in.model, d, ex.frames[i], dp_dq[i], dpdot_dq[i],
                                   dpddot_dq[i], dpddot_dv[i]);
      benchmark::DoNotOptimize(dp_dq[i].data());
      benchmark::DoNotOptimize(dpdot_dq[i].data());
      benchmark::DoNotOptimize(dpddot_dq[i].data());
      benchmark::DoNotOptimize(dpddot_dv[i].data());
    }
  }
  setCounters(state, in.model);
  state.counters["frames"] = static_cast<double>(nf);
}

#ifdef IDMPC_HAVE_MUJOCO
using idmpc_bench::MjModel;
using idmpc_bench::mujocoModel;
using idmpc_bench::setMujocoState;

// Forward differences of mj_inverse in qpos (tangent: mj_integratePos for a free joint),
// qvel and qacc: 3 nv + 1 mj_inverse calls, the three nv x nv partials of inverse dynamics.
void BM_mujoco_fd_inverse(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  MjModel& mj = mujocoModel(name);
  const mjModel* m = mj.m;
  mjData* d = mj.d;
  const int nv = m->nv, nq = m->nq;
  const bool free_root = in.model.hasFreeFlyerRoot();
  const mjtNum eps = 1e-6;
  std::vector<mjtNum> qpos0(nq), tau0(nv), dq(nv, 0.0);
  std::vector<mjtNum> D(3 * static_cast<std::size_t>(nv) * nv);  // dq | dv | da, column-major
  int k = 0;
  for (auto _ : state) {
    setMujocoState(in, mj, k);
    mj_inverse(m, d);
    mju_copy(tau0.data(), d->qfrc_inverse, nv);
    mju_copy(qpos0.data(), d->qpos, nq);
    mjtNum* col = D.data();
    auto difference = [&] {
      for (int j = 0; j < nv; ++j) col[j] = (d->qfrc_inverse[j] - tau0[j]) / eps;
      col += nv;
    };
    for (int i = 0; i < nv; ++i) {
      if (free_root) {
        dq[i] = eps;
        mj_integratePos(m, d->qpos, dq.data(), 1.0);
        dq[i] = 0.0;
      } else {
        d->qpos[i] += eps;
      }
      mj_inverse(m, d);
      difference();
      mju_copy(d->qpos, qpos0.data(), nq);
    }
    for (int i = 0; i < nv; ++i) {
      const mjtNum v0 = d->qvel[i];
      d->qvel[i] = v0 + eps;
      mj_inverse(m, d);
      difference();
      d->qvel[i] = v0;
    }
    for (int i = 0; i < nv; ++i) {
      const mjtNum a0 = d->qacc[i];
      d->qacc[i] = a0 + eps;
      mj_inverse(m, d);
      difference();
      d->qacc[i] = a0;
    }
    benchmark::DoNotOptimize(D.data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}

#if mjVERSION_HEADER >= 222
// MuJoCo's finite-differenced transition Jacobians (forward differences, eps 1e-6):
// A = d x_next / d x (2nv x 2nv), B = d x_next / d ctrl (2nv x nu; none for the chains).
void BM_mujoco_transition_fd(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  MjModel& mj = mujocoModel(name);
  const int n = 2 * mj.m->nv + mj.m->na, nu = mj.m->nu;
  std::vector<mjtNum> A(static_cast<std::size_t>(n) * n), B(static_cast<std::size_t>(n) * nu);
  mjtNum* Bp = nu > 0 ? B.data() : nullptr;
  int k = 0;
  for (auto _ : state) {
    setMujocoState(in, mj, k);
    mjd_transitionFD(mj.m, mj.d, 1e-6, 0, A.data(), Bp, nullptr, nullptr);
    benchmark::DoNotOptimize(A.data());
    benchmark::DoNotOptimize(Bp);
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
  state.counters["nu"] = nu;
}
#endif
#endif

int registerAll() {
  for (const std::string& name : kModels) {
    const bool feet = name == "anymal";
    auto reg = [&](const std::string& bench, void (*fn)(benchmark::State&, const std::string&)) {
      benchmark::RegisterBenchmark((bench + "/" + name).c_str(), fn, name);
    };
    reg("rnea", BM_rnea);
    reg("aba", BM_aba);
    reg("rnea_derivatives", BM_rnea_derivatives);
    if (feet) reg("rnea_derivatives_feet", BM_rnea_derivatives_feet);
    reg("aba_derivatives", BM_aba_derivatives);
    if (feet) reg("aba_derivatives_feet", BM_aba_derivatives_feet);
    reg("rnea_two_step", BM_rnea_two_step);
    if (feet) reg("rnea_two_step_feet", BM_rnea_two_step_feet);
    reg("rnea_vjp_after_rnea", BM_rnea_vjp_after_rnea);
    reg("aba_then_vjp", BM_aba_then_vjp);
    if (feet) reg("aba_then_vjp_feet", BM_aba_then_vjp_feet);
    reg("aba_vjp_after_aba", BM_aba_vjp_after_aba);
    if (feet) reg("aba_vjp_after_aba_feet", BM_aba_vjp_after_aba_feet);
    reg("minv_times", BM_minv_times);
    reg("minv_times_after_aba", BM_minv_times_after_aba);
    reg("frame_point_vjp", BM_frame_point_vjp);
    reg("frame_point_derivatives", BM_frame_point_derivatives);
#ifdef IDMPC_HAVE_MUJOCO
    reg("mujoco_fd_inverse", BM_mujoco_fd_inverse);
#if mjVERSION_HEADER >= 222
    reg("mujoco_transition_fd", BM_mujoco_transition_fd);
#endif
#endif
  }
  return 0;
}
const int kRegistered = registerAll();

}  // namespace

BENCHMARK_MAIN();
