#include "idmpc/sim/measurement.hpp"

#include <cmath>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {

Measurement::Measurement(const Model& model, MeasurementSettings settings)
    : model_(model), settings_(settings), noise_q_(VectorX::Zero(model.nv)) {
  const auto check = [](const char* name, double value) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      fail("Measurement: ", name, " must be finite and >= 0, got ", value);
    }
  };
  check("sigma_angle", settings.sigma_angle);
  check("sigma_position", settings.sigma_position);
  check("sigma_velocity", settings.sigma_velocity);
  if (settings.delay_periods < 0 || settings.delay_periods > 1000) {
    fail("Measurement: the delay must be 0 .. 1000 control periods, got ",
         settings.delay_periods);
  }
  if (model.nbodies > 1 && model.joints[1].kind == JointKind::FreeFlyer) position_dofs_ = 3;
  reset();
}

bool Measurement::perfect() const {
  return settings_.delay_periods == 0 && settings_.sigma_angle == 0.0 &&
         settings_.sigma_position == 0.0 && settings_.sigma_velocity == 0.0;
}

void Measurement::reset() {
  rng_.seed(settings_.seed);
  normal_.reset();
  q_line_.clear();
  v_line_.clear();
}

void Measurement::measure(const VectorX& q, const VectorX& v, VectorX& q_meas, VectorX& v_meas) {
  if (q.size() != model_.nq || v.size() != model_.nv) {
    fail("Measurement::measure: need q of size ", model_.nq, " and v of size ", model_.nv,
         ", got ", q.size(), " and ", v.size());
  }
  q_line_.push_back(q);
  v_line_.push_back(v);
  if (static_cast<int>(q_line_.size()) > settings_.delay_periods + 1) {
    q_line_.pop_front();
    v_line_.pop_front();
  }
  const VectorX& q_old = q_line_.front();
  const VectorX& v_old = v_line_.front();
  if (settings_.sigma_angle == 0.0 && settings_.sigma_position == 0.0) {
    q_meas = q_old;  // exactly, not through integrate's rounding
  } else {
    for (int k = 0; k < model_.nv; ++k) {
      const double sigma = k < position_dofs_ ? settings_.sigma_position : settings_.sigma_angle;
      noise_q_[k] = sigma * normal_(rng_);
    }
    q_meas.resize(model_.nq);
    integrate(model_, q_old, noise_q_, q_meas);
  }
  v_meas = v_old;
  if (settings_.sigma_velocity > 0.0) {
    for (int k = 0; k < model_.nv; ++k) v_meas[k] += settings_.sigma_velocity * normal_(rng_);
  }
}

}  // namespace idmpc
