// The residual evaluations of both formulations allocate nothing once built, with one thread
// and with two (compiled into test_no_malloc, whose library copy checks every Eigen heap
// allocation and which counts every operator new).

#include <gtest/gtest.h>

#include <memory>

#include "idmpc/ocp/forward_dynamics_ocp.hpp"
#include "idmpc/ocp/gait.hpp"
#include "idmpc/ocp/forward_dynamics_shooting.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/ocp/multiple_shooting.hpp"
#include "idmpc/solvers/newton_mpc.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

long operatorNewCount();  // test_no_malloc.cpp

namespace idmpc::test {
namespace {

class OcpNoMalloc : public ::testing::TestWithParam<std::string> {};

// The inequality terms of a case for either formulation (u of nv or nactuated entries): the
// torque limits and, on ANYmal, a friction cone of each form and the unilateral forces, which
// C/GMRES's residual holds by the relaxed barrier (docs/inequalities.md).
InequalityConstraints inequalityTerms(const OcpCase& c) {
  InequalityConstraints terms = {std::make_shared<TorqueLimits>(*c.model, 5.0),
                                 std::make_shared<JointVelocityLimits>(*c.model)};
  for (const Contact& ct : c.contacts) {
    if (ct.type != ContactType::Point) continue;
    const FrictionConeForm form = ct.frame == "LF_FOOT" ? FrictionConeForm::Smooth : FrictionConeForm::Pyramid;
    terms.push_back(std::make_shared<FrictionCone>(c.contacts, ct.frame, 0.6, form));
    terms.push_back(std::make_shared<UnilateralContactForce>(c.contacts, ct.frame));
  }
  return terms;
}

TEST_P(OcpNoMalloc, ResidualsDoNotAllocate) {
  for (bool with_terms : {false, true})
  for (int threads : {1, 2})
  for (DerivativeMode mode : {DerivativeMode::VectorJacobian, DerivativeMode::FullMatrix}) {
    OcpCase c = makeOcpCase(GetParam());
    const Model& model = *c.model;
    const InequalityConstraints terms = with_terms ? inequalityTerms(c) : InequalityConstraints{};
    InverseDynamicsOcpSettings s;
    s.N = 5;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    s.derivatives = mode;
    s.threads = threads;
    InverseDynamicsOcp id(model, c.stage, c.terminal, s, c.constraints, terms);
    std::mt19937 rng(61);
    const State st = randomState(model, rng, 0.5);
    VectorX x(id.dimX()), x_next(id.dimX());
    x << st.q, st.v;
    const VectorX U = randomVector(id.dimU(), rng);
    VectorX F(id.dimU());
    const long news = operatorNewCount();
    Eigen::internal::set_is_malloc_allowed(false);
    id.residual(0.2, x, 0.5, U, F);
    id.predictState(x, U, 1e-3, x_next);
    id.torque(st.q, st.v, U);
    id.residualNorms(F);
    id.augmentedCost(0.2, x, 0.5, U);
    if (!c.contacts.empty()) {
      // A contact lifts off and lands elsewhere: changing the schedule allocates nothing.
      ContactSchedule& sched = id.contactSchedule();
      sched.setActive(2, 0, false);
      if (sched.contact(0).type == ContactType::Point) {
        sched.setPointReference(3, 0, Vec3(0.1, 0.2, 0.0));
      } else {
        sched.setSurfaceReference(3, 0, SE3::Identity());
      }
      id.residual(0.2, x, 0.5, U, F);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(operatorNewCount(), news) << "operator new in the residual, threads " << threads
                                         << (with_terms ? ", with inequality terms" : "");
    if (threads > 1) continue;

    if (!c.contacts.empty()) continue;
    OcpCase cf = makeOcpCase(GetParam(), true);
    ForwardDynamicsOcpSettings fs;
    fs.N = 5;
    fs.acceleration_weight = Weight::scaledIdentity(model.nv, 0.005);
    fs.derivatives = mode;
    ForwardDynamicsOcp fd(*cf.model, cf.stage, cf.terminal, fs, cf.constraints,
                          with_terms ? inequalityTerms(cf) : InequalityConstraints{});
    const VectorX Uf = randomVector(fd.dimU(), rng);
    VectorX Ff(fd.dimU());
    const long fd_news = operatorNewCount();
    Eigen::internal::set_is_malloc_allowed(false);
    fd.residual(0.2, x, 0.5, Uf, Ff);
    fd.predictState(x, Uf, 1e-3, x_next);
    fd.augmentedCost(0.2, x, 0.5, Uf);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(operatorNewCount(), fd_news) << "operator new in the FD residual";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, OcpNoMalloc, ::testing::Values("arm", "chain16p4", "anymal", "odd"));

}  // namespace
}  // namespace idmpc::test

namespace idmpc::test {
namespace {

// The Newton real-time iteration allocates nothing once built: the shift, the linearisation
// (on one thread and two), the Riccati recursion, the step and the torque of eqs. (33)-(34).
TEST_P(OcpNoMalloc, NewtonUpdateDoesNotAllocate) {
  for (int threads : {1, 2}) {
    OcpCase c = makeOcpCase(GetParam());
    const Model& model = *c.model;
    InverseDynamicsOcpSettings s;
    s.N = 5;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    s.threads = threads;
    InverseDynamicsOcp id(model, c.stage, c.terminal, s, c.constraints);
    MultipleShootingProblem ms(id);
    NewtonMpcSettings ns;
    ns.horizon.Tf = 0.5;
    NewtonMpc mpc(ms, ns);
    std::mt19937 rng(62);
    const State st = randomState(model, rng, 0.5);
    VectorX x(id.dimX());
    x << st.q, st.v;
    mpc.initialize(0.2, x);
    const long news = operatorNewCount();
    Eigen::internal::set_is_malloc_allowed(false);
    const SolverStatus status = mpc.update(0.201, x);
    mpc.appliedTorque(x, 0.0);
    mpc.appliedTorque(x, 1e-3);
    mpc.update(0.202, x);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(operatorNewCount(), news) << "operator new in the update, threads " << threads;
    EXPECT_NE(status, SolverStatus::NonFinite);
  }
}

// With inequality terms (torque and velocity limits, a cone and a normal force per point
// contact): the interior point's condensing, its step and the slacks' shift allocate nothing
// either, nor does a contact that lifts off between updates (its rows dropped).
TEST_P(OcpNoMalloc, NewtonUpdateWithInequalitiesDoesNotAllocate) {
  for (int threads : {1, 2}) {
    OcpCase c = makeOcpCase(GetParam());
    Model& model = *c.model;
    for (int j = 1; j < model.nbodies; ++j) {
      if (model.joints[j].nv == 1) model.setLimits(model.joint_names[j], -3.0, 3.0, 20.0, 500.0);
    }
    InequalityConstraints terms = contactForceTerms(c.contacts, 0.6);
    terms.push_back(std::make_shared<TorqueLimits>(model, 200.0));
    terms.push_back(std::make_shared<JointVelocityLimits>(model));
    InverseDynamicsOcpSettings s;
    s.N = 5;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    s.threads = threads;
    InverseDynamicsOcp id(model, c.stage, c.terminal, s, c.constraints, terms);
    MultipleShootingProblem ms(id);
    ASSERT_GT(ms.ni(), 0);
    NewtonMpcSettings ns;
    ns.horizon.Tf = 0.5;
    NewtonMpc mpc(ms, ns);
    std::mt19937 rng(64);
    const State st = randomState(model, rng, 0.1);
    VectorX x(id.dimX());
    x << st.q, st.v;
    mpc.initialize(0.2, x);
    const long news = operatorNewCount();
    Eigen::internal::set_is_malloc_allowed(false);
    const SolverStatus status = mpc.update(0.201, x);
    mpc.appliedTorque(x, 1e-3);
    if (!c.contacts.empty()) id.contactSchedule().setActive(2, 0, false);
    mpc.update(0.202, x);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(operatorNewCount(), news) << "operator new in the update, threads " << threads;
    EXPECT_NE(status, SolverStatus::NonFinite);
  }
}

// A trot's schedule changing between updates (docs/walking.md): GaitPlan::fill moves the stance
// feet, their references and the touch-down stages, and the updates that linearise the
// touch-down rows allocate nothing, on ANYmal's four feet with their cones.
TEST(GaitNoMalloc, NewtonUpdateThroughAGaitDoesNotAllocate) {
  for (int threads : {1, 2}) {
    OcpCase c = makeOcpCase("anymal");
    const Model& model = *c.model;
    const InequalityConstraints terms = contactForceTerms(c.contacts, 0.6);
    InverseDynamicsOcpSettings s;
    s.N = 10;
    s.contacts = c.contacts;
    s.baumgarte = {20.0, 400.0};
    s.threads = threads;
    InverseDynamicsOcp id(model, c.stage, c.terminal, s, c.constraints, terms);
    MultipleShootingProblem ms(id);
    NewtonMpcSettings ns;
    ns.horizon.Tf = 0.3;
    NewtonMpc mpc(ms, ns);
    std::vector<Vec3> feet;
    for (const Contact& ct : c.contacts) feet.push_back(ct.p_ref);
    GaitPlan plan(Gait::standard(GaitKind::Trot, 0.0), feet, 0.0, 0.08);
    const VectorX q = anymalStanding(model);
    VectorX x(id.dimX());
    x << q, VectorX::Zero(model.nv);
    plan.fill(0.05, 0.03, id.contactSchedule());
    mpc.initialize(0.05, x);
    const long news = operatorNewCount();
    Eigen::internal::set_is_malloc_allowed(false);
    int touchdowns = 0;
    SolverStatus status[3];
    int k = 0;
    for (double t : {0.06, 0.15, 0.27}) {
      plan.setNextFoothold(0, feet[0] + Vec3(0.05, 0.0, 0.0));
      plan.fill(t, 0.03, id.contactSchedule());
      for (int i = 0; i < s.N; ++i) touchdowns += id.contactSchedule().touchdown(i, 0) ? 1 : 0;
      status[k++] = mpc.update(t, x);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(operatorNewCount(), news) << "operator new in the updates, threads " << threads;
    EXPECT_GT(touchdowns, 0);
    for (SolverStatus st : status) EXPECT_NE(st, SolverStatus::NonFinite) << solverStatusName(st);
  }
}

// The same for the forward-dynamics multiple-shooting problem (general A and B in the
// Riccati recursion, the ABA derivatives per stage), on one thread and two.
TEST_P(OcpNoMalloc, NewtonUpdateOfTheFdProblemDoesNotAllocate) {
  for (int threads : {1, 2}) {
    OcpCase c = makeOcpCase(GetParam(), true);
    const Model& model = *c.model;
    ForwardDynamicsOcpSettings s;
    s.N = 5;
    s.acceleration_weight = Weight::scaledIdentity(model.nv, 0.005);
    ForwardDynamicsOcp fd(model, c.stage, c.terminal, s, c.constraints);
    ForwardDynamicsShootingProblem ms(fd, threads);
    NewtonMpcSettings ns;
    ns.horizon.Tf = 0.1;
    NewtonMpc mpc(ms, ns);
    std::mt19937 rng(63);
    const State st = randomState(model, rng, 0.5);
    VectorX x(fd.dimX());
    x << st.q, st.v;
    mpc.initialize(0.2, x);
    const long news = operatorNewCount();
    Eigen::internal::set_is_malloc_allowed(false);
    const SolverStatus status = mpc.update(0.201, x);
    mpc.appliedTorque(x, 1e-3);
    mpc.update(0.202, x);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(operatorNewCount(), news) << "operator new in the update, threads " << threads;
    EXPECT_NE(status, SolverStatus::NonFinite);
  }
}

}  // namespace
}  // namespace idmpc::test
