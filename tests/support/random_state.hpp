#pragma once

#include <random>
#include <string>
#include <vector>

#include "idmpc/rbd/model.hpp"

namespace idmpc::test {

/// The models every rbd test runs over, by loadModel() name.
const std::vector<std::string>& allModelNames();

struct State {
  VectorX q, v, a, tau;
};

/// A random state: q from randomConfiguration, v, a, tau uniform in [-1, 1] (scaled).
State randomState(const Model& model, std::mt19937& rng, double scale = 1.0);
VectorX randomVector(Eigen::Index n, std::mt19937& rng, double scale = 1.0);

/// max |a - b| / max(1, max |b|): an error relative to the size of the reference.
double relativeError(const MatrixX& a, const MatrixX& b);

}  // namespace idmpc::test
