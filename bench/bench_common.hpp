#pragma once

// Helpers shared by the benchmark programs: the benchmarked models, a cache of pre-drawn random
// states per model, the idmpc benchmark loop, and (with MuJoCo) the same robots as MuJoCo
// models with idmpc's states copied into MuJoCo's layout.

#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"

#ifdef IDMPC_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace idmpc_bench {

using idmpc::VectorX;

inline const std::vector<std::string> kModels = {"chain:4",  "chain:8",  "chain:16",
                                                 "chain:24", "chain:32", "anymal"};
constexpr int kStates = 256;

struct Inputs {
  idmpc::Model model;
  std::vector<VectorX> q, v, a, tau;
};

/// The model and kStates random states (q, v, a, tau; seed 42), built once per name.
inline const Inputs& inputs(const std::string& name) {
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

inline void setCounters(benchmark::State& state, const idmpc::Model& model) {
  state.counters["nq"] = model.nq;
  state.counters["nv"] = model.nv;
}

/// Runs call(inputs, data, k) once per iteration, cycling k through the pre-drawn states.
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

#ifdef IDMPC_HAVE_MUJOCO
// The same robot in MuJoCo: chains from an MJCF string, ANYmal from its MJCF file.
struct MjModel {
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

inline std::string chainXml(int n) {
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

/// The MuJoCo model and data of a benchmark model (contacts disabled), built once per name.
inline MjModel& mujocoModel(const std::string& name) {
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

/// Copies idmpc's random states into MuJoCo's layout (free joint quaternion w x y z first).
inline void setMujocoState(const Inputs& in, MjModel& mj, int k) {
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
#endif

}  // namespace idmpc_bench
