#pragma once

// What a controller measures of a plant: the true state, k control periods old, with seeded
// Gaussian noise. Configuration noise is drawn in the tangent space and applied with
// integrate (docs/conventions.md), so a free-flyer's orientation stays a unit quaternion:
//   q_meas = q (+) n,  n = [n_p (base position, sigma_position), n_r (base rotation and every
//                           joint angle, sigma_angle)],
//   v_meas = v + n_v   (every velocity entry, sigma_velocity).

#include <deque>
#include <random>

#include "idmpc/rbd/model.hpp"

namespace idmpc {

struct MeasurementSettings {
  int delay_periods = 0;        ///< the measurement is this many control periods old
  double sigma_angle = 0.0;     ///< rad: joint angles and the base's rotation
  double sigma_position = 0.0;  ///< m: the base's position (a free-flyer's first three)
  double sigma_velocity = 0.0;  ///< rad/s or m/s: every velocity entry
  unsigned seed = 1;
};

class Measurement {
 public:
  /// Throws idmpc::Error for a negative or non-finite setting or a delay above 1000 periods.
  Measurement(const Model& model, MeasurementSettings settings);

  /// Forgets the delay line and restarts the noise from the seed.
  void reset();
  /// Records the true state of this control period and writes the measured one. Until the
  /// delay line has filled, the oldest recorded state is returned.
  void measure(const VectorX& q, const VectorX& v, VectorX& q_meas, VectorX& v_meas);

  const MeasurementSettings& settings() const { return settings_; }
  bool perfect() const;

 private:
  const Model& model_;
  MeasurementSettings settings_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<VectorX> q_line_, v_line_;
  VectorX noise_q_;
  int position_dofs_ = 0;  // 3 for a free-flyer root, else 0
};

}  // namespace idmpc
