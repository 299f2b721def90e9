// Rigid-body dynamics benchmarks: idmpc's rnea, aba, crba, Minv and kinematics on the paper's
// chains and on ANYmal, with MuJoCo's inverse dynamics and mass matrix on the same models in
// the same process as the reference. Each call works on its own pre-drawn random state.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/spatial/lie.hpp"

#ifdef IDMPC_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace {

using idmpc::VectorX;

const std::vector<std::string> kModels = {"chain:4", "chain:8", "chain:16", "chain:24",
                                          "chain:32", "anymal"};
constexpr int kStates = 256;

struct Inputs {
  idmpc::Model model;
  std::vector<VectorX> q, v, a, tau;
};

const Inputs& inputs(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Inputs>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<Inputs>(Inputs{idmpc::loadModel(name), {}, {}, {}, {}});
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&](int n) {
      VectorX x(n);
      for (int k = 0; k < n; ++k) x[k] = u(rng);
      return x;
    };
    for (int k = 0; k < kStates; ++k) {
      slot->q.push_back(idmpc::randomConfiguration(slot->model, rng));
      slot->v.push_back(vec(slot->model.nv));
      slot->a.push_back(vec(slot->model.nv));
      slot->tau.push_back(vec(slot->model.nv));
    }
  }
  return *slot;
}

void setCounters(benchmark::State& state, const idmpc::Model& model) {
  state.counters["nq"] = model.nq;
  state.counters["nv"] = model.nv;
}

template <typename F>
void runIdmpc(benchmark::State& state, const std::string& name, F&& call) {
  const Inputs& in = inputs(name);
  idmpc::Data data(in.model);
  int k = 0;
  for (auto _ : state) {
    call(in, data, k);
    k = (k + 1) % kStates;
  }
  setCounters(state, in.model);
}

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
// The same robot in MuJoCo: chains from an MJCF string, ANYmal from its MJCF file.
struct MjModel {
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

std::string chainXml(int n) {
  const double i_long = (1.0 + 0.01) / 12.0, i_axial = 0.02 / 12.0;
  std::ostringstream os;
  os.precision(17);
  os << "<mujoco><compiler angle='radian' inertiafromgeom='false'/>"
     << "<option gravity='0 0 -9.81'><flag contact='disable'/></option><worldbody>";
  for (int k = 1; k <= n; ++k) {
    os << "<body pos='0 0 " << (k == 1 ? 0.0 : 1.0) << "'><joint type='hinge' axis='0 1 0'/>"
       << "<inertial pos='0 0 0.5' mass='1' diaginertia='" << i_long << " " << i_long << " "
       << i_axial << "'/>";
  }
  for (int k = 1; k <= n; ++k) os << "</body>";
  os << "</worldbody></mujoco>";
  return os.str();
}

MjModel& mujocoModel(const std::string& name) {
  static std::map<std::string, MjModel> cache;
  MjModel& slot = cache[name];
  if (slot.m == nullptr) {
    char error[1000] = "";
    if (name == "anymal") {
      const std::string path = idmpc::modelDirectory() + "/anymal/anymal.xml";
      slot.m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    } else {
      const std::string path = "/tmp/idmpc_bench_" + std::to_string(::getpid()) + ".xml";
      FILE* f = std::fopen(path.c_str(), "w");
      const std::string xml = chainXml(std::stoi(name.substr(6)));
      std::fwrite(xml.data(), 1, xml.size(), f);
      std::fclose(f);
      slot.m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
      std::remove(path.c_str());
    }
    if (slot.m == nullptr) throw std::runtime_error(error);
    slot.m->opt.disableflags |= mjDSBL_CONTACT;
    slot.d = mj_makeData(slot.m);
  }
  return slot;
}

// Copies idmpc's random states into MuJoCo's layout (free joint quaternion w x y z first).
void setMujocoState(const Inputs& in, MjModel& mj, int k) {
  const VectorX& q = in.q[k];
  if (in.model.hasFreeFlyerRoot()) {
    for (int i = 0; i < 3; ++i) mj.d->qpos[i] = q[i];
    mj.d->qpos[3] = q[6];
    for (int i = 0; i < 3; ++i) mj.d->qpos[4 + i] = q[3 + i];
    for (int i = 7; i < in.model.nq; ++i) mj.d->qpos[i] = q[i];
  } else {
    for (int i = 0; i < in.model.nq; ++i) mj.d->qpos[i] = q[i];
  }
  for (int i = 0; i < in.model.nv; ++i) {
    mj.d->qvel[i] = in.v[k][i];
    mj.d->qacc[i] = in.a[k][i];
  }
}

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
