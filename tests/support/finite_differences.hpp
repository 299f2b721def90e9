#pragma once

// Finite differences for the derivative tests, and the external forces they use.

#include <functional>
#include <vector>

#include "idmpc/rbd/contact.hpp"
#include "idmpc/rbd/model.hpp"

namespace idmpc::test {

using VectorFunction = std::function<VectorX(const VectorX&)>;

/// Fourth-order central differences (five-point stencil, step 1e-4): truncation ~ h^4,
/// round-off ~ 1e-16 |g| / h, both far below the tests' 1e-6 even where accelerations are
/// large. Columns are taken along q (+) eps e_k, on the manifold.
MatrixX fdConfiguration(const Model& model, const VectorX& q, const VectorFunction& g);
/// The same in a vector space.
MatrixX fdVector(const VectorX& x, const VectorFunction& g);

/// The derivative tests' external forces: point forces at the feet for ANYmal; for the other
/// models a point force at the last frame and a surface wrench at a frame on a middle body.
std::vector<FrameForce> testForces(const Model& model);

}  // namespace idmpc::test
