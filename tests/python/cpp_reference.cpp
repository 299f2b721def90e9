// The C++ results the Python tests compare the bindings with (tests/python/test_cpp_equal.py):
// for a few models and seeded states, the dynamics, their derivatives and the frame
// kinematics, and the residual F of the chain experiments' problem, as JSON on stdout.

#include <cmath>
#include <iostream>
#include <random>

#include <nlohmann/json.hpp>

#include "idmpc/experiments/chain_problem.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"

using namespace idmpc;
using nlohmann::json;

namespace {

json vector(const Eigen::Ref<const VectorX>& x) { return std::vector<double>(x.data(), x.data() + x.size()); }

json matrix(const Eigen::Ref<const MatrixX>& X) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < X.rows(); ++i) rows.push_back(vector(X.row(i).transpose()));
  return rows;
}

/// A deterministic vector the Python side reads from the JSON (not recomputed there).
VectorX wave(int n, double rate, double phase) {
  VectorX x(n);
  for (int k = 0; k < n; ++k) x[k] = std::sin(rate * k + phase);
  return x;
}

json dynamicsCase(const Model& model, unsigned seed) {
  Data data(model);
  std::mt19937 rng(seed);
  const VectorX q = randomConfiguration(model, rng);
  const VectorX v = wave(model.nv, 0.7, seed), a = wave(model.nv, 0.3, -1.0 * seed), tau = 10.0 * wave(model.nv, 0.9, 0.5);
  json c;
  c["seed"] = seed;
  c["q"] = vector(q);
  c["v"] = vector(v);
  c["a"] = vector(a);
  c["tau"] = vector(tau);
  c["rnea"] = vector(rnea(model, data, q, v, a));
  c["aba"] = vector(aba(model, data, q, v, tau));
  c["crba"] = matrix(crba(model, data, q));
  c["minv"] = matrix(computeMinverse(model, data, q));
  c["nle"] = vector(nonLinearEffects(model, data, q, v));
  c["gravity"] = vector(computeGravity(model, data, q));
  computeRneaDerivatives(model, data, q, v, a);
  c["dtau_dq"] = matrix(data.dtau_dq);
  c["dtau_dv"] = matrix(data.dtau_dv);
  computeAbaDerivatives(model, data, q, v, tau);
  c["ddq_dq"] = matrix(data.ddq_dq);
  c["ddq_dv"] = matrix(data.ddq_dv);
  c["integrate"] = vector(integrate(model, q, v));
  c["difference"] = vector(difference(model, q, integrate(model, q, a)));
  // Point forces at every frame whose name ends in FOOT (ANYmal's feet), or at the last frame.
  std::vector<FrameForce> forces;
  for (size_t k = 0; k < model.frames.size(); ++k) {
    const std::string& name = model.frames[k].name;
    if (name.size() >= 4 && name.compare(name.size() - 4, 4, "FOOT") == 0) forces.push_back({static_cast<int>(k), ContactType::Point});
  }
  if (forces.empty()) forces.push_back({static_cast<int>(model.frames.size()) - 1, ContactType::Point});
  const VectorX f = 20.0 * wave(totalDim(forces), 1.3, 0.2);
  json frames = json::array();
  for (const FrameForce& c : forces) frames.push_back(c.frame);
  c["force_frames"] = frames;
  c["f"] = vector(f);
  c["rnea_forces"] = vector(rnea(model, data, q, v, a, forces, f));
  MatrixX dtau_df(model.nv, f.size());
  computeRneaDerivatives(model, data, q, v, a, forces, f, dtau_df);
  c["dtau_df"] = matrix(dtau_df);
  // Frame kinematics at the last force frame.
  const int frame = forces.back().frame;
  forwardKinematics(model, data, q, v, a);
  const SE3 M = framePlacement(model, data, frame);
  c["frame"] = frame;
  c["frame_rotation"] = matrix(M.R);
  c["frame_translation"] = vector(M.p);
  c["frame_velocity_local"] = vector(frameVelocity(model, data, frame, ReferenceFrame::Local).toVector());
  Matrix6X J(6, model.nv);
  computeFrameJacobian(model, data, q, frame, ReferenceFrame::LocalWorldAligned, J);
  c["frame_jacobian_lwa"] = matrix(J);
  return c;
}

}  // namespace

int main() try {
  json out;
  for (const char* spec : {"anymal", "arm", "chain:6:2", "odd"}) {
    const Model model = loadModel(spec);
    json cases = json::array();
    for (unsigned seed : {1u, 7u}) cases.push_back(dynamicsCase(model, seed));
    out["models"][spec] = cases;
  }
  // The chain experiments' problem (C++ builder) at a point off the solution.
  const Model arm = loadModel("arm");
  experiments::ChainProblemSettings settings;
  const auto ocp = experiments::makeChainProblem(arm, VectorX::Zero(arm.nq), settings);
  VectorX x(arm.nq + arm.nv);
  x << M_PI - 0.3, 0.1, 0.2, -0.1, 0.5, -0.2, 0.1, 0.3;
  const VectorX U = wave(ocp->dimU(), 0.1, 0.3);
  VectorX F(ocp->dimU());
  ocp->residual(0.2, x, 0.7, U, F);
  out["chain_problem"] = {{"N", settings.N}, {"Qq", settings.Qq}, {"Qv", settings.Qv}, {"Qa", settings.Qa}, {"R", settings.R},
                          {"t", 0.2}, {"horizon", 0.7}, {"x", vector(x)}, {"U", vector(U)}, {"F", vector(F)}};
  std::cout << out.dump() << "\n";
  return 0;
} catch (const Error& e) {
  std::cerr << "cpp_reference: error: " << e.what() << "\n";
  return 2;
}
