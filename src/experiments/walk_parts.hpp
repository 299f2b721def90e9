#pragma once

// The parts of the walk's closed loop (docs/walking.md), apart from the loop that composes
// them (walk_experiment.cpp): the base path and the command, the path's follower, footholds by
// Raibert's heuristic, the plan's margins, and what each period measures (slip, drift, mean
// velocities). Issue 31 moves them into a locomotion layer of their own.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "idmpc/experiments/walk_experiment.hpp"
#include "idmpc/ocp/gait.hpp"
#include "idmpc/ocp/inverse_dynamics_ocp.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/model.hpp"
#include "idmpc/solvers/solver_factory.hpp"

namespace idmpc::experiments::walk_parts {


// The gait's feet order (Gait::standard).
inline const char* const kFeet[4] = {"LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"};

inline Mat3 yawRotation(double yaw) {
  Mat3 R = Mat3::Identity();
  R(0, 0) = R(1, 1) = std::cos(yaw);
  R(1, 0) = std::sin(yaw);
  R(0, 1) = -R(1, 0);
  return R;
}

inline double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The heading (yaw) of a base quaternion q[3..6] = (x, y, z, w).
inline double headingOf(const VectorX& q) {
  const Mat3 R = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// The commanded path of the base (docs/walking.md, "References"): from (x0, y0, yaw0) at t0,
// constant velocity (vx, vy) in the heading frame and yaw rate wz. It is the cost's reference;
// the loop moves its start along the command every period and keeps it near the measured base.
struct BasePath {
  double t0 = 0.0, x0 = 0.0, y0 = 0.0, yaw0 = 0.0;
  double vx = 0.0, vy = 0.0, wz = 0.0, height = 0.48;

  // Position in the plane and heading at t.
  void at(double t, double& x, double& y, double& yaw) const {
    const double dt = t - t0;
    yaw = yaw0 + wz * dt;
    if (std::abs(wz * dt) < 1e-9) {
      x = x0 + (std::cos(yaw0) * vx - std::sin(yaw0) * vy) * dt;
      y = y0 + (std::sin(yaw0) * vx + std::cos(yaw0) * vy) * dt;
      return;
    }
    const double s = std::sin(yaw) - std::sin(yaw0), c = std::cos(yaw) - std::cos(yaw0);
    x = x0 + (vx * s + vy * c) / wz;
    y = y0 + (-vx * c + vy * s) / wz;
  }
};

// The command at t: zero while standing, ramped to the full command over ramp seconds.
inline void commandAt(const WalkSettings& s, double t, double& vx, double& vy, double& wz) {
  const double ramp = 1.0;
  const double k = std::clamp((t - s.stand_time) / ramp, 0.0, 1.0);
  vx = k * s.vx;
  vy = k * s.vy;
  wz = k * s.yaw_rate;
}


inline Vec3 footPosition(const Model& model, Data& data, int c) {
  return data.oMf[model.frameIndex(kFeet[c])].p;
}

// The lowest point of the base box of the MJCF (models/anymal/anymal.xml: centre 0.08 m above
// the base frame, half sizes 0.2655, 0.135, 0.12): below 0 it would touch the floor, which
// the simulation does not model (only the feet collide).
inline double baseBoxBottom(const VectorX& q) {
  const Mat3 R = Quat(q[6], q[3], q[4], q[5]).normalized().toRotationMatrix();
  const Vec3 half(0.2655, 0.135, 0.12);
  const double centre = q[2] + R(2, 2) * 0.08;
  return centre - (R.row(2).cwiseAbs().transpose().cwiseProduct(half)).sum();
}


// Keeps the base path's start on the command and within reach of the measured base, so that
// a push or a lag does not wind up an unbounded reference (docs/walking.md, "The base path").
class PathFollower {
 public:
  explicit PathFollower(double yaw0) : yaw_unwrapped_(yaw0), yaw_prev_(yaw0) {}

  void follow(BasePath& path, double t, const VectorX& q, double vx, double vy, double wz) {
    double x, y, yaw;
    path.at(t, x, y, yaw);
    const double heading = headingOf(q);
    yaw_unwrapped_ += wrapAngle(heading - yaw_prev_);
    yaw_prev_ = heading;
    const Eigen::Vector2d d = Eigen::Vector2d(x, y) - q.head<2>();
    const double reach = 0.15;
    const Eigen::Vector2d dc = d.norm() > reach ? Eigen::Vector2d(d * (reach / d.norm())) : d;
    path.t0 = t;
    path.x0 = q[0] + dc.x();
    path.y0 = q[1] + dc.y();
    path.yaw0 = yaw_unwrapped_ + std::clamp(yaw - yaw_unwrapped_, -0.3, 0.3);
    path.vx = vx;
    path.vy = vy;
    path.wz = wz;
  }
  /// The measured heading, unwrapped.
  double yaw() const { return yaw_unwrapped_; }

 private:
  double yaw_unwrapped_, yaw_prev_;
};

// Footholds by Raibert's heuristic: a foot in stance in a new cycle has landed where it is;
// every foot's next foothold is its hip at the path's pose at touch-down, half a stance ahead
// along the commanded velocity, plus gain times the velocity error (docs/walking.md).
inline void planFootholds(const Model& model, Data& data, const WalkSettings& s, const BasePath& path,
                          const std::array<Vec3, 4>& hip, double t, const Vec3& v_world, GaitPlan& plan) {
  const Gait& gait = plan.gait();
  for (int c = 0; c < 4 && !gait.standing(); ++c) {  // a standing gait keeps its feet
    const int n = gait.cycle(c, t);
    const bool on = gait.stance(c, t);
    if (on && n > plan.landedCycle(c)) plan.land(c, n, footPosition(model, data, c));
    const int n_td = plan.landedCycle(c);  // the swing of this cycle ends at the next landing
    const double t_td = gait.touchdown(c, n_td);
    if (!on && t_td - t < 0.3 * gait.swingDuration()) continue;  // late in the swing: keep it
    double x, y, yaw;
    path.at(t_td, x, y, yaw);
    const Mat3 Ry = yawRotation(yaw);
    const Vec3 r = Ry * hip[static_cast<size_t>(c)];
    Vec3 v_cmd = Ry * Vec3(path.vx, path.vy, 0.0);
    v_cmd += Vec3(-path.wz * r.y(), path.wz * r.x(), 0.0);
    Vec3 p = Vec3(x, y, 0.0) + r + 0.5 * gait.stanceDuration() * v_cmd;
    Vec3 dv = v_world - Ry * Vec3(path.vx, path.vy, 0.0);
    dv.z() = 0.0;
    p += s.raibert_gain * dv;
    plan.setNextFoothold(c, p);
  }
}

// What the plan asks (outside the timed update): the smallest cone and torque margins over
// its stages into the summary; returns the smallest cone margin of stage 0.
inline double recordPlanMargins(const InverseDynamicsOcp& ocp, const MpcSolverStack& newton, double t,
                                const VectorX& q, const VectorX& v, WalkSummary& summary) {
  double cone0 = std::numeric_limits<double>::infinity();
  VectorX x(q.size() + v.size());
  x << q, v;
  newton.problem->evaluate(t, x, newton.newton->horizon(t), newton.newton->solution());
  const StageInequalities& inequalities = ocp.stage().inequalities();
  const InequalityConstraints& terms = inequalities.terms();
  for (int i = 0; i < ocp.N(); ++i) {
    const VectorX& g = newton.problem->inequalityValues(i);
    int r = 0;
    for (size_t k = 0; k < terms.size(); ++k) {
      const int dim = terms[k]->dim(), contact = inequalities.termContact(k);
      if (contact < 0 || ocp.contactSchedule().active(i, contact)) {  // dropped rows read 1
        const double m = g.segment(r, dim).minCoeff();
        if (terms[k]->forceSlot() >= 0) {
          summary.min_plan_contact_margin = std::min(summary.min_plan_contact_margin, m);
          if (i == 0) cone0 = std::min(cone0, m);
        } else {
          summary.min_plan_torque_margin = std::min(summary.min_plan_torque_margin, m);
        }
      }
      r += dim;
    }
  }
  return cone0;
}

// The slip of each stance phase of each foot: its largest horizontal distance from where it
// landed, measured from the first period its foot is down while the gait holds it in stance.
class SlipMeter {
 public:
  void update(int c, double t, bool stance, int cycle, int landed_cycle, const Vec3& p, double ground,
              WalkSummary& summary) {
    const size_t k = static_cast<size_t>(c);
    if (!stance || cycle != cycle_[k]) close(c, t, summary);
    if (stance && cycle_[k] < 0 && p.z() < ground + 0.01 && cycle == landed_cycle && cycle != cycle_[k]) {
      cycle_[k] = cycle;
      origin_[k] = p;
      start_[k] = t;
      max_[k] = 0.0;
    }
    if (cycle_[k] >= 0) max_[k] = std::max(max_[k], (p - origin_[k]).head<2>().norm());
  }
  void close(int c, double t_end, WalkSummary& summary) {
    const size_t k = static_cast<size_t>(c);
    if (cycle_[k] < 0) return;
    summary.slips.push_back({c, start_[k], t_end, max_[k]});
    summary.max_slip_m = std::max(summary.max_slip_m, max_[k]);
    cycle_[k] = -1;
  }

 private:
  std::array<int, 4> cycle_{-1, -1, -1, -1};
  std::array<Vec3, 4> origin_;
  std::array<double, 4> start_{}, max_{};
};

// The lateral drift: the base's distance across the commanded path from the start (the ramped
// command integrated, without the loop's corrections), or from the start for a turn on the spot.
class DriftMeter {
 public:
  explicit DriftMeter(const VectorX& q0) : x_(q0[0]), y_(q0[1]), yaw_(headingOf(q0)) {}

  double update(const WalkSettings& s, const VectorX& q, double vx, double vy, double wz) {
    const Eigen::Vector2d d = q.head<2>() - Eigen::Vector2d(x_, y_);
    const Eigen::Vector2d dir = yawRotation(yaw_).topLeftCorner<2, 2>() * Eigen::Vector2d(s.vx, s.vy);
    const double across = dir.norm() > 0.0 ? std::abs(dir.x() * d.y() - dir.y() * d.x()) / dir.norm() : d.norm();
    const Eigen::Vector2d step = yawRotation(yaw_).topLeftCorner<2, 2>() * Eigen::Vector2d(vx, vy);
    x_ += s.sampling_period * step.x();
    y_ += s.sampling_period * step.y();
    yaw_ += s.sampling_period * wz;
    return across;
  }

 private:
  double x_, y_, yaw_;
};

// The mean velocities (heading frame) and yaw rate over the last half of the run.
struct VelocityMean {
  double vx = 0.0, vy = 0.0, wz = 0.0;
  int n = 0;
  void add(const WalkRow& row) {
    vx += row.v_heading.x();
    vy += row.v_heading.y();
    wz += row.yaw_rate;
    ++n;
  }
};

}  // namespace idmpc::experiments::walk_parts
