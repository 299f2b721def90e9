#pragma once

// Size checks at the public entries of the rigid-body algorithms: a wrong size is an
// idmpc::Error naming the function, the argument and both sizes, in every build type.

#include <Eigen/Core>

#include "idmpc/error.hpp"
#include "idmpc/rbd/data.hpp"

namespace idmpc::detail {

inline void checkSize(const char* function, const char* argument, Eigen::Index got,
                      Eigen::Index want) {
  if (got != want) {
    fail(function, ": ", argument, " has size ", got, ", expected ", want);
  }
}

/// Records, when the algorithm that declares it returns (inner calls included), which kind of
/// algorithm wrote the data last (Data::last_pass).
class PassTag {
 public:
  PassTag(Data& data, Data::Pass pass) : data_(data), pass_(pass) {}
  ~PassTag() { data_.last_pass = pass_; }
  PassTag(const PassTag&) = delete;
  PassTag& operator=(const PassTag&) = delete;

 private:
  Data& data_;
  Data::Pass pass_;
};

/// The precondition of the *AfterAba functions.
inline void checkAfterAba(const char* function, const Data& data) {
  if (data.last_pass != Data::Pass::Aba) {
    fail(function, ": needs the articulated-body factorisation that aba(), minvTimes(), "
         "abaAndMinvTimes() or abaVjp() leaves, but ",
         data.last_pass == Data::Pass::None ? "none of them has run on this data"
                                            : "another algorithm has written this data since");
  }
}

/// A frame index of the model.
inline void checkFrame(const char* function, int frame, int nframes) {
  if (frame < 0 || frame >= nframes) {
    fail(function, ": frame index ", frame, " out of range (the model has ", nframes, " frames)");
  }
}

}  // namespace idmpc::detail
