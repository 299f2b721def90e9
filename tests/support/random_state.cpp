#include "support/random_state.hpp"

#include "idmpc/rbd/configuration.hpp"

namespace idmpc::test {

const std::vector<std::string>& allModelNames() {
  static const std::vector<std::string> names = {"arm", "chain:32", "anymal", "odd"};
  return names;
}

VectorX randomVector(Eigen::Index n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorX x(n);
  for (Eigen::Index k = 0; k < n; ++k) x[k] = u(rng);
  return x;
}

State randomState(const Model& model, std::mt19937& rng, double scale) {
  State s;
  s.q = randomConfiguration(model, rng);
  s.v = randomVector(model.nv, rng, scale);
  s.a = randomVector(model.nv, rng, scale);
  s.tau = randomVector(model.nv, rng, 10.0 * scale);
  return s;
}

double relativeError(const MatrixX& a, const MatrixX& b) {
  const double ref = std::max(1.0, b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / ref;
}

}  // namespace idmpc::test
