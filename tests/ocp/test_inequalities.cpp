// The inequality terms (docs/inequalities.md): every Jacobian against central differences on
// ANYmal with four point feet (both formulations' u), the cones' approximations inside the
// true cone, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "idmpc/error.hpp"
#include "idmpc/ocp/inequalities.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "ocp/ocp_fixtures.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

// dg/dz by central differences over z = [dq, v, a, u, f], q moved on the manifold.
MatrixX numericalJacobian(const InequalityConstraint& c, const Model& model, const Data& data,
                          const VectorX& q, const VectorX& v, const VectorX& a, const VectorX& u, const VectorX& f) {
  const int nv = model.nv, nu = static_cast<int>(u.size()), nf = static_cast<int>(f.size());
  const KnotLayout L(nv, nu, nf);
  MatrixX J(c.dim(), L.size());
  const double eps = 1e-6;
  VectorX gp(c.dim()), gm(c.dim());
  for (int k = 0; k < L.size(); ++k) {
    for (const double s : {1.0, -1.0}) {
      VectorX qk = q, vk = v, ak = a, uk = u, fk = f;
      if (k < L.v()) {
        VectorX dq = VectorX::Zero(nv);
        dq[k] = s * eps;
        qk = integrate(model, q, dq);
      } else if (k < L.a()) {
        vk[k - L.v()] += s * eps;
      } else if (k < L.u()) {
        ak[k - L.a()] += s * eps;
      } else if (k < L.f()) {
        uk[k - L.u()] += s * eps;
      } else {
        fk[k - L.f()] += s * eps;
      }
      const KnotPoint x{0.0, qk, vk, ak, uk, fk, data};
      c.value(x, s > 0 ? gp : gm);
    }
    J.col(k) = (gp - gm) / (2 * eps);
  }
  return J;
}

struct Anymal {
  OcpCase c = makeOcpCase("anymal");
  Data data{*c.model};
};

TEST(Inequalities, JacobiansMatchFiniteDifferencesOnAnymal) {
  Anymal r;
  Model model = *r.c.model;
  // Finite position, velocity and effort limits on every leg joint, a soft range on one.
  for (int j = 2; j < model.nbodies; ++j) model.setLimits(model.joint_names[j], -2.0, 2.5, 12.0, 40.0);
  model.setSoftLimits("LF_KFE", -1.5, 2.0);
  std::mt19937 rng(1401);
  const State st = randomState(model, rng, 0.5);
  const VectorX a = randomVector(model.nv, rng), f = randomVector(12, rng, 50.0);
  const std::vector<Contact>& contacts = r.c.contacts;
  std::vector<std::shared_ptr<const InequalityConstraint>> terms = {
      std::make_shared<JointPositionLimits>(model), std::make_shared<JointPositionLimits>(model, LimitRange::Soft),
      std::make_shared<JointVelocityLimits>(model), std::make_shared<TorqueLimits>(model)};
  for (const Contact& ct : contacts) {
    terms.push_back(std::make_shared<UnilateralContactForce>(contacts, ct.frame));
    terms.push_back(std::make_shared<FrictionCone>(contacts, ct.frame, 0.6));
    terms.push_back(std::make_shared<FrictionCone>(contacts, ct.frame, 0.6, FrictionConeForm::Pyramid, 8));
    terms.push_back(std::make_shared<FrictionCone>(contacts, ct.frame, 0.6, FrictionConeForm::Smooth, 4, 0.1));
  }
  // u of the inverse-dynamics formulation (nv) and of the forward one (the actuated dofs).
  for (const int nu : {model.nv, model.nactuated()}) {
    const VectorX u = randomVector(nu, rng, 30.0);
    const KnotPoint x{0.0, st.q, st.v, a, u, f, r.data};
    for (const auto& term : terms) {
      term->check(model, nu, 12);
      MatrixX J(term->dim(), KnotLayout(model.nv, nu, 12).size());
      term->jacobian(x, J);
      const MatrixX Jn = numericalJacobian(*term, model, r.data, st.q, st.v, a, u, f);
      EXPECT_LT((J - Jn).norm(), 1e-7 * (1.0 + Jn.norm())) << term->describe() << ", nu = " << nu;
      EXPECT_GT(J.norm(), 0.0) << term->describe();
      // The declared support holds every nonzero of the Jacobian and of its differences.
      MatrixX outside = J.cwiseAbs() + Jn.cwiseAbs();
      for (const int j : term->support(KnotLayout(model.nv, nu, 12))) outside.col(j).setZero();
      EXPECT_EQ(outside.maxCoeff(), 0.0) << term->describe() << ": a nonzero outside its support";
    }
  }
  EXPECT_EQ(JointPositionLimits(model).dim(), 24);  // 12 joints, two bounds each
  EXPECT_EQ(TorqueLimits(model).dim(), 24);
}

