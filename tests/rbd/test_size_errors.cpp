// Wrong sizes and frame indices at the public entries of the rigid-body algorithms are an
// idmpc::Error naming the function and the argument, in every build type (this suite is
// built in Release, where an assert would have been compiled out).

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"

namespace idmpc::test {
namespace {

void expectError(const std::function<void()>& call, const std::string& function,
                 const std::string& argument) {
  try {
    call();
    ADD_FAILURE() << function << " accepted a wrong " << argument;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(function), std::string::npos) << what;
    EXPECT_NE(what.find(argument), std::string::npos) << what;
  }
}

TEST(SizeErrors, EveryAlgorithmRefusesWrongSizes) {
  const Model model = loadModel("anymal");
  Data data(model);
  const VectorX q = neutralConfiguration(model), v = VectorX::Zero(model.nv);
  const VectorX short_q = VectorX::Zero(model.nq - 1), short_v = VectorX::Zero(model.nv - 1);
  const std::vector<FrameForce> feet = {{model.frameIndex("LF_FOOT"), ContactType::Point}};
  const VectorX f = VectorX::Zero(3), wrong_f = VectorX::Zero(2);
  VectorX out(model.nv), out_q(model.nq);

  expectError([&] { rnea(model, data, short_q, v, v); }, "rnea", "q");
  expectError([&] { rnea(model, data, q, short_v, v); }, "rnea", "v");
  expectError([&] { rnea(model, data, q, v, short_v); }, "rnea", "a");
  expectError([&] { rnea(model, data, q, v, v, feet, wrong_f); }, "", "f");
  expectError([&] { aba(model, data, q, v, short_v); }, "aba", "tau");
  expectError([&] { aba(model, data, short_q, v, v, feet, f); }, "aba", "q");
  expectError([&] { crba(model, data, short_q); }, "crba", "q");
  expectError([&] { computeMinverse(model, data, short_q); }, "computeMinverse", "q");
  expectError([&] { minvTimes(model, data, q, short_v); }, "minvTimes", "w");
  expectError([&] { computeRneaDerivatives(model, data, q, short_v, v); }, "computeRneaDerivatives", "v");
  expectError([&] { computeAbaDerivatives(model, data, q, v, short_v); }, "computeAbaDerivatives", "tau");
  expectError([&] { forwardKinematics(model, data, short_q); }, "forwardKinematics", "q");
  expectError([&] { integrate(model, q, short_v, out_q); }, "integrate", "v");
  expectError([&] { difference(model, q, short_q, out); }, "difference", "q1");
  expectError([&] { difference(model, q, q, out_q); }, "difference", "out");
  rnea(model, data, q, v, v);
  expectError([&] { framePlacement(model, data, static_cast<int>(model.frames.size())); },
              "framePlacement", "frame");
  expectError([&] { framePointVjp(model, data, -1, Vec3::Zero(), 1, 0, 0, out, out, out); },
              "framePointVjp", "frame");
}

// The *AfterAba products read the factorisation aba() leaves; a wrong call order throws
// instead of giving a silently wrong product (computeAbaDerivatives keeps the factorisation in
// world axes, rnea overwrites the local quantities).
TEST(CallOrder, AfterAbaNeedsTheAbaFactorisation) {
  const Model model = loadModel("anymal");
  Data data(model);
  const VectorX q = neutralConfiguration(model), v = VectorX::Constant(model.nv, 0.1);
  const VectorX tau = VectorX::Constant(model.nv, 0.5), w = VectorX::Constant(model.nv, 1.0);
  VectorX a(model.nv), b(model.nv), c(model.nv);
  expectError([&] { minvTimesAfterAba(model, data, w); }, "minvTimesAfterAba", "none of them");
  aba(model, data, q, v, tau);
  const VectorX minv_w = minvTimesAfterAba(model, data, w);
  EXPECT_NO_THROW(abaVjpAfterAba(model, data, w, a, b, c));  // they keep the factorisation
  EXPECT_LT((minvTimesAfterAba(model, data, w) - minv_w).norm(), 1e-12);
  computeAbaDerivatives(model, data, q, v, tau);
  expectError([&] { minvTimesAfterAba(model, data, w); }, "minvTimesAfterAba", "another algorithm");
  aba(model, data, q, v, tau);
  rnea(model, data, q, v, tau);
  expectError([&] { abaVjpAfterAba(model, data, w, a, b, c); }, "abaVjpAfterAba", "another algorithm");
  abaVjp(model, data, q, v, tau, w, a, b, c);
  EXPECT_LT((minvTimesAfterAba(model, data, w) - minv_w).norm(), 1e-12);
}

}  // namespace
}  // namespace idmpc::test
