#pragma once

// The dense KKT system of an LqProblem, solved by LU: the reference for the Riccati recursion.

#include <vector>

#include "idmpc/ocp/lq_problem.hpp"

namespace idmpc::test {

/// The increments and multipliers of `lq` (the sign convention of ocp/lq_problem.hpp).
LqSolution denseKktSolve(const LqProblem& lq);

/// max_i max |a_i - b_i| / max_i max |b_i|.
double maxRelativeError(const std::vector<VectorX>& a, const std::vector<VectorX>& b);

}  // namespace idmpc::test