// The terms read the model's limits: the values at a known point.
TEST(Inequalities, ValuesOfTheLimits) {
  Model model = buildChain(3, 1);
  const double inf = std::numeric_limits<double>::infinity();
  model.setLimits("joint1", -1.0, 2.0, 5.0, 7.0);
  model.setLimits("joint2", -inf, inf, inf, 3.0);
  Data data(model);
  const VectorX q = (VectorX(3) << 0.5, 0.1, 0.2).finished(), v = (VectorX(3) << -4.0, 1.0, 2.0).finished();
  const VectorX a = VectorX::Zero(3), u = (VectorX(3) << 6.0, -2.0, 0.0).finished(), f;
  const KnotPoint x{0.0, q, v, a, u, f, data};
  const JointPositionLimits pos(model);
  ASSERT_EQ(pos.dim(), 2);  // joint1 only
  VectorX g(2);
  pos.value(x, g);
  EXPECT_DOUBLE_EQ(g[0], 1.5);
  EXPECT_DOUBLE_EQ(g[1], 1.5);
  const JointVelocityLimits vel(model);
  ASSERT_EQ(vel.dim(), 4);  // joint1 and joint3 (the builder's 10 rad/s)
  VectorX gv(4);
  vel.value(x, gv);
  EXPECT_DOUBLE_EQ(gv[0], 9.0);
  EXPECT_DOUBLE_EQ(gv[1], 1.0);
  const TorqueLimits tau(model);
  ASSERT_EQ(tau.dim(), 4);  // joints 1 and 2; joint3 is passive
  VectorX gt(4);
  tau.value(x, gt);
  EXPECT_DOUBLE_EQ(gt[0], 1.0);
  EXPECT_DOUBLE_EQ(gt[1], 13.0);
  EXPECT_DOUBLE_EQ(gt[2], 5.0);
  EXPECT_DOUBLE_EQ(gt[3], 1.0);
}

// Both cone forms are inner approximations: a force they accept has ||f_t|| <= mu f_z; the
// pyramid of many faces accepts what is well inside the cone; a pulling force is refused.
TEST(Inequalities, ConesAreInnerApproximations) {
  Anymal r;
  const std::vector<Contact>& contacts = r.c.contacts;
  const double mu = 0.6;
  const FrictionCone pyramid(contacts, "RH_FOOT", mu), fine(contacts, "RH_FOOT", mu, FrictionConeForm::Pyramid, 32),
      smooth(contacts, "RH_FOOT", mu, FrictionConeForm::Smooth, 4, 1e-3);
  const UnilateralContactForce push(contacts, "RH_FOOT");
  const int slot = pointContactSlot(contacts, "RH_FOOT", "test");
  std::mt19937 rng(1402);
  const Model& model = *r.c.model;
  const VectorX q = neutralConfiguration(model), v = VectorX::Zero(model.nv), a = v, u = v;
  int accepted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    VectorX f = VectorX::Zero(12);
    f.segment(slot, 3) = randomVector(3, rng, 100.0);
    const KnotPoint x{0.0, q, v, a, u, f, r.data};
    const double ft = f.segment(slot, 2).norm(), fz = f[slot + 2];
    for (const FrictionCone* cone : {&pyramid, &fine, &smooth}) {
      VectorX g(cone->dim());
      cone->value(x, g);
      if (g.minCoeff() >= 0.0) {
        ++accepted;
        EXPECT_LE(ft, mu * fz + 1e-12) << cone->describe() << " accepts a force outside the cone";
      }
    }
    VectorX gf(1), g32(32);
    push.value(x, gf);
    EXPECT_EQ(gf[0] >= 0.0, fz >= 0.0);
    fine.value(x, g32);
    if (fz > 0.0 && ft < 0.99 * mu * fz) {
      EXPECT_GE(g32.minCoeff(), 0.0) << "32 faces refuse a force well inside";
    }
  }
  EXPECT_GT(accepted, 100);
}

