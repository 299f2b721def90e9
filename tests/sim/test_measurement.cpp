// The measurement model: a delay line of exactly k control periods, seeded Gaussian noise
// with the configured standard deviations, drawn in the tangent space so a free-flyer's
// quaternion stays unit, and clear errors for bad settings.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/sim/measurement.hpp"
#include "support/random_state.hpp"

namespace idmpc::test {
namespace {

TEST(Measurement, DelayLineReturnsTheStateKPeriodsOld) {
  const Model model = loadModel("anymal");
  std::mt19937 rng(5);
  std::vector<State> states;
  for (int k = 0; k < 12; ++k) states.push_back(randomState(model, rng));
  for (const int delay : {0, 1, 4}) {
    MeasurementSettings ms;
    ms.delay_periods = delay;
    Measurement sensor(model, ms);
    EXPECT_EQ(sensor.perfect(), delay == 0);
    VectorX q, v;
    for (int k = 0; k < 12; ++k) {
      sensor.measure(states[k].q, states[k].v, q, v);
      const int old = std::max(0, k - delay);  // the oldest recorded until the line is full
      EXPECT_EQ(q, states[old].q) << "delay " << delay << ", period " << k;
      EXPECT_EQ(v, states[old].v);
    }
  }
}

TEST(Measurement, NoiseHasTheConfiguredSpreadOnTheManifold) {
  const Model model = loadModel("anymal");
  MeasurementSettings ms;
  ms.sigma_angle = 1e-3;
  ms.sigma_position = 2e-3;
  ms.sigma_velocity = 1e-2;
  ms.seed = 7;
  Measurement sensor(model, ms);
  std::mt19937 rng(6);
  const State s = randomState(model, rng);
  const int n = 4000;
  VectorX sum = VectorX::Zero(model.nv), sum_sq = VectorX::Zero(model.nv);
  VectorX vsum = VectorX::Zero(model.nv), vsum_sq = VectorX::Zero(model.nv);
  VectorX q, v, first_q;
  for (int k = 0; k < n; ++k) {
    sensor.measure(s.q, s.v, q, v);
    if (k == 0) first_q = q;
    ASSERT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-12);  // the quaternion stays unit
    const VectorX dq = difference(model, s.q, q);
    sum += dq;
    sum_sq += dq.cwiseAbs2();
    vsum += v - s.v;
    vsum_sq += (v - s.v).cwiseAbs2();
  }
  for (int k = 0; k < model.nv; ++k) {
    const double sigma = k < 3 ? ms.sigma_position : ms.sigma_angle;
    const double sd = std::sqrt(sum_sq[k] / n);
    EXPECT_NEAR(sd, sigma, 0.06 * sigma) << "q tangent entry " << k;
    EXPECT_NEAR(sum[k] / n, 0.0, 5.0 * sigma / std::sqrt(n)) << k;
    EXPECT_NEAR(std::sqrt(vsum_sq[k] / n), ms.sigma_velocity, 0.06 * ms.sigma_velocity) << k;
  }
  // Seeded: a reset replays the same noise.
  sensor.reset();
  sensor.measure(s.q, s.v, q, v);
  EXPECT_EQ(q, first_q);
}

TEST(Measurement, BadSettingsAndSizesAreErrors) {
  const Model model = loadModel("anymal");
  MeasurementSettings ms;
  ms.sigma_angle = -1e-3;
  EXPECT_THROW(Measurement(model, ms), Error);
  ms.sigma_angle = std::nan("");
  EXPECT_THROW(Measurement(model, ms), Error);
  ms = MeasurementSettings{};
  ms.delay_periods = -1;
  EXPECT_THROW(Measurement(model, ms), Error);
  Measurement sensor(model, MeasurementSettings{});
  VectorX q, v;
  EXPECT_THROW(sensor.measure(VectorX::Zero(3), VectorX::Zero(model.nv), q, v), Error);
}

}  // namespace
}  // namespace idmpc::test
