// Rigid-body dynamics benchmarks: idmpc's rnea, aba, crba, Minv and kinematics on the paper's
// chains and on ANYmal, with MuJoCo's inverse dynamics and mass matrix on the same models in
// the same process as the reference. Each call works on its own pre-drawn random state.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_common.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"

namespace {

using idmpc_bench::Inputs;
using idmpc_bench::inputs;
using idmpc_bench::kModels;
using idmpc_bench::kStates;
using idmpc_bench::runIdmpc;
using idmpc_bench::setCounters;

void BM_rnea(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::rnea(in.model, d, in.q[k], in.v[k], in.a[k]).data());
  });
}
void BM_aba(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::aba(in.model, d, in.q[k], in.v[k], in.tau[k]).data());
  });
}
void BM_crba(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::crba(in.model, d, in.q[k]).data());
  });
}
void BM_minv(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    benchmark::DoNotOptimize(idmpc::computeMinverse(in.model, d, in.q[k]).data());
  });
}
void BM_fk_jacobians(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    idmpc::computeJointJacobians(in.model, d, in.q[k]);
    benchmark::DoNotOptimize(d.J.data());
  });
}
void BM_fk_acc(benchmark::State& state, const std::string& name) {
  runIdmpc(state, name, [](const Inputs& in, idmpc::Data& d, int k) {
    idmpc::forwardKinematics(in.model, d, in.q[k], in.v[k], in.a[k]);
    benchmark::DoNotOptimize(d.a.data());
  });
}

#ifdef IDMPC_HAVE_MUJOCO
using idmpc_bench::MjModel;
using idmpc_bench::mujocoModel;
using idmpc_bench::setMujocoState;

// Inverse dynamics from scratch: position and velocity stages then RNE (as idmpc's rnea).
void BM_mujoco_rne(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  MjModel& mj = mujocoModel(name);
  int k = 0;
  for (auto _ : state) {
    setMujocoState(in, mj, k);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_comVel(mj.m, mj.d);
    mj_rne(mj.m, mj.d, 1, mj.d->qfrc_inverse);
    benchmark::DoNotOptimize(mj.d->qfrc_inverse);
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}

// The dense mass matrix from scratch: position stage, composite inertias, mj_fullM.
void BM_mujoco_fullM(benchmark::State& state, const std::string& name) {
  const Inputs& in = inputs(name);
  MjModel& mj = mujocoModel(name);
  std::vector<mjtNum> M(in.model.nv * in.model.nv);
  int k = 0;
  for (auto _ : state) {
    setMujocoState(in, mj, k);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_crb(mj.m, mj.d);
    mj_fullM(mj.m, M.data(), mj.d->qM);
    benchmark::DoNotOptimize(M.data());
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}
#endif

int registerAll() {
  for (const std::string& name : kModels) {
    benchmark::RegisterBenchmark(("rnea/" + name).c_str(), BM_rnea, name);
    benchmark::RegisterBenchmark(("aba/" + name).c_str(), BM_aba, name);
    benchmark::RegisterBenchmark(("crba/" + name).c_str(), BM_crba, name);
    benchmark::RegisterBenchmark(("minv/" + name).c_str(), BM_minv, name);
    benchmark::RegisterBenchmark(("fk_jacobians/" + name).c_str(), BM_fk_jacobians, name);
    benchmark::RegisterBenchmark(("fk_acc/" + name).c_str(), BM_fk_acc, name);
#ifdef IDMPC_HAVE_MUJOCO
    benchmark::RegisterBenchmark(("mujoco_rne/" + name).c_str(), BM_mujoco_rne, name);
    benchmark::RegisterBenchmark(("mujoco_fullM/" + name).c_str(), BM_mujoco_fullM, name);
#endif
  }
  return 0;
}
const int kRegistered = registerAll();

}  // namespace

BENCHMARK_MAIN();