// contactForceTerms: per point contact, in order, its pyramid and its normal force on its own
// slot; a surface contact gets none.
TEST(Inequalities, ContactForceTermsCoverEveryPointContact) {
  Anymal r;
  std::vector<Contact> contacts = r.c.contacts;
  const InequalityConstraints terms = contactForceTerms(contacts, 0.6);
  ASSERT_EQ(terms.size(), 2 * contacts.size());
  for (size_t k = 0; k < contacts.size(); ++k) {
    const int slot = pointContactSlot(contacts, contacts[k].frame, "test");
    const auto* cone = dynamic_cast<const FrictionCone*>(terms[2 * k].get());
    ASSERT_NE(cone, nullptr);
    EXPECT_EQ(cone->mu(), 0.6);
    EXPECT_EQ(cone->forceSlot(), slot);
    EXPECT_TRUE(cone->affine());
    ASSERT_NE(dynamic_cast<const UnilateralContactForce*>(terms[2 * k + 1].get()), nullptr);
    EXPECT_EQ(terms[2 * k + 1]->forceSlot(), slot);
  }
  contacts[1].type = ContactType::Surface;
  EXPECT_EQ(contactForceTerms(contacts, 0.6).size(), 2 * contacts.size() - 2);
  EXPECT_THROW(contactForceTerms(contacts, -1.0), Error);
}

TEST(Inequalities, BadInputNamesWhatIsWrong) {
  Anymal r;
  const std::vector<Contact>& contacts = r.c.contacts;
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("did not throw");
  };
  EXPECT_NE(message([&] { FrictionCone(contacts, "LF_FOOT", 0.0); }).find("mu must be positive"), std::string::npos);
  EXPECT_NE(message([&] { FrictionCone(contacts, "LF_FOOT", -0.5); }).find("-0.5"), std::string::npos);
  EXPECT_NE(message([&] { FrictionCone(contacts, "LF_FOOT", std::nan("")); }).find("mu"), std::string::npos);
  EXPECT_NE(message([&] { FrictionCone(contacts, "LF_FOOT", 0.6, FrictionConeForm::Pyramid, 2); }).find("3 faces"),
            std::string::npos);
  EXPECT_NE(message([&] { FrictionCone(contacts, "LF_FOOT", 0.6, FrictionConeForm::Smooth, 4, 0.0); }).find("eps"),
            std::string::npos);
  EXPECT_NE(message([&] { FrictionCone(contacts, "NO_FOOT", 0.6); }).find("'NO_FOOT'"), std::string::npos);
  EXPECT_NE(message([&] { UnilateralContactForce(contacts, "base"); }).find("'base'"), std::string::npos);
  std::vector<Contact> surface = {Contact{"LF_FOOT", ContactType::Surface}};
  EXPECT_NE(message([&] { UnilateralContactForce(surface, "LF_FOOT"); }).find("surface contact"), std::string::npos);
  const FrictionCone cone(contacts, "LF_FOOT", 0.6);
  EXPECT_THROW(cone.check(*r.c.model, r.c.model->nv, 6), Error);  // built for 12 force entries
  const TorqueLimits tau(*r.c.model);
  EXPECT_THROW(tau.check(*r.c.model, 5, 12), Error);
  const Model chain = buildChain(2, 0);
  EXPECT_THROW(JointPositionLimits(chain).check(*r.c.model, r.c.model->nv, 12), Error);
}

}  // namespace
}  // namespace idmpc::test
