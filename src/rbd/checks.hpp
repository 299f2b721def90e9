#pragma once

// Size checks at the public entries of the rigid-body algorithms: a wrong size is an
// idmpc::Error naming the function, the argument and both sizes, in every build type.

#include <Eigen/Core>

#include "idmpc/error.hpp"

namespace idmpc::detail {

inline void checkSize(const char* function, const char* argument, Eigen::Index got,
                      Eigen::Index want) {
  if (got != want) {
    fail(function, ": ", argument, " has size ", got, ", expected ", want);
  }
}

/// A frame index of the model.
inline void checkFrame(const char* function, int frame, int nframes) {
  if (frame < 0 || frame >= nframes) {
    fail(function, ": frame index ", frame, " out of range (the model has ", nframes, " frames)");
  }
}

}  // namespace idmpc::detail
