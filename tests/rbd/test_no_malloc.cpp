// The algorithms allocate nothing once Data exists. This binary compiles the library with
// EIGEN_RUNTIME_NO_MALLOC, so any Eigen heap allocation inside them aborts the check, and it
// counts operator new calls for the standard containers.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/aba_derivatives.hpp"
#include "idmpc/rbd/frame_derivatives.hpp"
#include "idmpc/rbd/rnea_derivatives.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/crba.hpp"
#include "idmpc/rbd/kinematics.hpp"
#include "idmpc/rbd/minv.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "support/random_state.hpp"

namespace {
std::atomic<long> g_news{0};
}
long operatorNewCount() { return g_news.load(); }

void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace idmpc::test {
namespace {

class NoMalloc : public ::testing::TestWithParam<std::string> {};

TEST_P(NoMalloc, AlgorithmsDoNotAllocate) {
  const Model model = loadModel(GetParam());
  Data data(model);
  std::mt19937 rng(3);
  const State s = randomState(model, rng);
  std::vector<FrameForce> forces;
  for (size_t k = model.frames.size() - 1; k > 0 && forces.size() < 3; k -= 3) {
    forces.push_back({static_cast<int>(k), forces.empty() ? ContactType::Surface : ContactType::Point});
  }
  const VectorX f = randomVector(totalDim(forces), rng);
  Matrix6X J(6, model.nv);
  VectorX q_out(model.nq), v_out(model.nv);
  const int frame = static_cast<int>(model.frames.size()) - 1;

  const int nf = totalDim(forces);
  MatrixX dtau_df(model.nv, nf), Jq(model.nv, model.nv);
  VectorX wdq(model.nv), wdv(model.nv), wda(model.nv), wdf(nf);
  Matrix3X d3a(3, model.nv), d3b(3, model.nv), d3c(3, model.nv), d3d(3, model.nv);
  Matrix6X d6a(6, model.nv), d6b(6, model.nv), d6c(6, model.nv), d6d(6, model.nv);
  const VectorX w = randomVector(model.nv, rng);

  const long news_before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  rnea(model, data, s.q, s.v, s.a);
  rnea(model, data, s.q, s.v, s.a, forces, f);
  nonLinearEffects(model, data, s.q, s.v);
  computeGravity(model, data, s.q);
  aba(model, data, s.q, s.v, s.tau);
  aba(model, data, s.q, s.v, s.tau, forces, f);
  crba(model, data, s.q);
  computeMinverse(model, data, s.q);
  forwardKinematics(model, data, s.q, s.v, s.a);
  updateFramePlacements(model, data);
  frameVelocity(model, data, frame, ReferenceFrame::LocalWorldAligned);
  frameClassicalAcceleration(model, data, frame, ReferenceFrame::LocalWorldAligned);
  computeFrameJacobian(model, data, s.q, frame, ReferenceFrame::LocalWorldAligned, J);
  integrate(model, s.q, s.v, q_out);
  difference(model, s.q, q_out, v_out);
  computeRneaDerivatives(model, data, s.q, s.v, s.a);
  computeRneaDerivatives(model, data, s.q, s.v, s.a, forces, f, dtau_df);
  computeAbaDerivatives(model, data, s.q, s.v, s.tau);
  computeAbaDerivatives(model, data, s.q, s.v, s.tau, forces, f, dtau_df);
  computeRneaWorld(model, data, s.q, s.v, s.a);
  computeRneaWorld(model, data, s.q, s.v, s.a, forces, f);
  minvTimes(model, data, s.q, w);
  aba(model, data, s.q, s.v, s.tau);
  minvTimesAfterAba(model, data, w);
  abaVjpAfterAba(model, data, w, wdq, wdv, wda);
  aba(model, data, s.q, s.v, s.tau, forces, f);
  abaVjpAfterAba(model, data, forces, f, w, wdq, wdv, wda, wdf);
  rnea(model, data, s.q, s.v, s.a);
  rneaVjp(model, data, s.v, s.a, w, wdq, wdv, wda);
  rnea(model, data, s.q, s.v, s.a, forces, f);
  worldMotionsFromLocal(model, data);
  rneaVjp(model, data, s.v, s.a, forces, f, w, wdq, wdv, wda, wdf);
  computeKinematicsWorld(model, data, s.q, s.v, s.a);
  framePointDerivatives(model, data, frame, d3a, d3b, d3c, d3d);
  framePointVjp(model, data, frame, Vec3(1.0, 2.0, 3.0), 400.0, 20.0, 1.0, wdq, wdv, wda);
  frameSurfaceDerivatives(model, data, frame, d6a, d6b, d6c, d6d);
  frameSurfaceVjp(model, data, frame, Vec6::Ones(), 400.0, 20.0, 1.0, wdq, wdv, wda);
  dIntegrateDq(model, s.q, s.v, Jq);
  dIntegrateDv(model, s.q, s.v, Jq);
  dDifferenceDq0(model, s.q, q_out, Jq);
  dDifferenceDq1(model, s.q, q_out, Jq);
  dDifferenceDq1InverseTransposeTimes(model, s.q, q_out, w, wdq);
  dDifferenceDq0TransposeTimes(model, s.q, q_out, w, wdq);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load(), news_before) << "operator new was called inside an algorithm";
}

INSTANTIATE_TEST_SUITE_P(Models, NoMalloc, ::testing::ValuesIn(allModelNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace idmpc::test
