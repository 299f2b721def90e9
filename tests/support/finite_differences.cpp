#include "support/finite_differences.hpp"

#include <algorithm>

#include "idmpc/rbd/configuration.hpp"

namespace idmpc::test {
namespace {
constexpr double kStep = 1e-4;
}

MatrixX fdConfiguration(const Model& model, const VectorX& q, const VectorFunction& g) {
  const VectorX g0 = g(q);
  MatrixX J(g0.size(), model.nv);
  for (int k = 0; k < model.nv; ++k) {
    VectorX dv = VectorX::Zero(model.nv);
    dv[k] = kStep;
    J.col(k) = (8.0 * (g(integrate(model, q, dv)) - g(integrate(model, q, -dv))) -
                (g(integrate(model, q, 2.0 * dv)) - g(integrate(model, q, -2.0 * dv)))) /
               (12.0 * kStep);
  }
  return J;
}

MatrixX fdVector(const VectorX& x, const VectorFunction& g) {
  const VectorX g0 = g(x);
  MatrixX J(g0.size(), x.size());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    VectorX xp = x, xm = x, xpp = x, xmm = x;
    xp[k] += kStep;
    xm[k] -= kStep;
    xpp[k] += 2.0 * kStep;
    xmm[k] -= 2.0 * kStep;
    J.col(k) = (8.0 * (g(xp) - g(xm)) - (g(xpp) - g(xmm))) / (12.0 * kStep);
  }
  return J;
}

std::vector<FrameForce> testForces(const Model& model) {
  std::vector<FrameForce> forces;
  if (model.hasFrame("LF_FOOT")) {
    for (const char* foot : {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"}) {
      forces.push_back({model.frameIndex(foot), ContactType::Point});
    }
    return forces;
  }
  forces.push_back({static_cast<int>(model.frames.size()) - 1, ContactType::Point});
  forces.push_back({model.frameIndex(model.body_names[std::max(1, model.nbodies / 2)]),
                    ContactType::Surface});
  return forces;
}

}  // namespace idmpc::test
