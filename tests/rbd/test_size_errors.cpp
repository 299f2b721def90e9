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

// Every function that reads what another algorithm left in Data ("after X") checks it: a wrong
// call order is an idmpc::Error naming the function and what it needs, a right one passes.
// Each row runs `before` on fresh data, then `reader`.
struct CallOrderCase {
  const char* reader_name;
  const char* before_name;
  std::function<void(Data&)> before;
  std::function<void(Data&)> reader;
  bool throws;
  const char* needs;  // a piece of the message when it throws
};

TEST(CallOrder, EveryPreconditionIsChecked) {
  const Model model = loadModel("anymal");
  const VectorX q = neutralConfiguration(model), v = VectorX::Constant(model.nv, 0.1);
  const VectorX tau = VectorX::Constant(model.nv, 0.5), w = VectorX::Constant(model.nv, 1.0);
  const int foot = model.frameIndex("LF_FOOT");
  const std::vector<FrameForce> feet = {{foot, ContactType::Point}}, none;
  const VectorX f = VectorX::Constant(3, 10.0), no_f(0);
  VectorX a(model.nv), b(model.nv), c(model.nv), df(3), df0(0);
  Matrix3X m3(3, model.nv);
  Matrix6X m6(6, model.nv);
  auto nothing = [](Data&) {};
  auto fk_q = [&](Data& d) { forwardKinematics(model, d, q); };
  auto fk_qv = [&](Data& d) { forwardKinematics(model, d, q, v); };
  auto fk_qva = [&](Data& d) { forwardKinematics(model, d, q, v, tau); };
  auto rnea_plain = [&](Data& d) { rnea(model, d, q, v, tau); };
  auto rnea_feet = [&](Data& d) { rnea(model, d, q, v, tau, feet, f); };
  auto rnea_world = [&](Data& d) { computeRneaWorld(model, d, q, v, tau); };
  auto aba_plain = [&](Data& d) { aba(model, d, q, v, tau); };
  auto aba_feet = [&](Data& d) { aba(model, d, q, v, tau, feet, f); };
  auto minv_times = [&](Data& d) { minvTimes(model, d, q, w); };
  auto minv = [&](Data& d) { computeMinverse(model, d, q); };
  auto local_world = [&](Data& d) {
    rnea(model, d, q, v, tau, feet, f);
    worldMotionsFromLocal(model, d);
  };
  auto kin_world = [&](Data& d) { computeKinematicsWorld(model, d, q, v, tau); };
  auto jacobians = [&](Data& d) { computeJointJacobians(model, d, q); };
  // A placement pass at the same q keeps what the data held; at another q it does not.
  const VectorX q2 = integrate(model, q, VectorX::Constant(model.nv, 0.2));
  auto fk_qv_jacobians = [&](Data& d) {
    forwardKinematics(model, d, q, v);
    computeJointJacobians(model, d, q);
  };
  auto fk_qv_jacobians_q2 = [&](Data& d) {
    forwardKinematics(model, d, q, v);
    computeJointJacobians(model, d, q2);
  };
  auto aba_minv = [&](Data& d) {
    aba(model, d, q, v, tau);
    computeMinverse(model, d, q);
  };
  auto aba_crba_q2 = [&](Data& d) {
    aba(model, d, q, v, tau);
    crba(model, d, q2);
  };

  auto minv_after = [&](Data& d) { minvTimesAfterAba(model, d, w); };
  auto fd_vjp = [&](Data& d) { abaVjpAfterAba(model, d, w, a, b, c); };
  auto fd_vjp_feet = [&](Data& d) { abaVjpAfterAba(model, d, feet, f, w, a, b, c, df); };
  auto id_vjp = [&](Data& d) { rneaVjp(model, d, v, tau, w, a, b, c); };
  auto id_vjp_feet = [&](Data& d) { rneaVjp(model, d, v, tau, feet, f, w, a, b, c, df); };
  auto id_vjp_none = [&](Data& d) { rneaVjp(model, d, v, tau, none, no_f, w, a, b, c, df0); };
  auto to_world = [&](Data& d) { worldMotionsFromLocal(model, d); };
  auto placements = [&](Data& d) { updateFramePlacements(model, d); };
  auto placement = [&](Data& d) { framePlacement(model, d, foot); };
  auto velocity = [&](Data& d) { frameVelocity(model, d, foot, ReferenceFrame::Local); };
  auto acceleration = [&](Data& d) { frameAcceleration(model, d, foot, ReferenceFrame::Local); };
  auto classical = [&](Data& d) {
    frameClassicalAcceleration(model, d, foot, ReferenceFrame::Local);
  };
  auto jacobian = [&](Data& d) { getFrameJacobian(model, d, foot, ReferenceFrame::Local, m6); };
  auto point_p = [&](Data& d) { framePointPosition(model, d, foot); };
  auto point_v = [&](Data& d) { framePointVelocity(model, d, foot); };
  auto point_a = [&](Data& d) { framePointAcceleration(model, d, foot); };
  auto point_vjp = [&](Data& d) { framePointVjp(model, d, foot, Vec3::Ones(), 1, 1, 1, a, b, c); };
  auto point_d = [&](Data& d) { framePointDerivatives(model, d, foot, m3, m3, m3, m3); };
  auto surface_v = [&](Data& d) { frameSurfaceVelocity(model, d, foot); };
  auto surface_a = [&](Data& d) { frameSurfaceAcceleration(model, d, foot); };
  auto surface_d = [&](Data& d) { frameSurfaceDerivatives(model, d, foot, m6, m6, m6, m6); };
  auto surface_vjp = [&](Data& d) {
    frameSurfaceVjp(model, d, foot, Vec6::Ones(), 1, 1, 1, a, b, c);
  };
  auto to_bodies = [&](Data& d) { frameForcesToBodies(model, d, feet, f); };

  const std::vector<CallOrderCase> cases = {
      // M^-1 w on the factorisation of aba() or minvTimes() (or computeAbaDerivatives, which now
      // keeps it: computeMinverse has its own workspace).
      {"minvTimesAfterAba", "nothing", nothing, minv_after, true, "no algorithm has run"},
      {"minvTimesAfterAba", "rnea", rnea_plain, minv_after, true, "factorisation"},
      {"minvTimesAfterAba", "computeMinverse", minv, minv_after, true, "factorisation"},
      {"minvTimesAfterAba", "aba", aba_plain, minv_after, false, ""},
      {"minvTimesAfterAba", "minvTimes", minv_times, minv_after, false, ""},
      {"minvTimesAfterAba", "aba + computeMinverse", aba_minv, minv_after, false, ""},
      {"minvTimesAfterAba", "aba + crba at another q", aba_crba_q2, minv_after, true,
       "factorisation"},
      {"abaVjpAfterAba", "aba + computeMinverse", aba_minv, fd_vjp, false, ""},
      // The FD products need aba()'s forward dynamics: minvTimes() (v = 0, no gravity, the v
      // of an older aba) was accepted before and gave a wrong product.
      {"abaVjpAfterAba", "minvTimes", minv_times, fd_vjp, true, "forward dynamics"},
      {"abaVjpAfterAba", "rnea", rnea_plain, fd_vjp, true, "factorisation"},
      {"abaVjpAfterAba", "aba", aba_plain, fd_vjp, false, ""},
      {"abaVjpAfterAba", "aba", aba_plain, fd_vjp_feet, true, "had none"},
      {"abaVjpAfterAba", "aba with forces", aba_feet, fd_vjp, true, "had some"},
      {"abaVjpAfterAba", "aba with forces", aba_feet, fd_vjp_feet, false, ""},
      // The ID products need rnea()'s pass with the same forces.
      {"rneaVjp", "nothing", nothing, id_vjp, true, "no algorithm has run"},
      {"rneaVjp", "computeRneaWorld", rnea_world, id_vjp, true, "rnea()"},
      {"rneaVjp", "aba", aba_plain, id_vjp, true, "rnea()"},
      {"rneaVjp", "rnea", rnea_plain, id_vjp, false, ""},
      {"rneaVjp", "rnea", rnea_plain, id_vjp_feet, true, "had none"},
      {"rneaVjp", "rnea", rnea_plain, id_vjp_none, false, ""},
      {"rneaVjp", "rnea with forces", rnea_feet, id_vjp, true, "had some"},
      {"rneaVjp", "rnea with forces", rnea_feet, id_vjp_feet, false, ""},
      // World motions from the local pass: oMi, v and a_gf.
      {"worldMotionsFromLocal", "rnea", rnea_plain, to_world, true, "placements"},
      {"worldMotionsFromLocal", "forwardKinematics(q, v)", fk_qv, to_world, true, "rnea()"},
      {"worldMotionsFromLocal", "rnea with forces", rnea_feet, to_world, false, ""},
      {"worldMotionsFromLocal", "aba with forces", aba_feet, to_world, false, ""},
      // Placements: rnea() without forces does not fill oMi (it was read stale before).
      {"updateFramePlacements", "nothing", nothing, placements, true, "placements"},
      {"updateFramePlacements", "rnea", rnea_plain, placements, true, "placements"},
      {"updateFramePlacements", "forwardKinematics(q)", fk_q, placements, false, ""},
      {"framePlacement", "rnea", rnea_plain, placement, true, "placements"},
      {"framePlacement", "crba", [&](Data& d) { crba(model, d, q); }, placement, false, ""},
      {"frameForcesToBodies", "rnea", rnea_plain, to_bodies, true, "placements"},
      {"frameForcesToBodies", "forwardKinematics(q)", fk_q, to_bodies, false, ""},
      // Local frame motions: forwardKinematics with v (and a).
      {"frameVelocity", "forwardKinematics(q)", fk_q, velocity, true, "velocities"},
      {"frameVelocity", "forwardKinematics(q, v)", fk_qv, velocity, false, ""},
      {"frameVelocity", "forwardKinematics(q, v) + computeJointJacobians", fk_qv_jacobians,
       velocity, false, ""},
      {"frameVelocity", "forwardKinematics(q, v) + computeJointJacobians at another q",
       fk_qv_jacobians_q2, velocity, true, "velocities"},
      {"frameAcceleration", "forwardKinematics(q, v)", fk_qv, acceleration, true, "accelerations"},
      {"frameAcceleration", "rnea with forces", rnea_feet, acceleration, true, "accelerations"},
      {"frameAcceleration", "forwardKinematics(q, v, a)", fk_qva, acceleration, false, ""},
      {"frameClassicalAcceleration", "aba with forces", aba_feet, classical, true, "accelerations"},
      {"frameClassicalAcceleration", "forwardKinematics(q, v, a)", fk_qva, classical, false, ""},
      {"getFrameJacobian", "forwardKinematics(q)", fk_q, jacobian, true, "Jacobian"},
      {"getFrameJacobian", "computeJointJacobians", jacobians, jacobian, false, ""},
      // World frame values and derivatives.
      {"framePointPosition", "rnea", rnea_plain, point_p, true, "placements"},
      {"framePointPosition", "forwardKinematics(q)", fk_q, point_p, false, ""},
      {"framePointVelocity", "forwardKinematics(q, v)", fk_qv, point_v, true, "world motions"},
      {"framePointVelocity", "computeRneaWorld", rnea_world, point_v, false, ""},
      {"framePointAcceleration", "aba with forces", aba_feet, point_a, true, "world motions"},
      {"framePointAcceleration", "rnea + worldMotionsFromLocal", local_world, point_a, false, ""},
      {"framePointVjp", "computeJointJacobians", jacobians, point_vjp, true, "world motions"},
      {"framePointVjp", "rnea + worldMotionsFromLocal", local_world, point_vjp, false, ""},
      {"framePointDerivatives", "rnea + worldMotionsFromLocal", local_world, point_d, true,
       "columns"},
      {"framePointDerivatives", "computeKinematicsWorld", kin_world, point_d, false, ""},
      {"frameSurfaceVelocity", "forwardKinematics(q, v)", fk_qv, surface_v, true, "world motions"},
      {"frameSurfaceVelocity", "rnea + worldMotionsFromLocal", local_world, surface_v, false, ""},
      {"frameSurfaceAcceleration", "rnea with forces", rnea_feet, surface_a, true,
       "world motions"},
      {"frameSurfaceAcceleration", "computeRneaWorld", rnea_world, surface_a, false, ""},
      {"frameSurfaceDerivatives", "rnea + worldMotionsFromLocal", local_world, surface_d, true,
       "columns"},
      {"frameSurfaceDerivatives", "computeRneaWorld", rnea_world, surface_d, false, ""},
      {"frameSurfaceVjp", "rnea + worldMotionsFromLocal", local_world, surface_vjp, true,
       "columns"},
      {"frameSurfaceVjp", "computeKinematicsWorld", kin_world, surface_vjp, false, ""},
  };
  for (const CallOrderCase& k : cases) {
    Data data(model);
    k.before(data);
    const std::string row = std::string(k.reader_name) + " after " + k.before_name;
    if (k.throws) {
      expectError([&] { k.reader(data); }, k.reader_name, k.needs);
    } else {
      EXPECT_NO_THROW(k.reader(data)) << row;
    }
  }
}

// The products after aba() keep the factorisation, so any number of them may follow; an
// algorithm in between that writes the data at another state makes them throw.
TEST(CallOrder, AfterAbaProductsKeepTheFactorisation) {
  const Model model = loadModel("anymal");
  Data data(model);
  const VectorX q = neutralConfiguration(model), v = VectorX::Constant(model.nv, 0.1);
  const VectorX tau = VectorX::Constant(model.nv, 0.5), w = VectorX::Constant(model.nv, 1.0);
  VectorX a(model.nv), b(model.nv), c(model.nv);
  aba(model, data, q, v, tau);
  const VectorX minv_w = minvTimesAfterAba(model, data, w);
  EXPECT_NO_THROW(abaVjpAfterAba(model, data, w, a, b, c));
  EXPECT_LT((minvTimesAfterAba(model, data, w) - minv_w).norm(), 1e-12);
  computeAbaDerivatives(model, data, q, v, tau);
  EXPECT_LT((minvTimesAfterAba(model, data, w) - minv_w).norm(), 1e-12);
  rnea(model, data, q, v, tau);
  expectError([&] { abaVjpAfterAba(model, data, w, a, b, c); }, "abaVjpAfterAba",
              "the last algorithm on this data did not leave it");
}

}  // namespace
}  // namespace idmpc::test
