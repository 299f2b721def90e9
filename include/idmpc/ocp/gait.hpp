#pragma once

// Gaits as contact schedules (docs/walking.md). A gait is periodic: foot c is at phase
// phi_c(t) = (t - t_start) / period + offset_c; in each cycle n it stands for
// phi in [n, n + duty) and swings for [n + duty, n + 1), landing at n + 1. Before t_start
// every foot stands. From the time of an update the gait fills each stage of the horizon with
// its stance feet and their references (GaitPlan::fill), and a swing foot follows a curve from
// where it lifted off to its foothold (GaitPlan::footReference). Nothing here allocates after
// construction.

#include <string>
#include <vector>

#include "idmpc/ocp/contact_schedule.hpp"
#include "idmpc/spatial/fwd.hpp"

namespace idmpc {

enum class GaitKind { Stand, Trot, Pace, Crawl };
const char* gaitKindName(GaitKind k);
/// "stand", "trot", "pace" or "crawl"; anything else is an idmpc::Error.
GaitKind parseGaitKind(const std::string& s);

struct Gait {
  double period = 0.5;
  double duty = 0.6;             // the stance fraction of a cycle, in (0, 1]
  std::vector<double> offsets;   // per foot, in [0, 1)
  double t_start = 0.0;

  /// A quadruped's gait with feet ordered LF, LH, RF, RH: trot (diagonal pairs, period 0.5 s,
  /// duty 0.6), pace (lateral pairs, 0.5 s, 0.6), crawl (one foot at a time, lift-offs RH,
  /// RF, LH, LF; 1.2 s, 0.8) or stand (duty 1). period or duty <= 0 keep the gait's own.
  static Gait standard(GaitKind kind, double t_start, double period = 0.0, double duty = 0.0);

  int numFeet() const { return static_cast<int>(offsets.size()); }
  /// idmpc::Error naming what is wrong (period, duty, offsets).
  void check() const;
  /// The foot's cycle index n at t (0 for a standing gait) and whether it stands there.
  int cycle(int foot, double t) const;
  bool stance(int foot, double t) const;
  /// Lift-off and touch-down times of cycle n of a foot.
  double liftoff(int foot, int n) const;
  double touchdown(int foot, int n) const;
  double stanceDuration() const { return duty * period; }
  double swingDuration() const { return (1.0 - duty) * period; }
  bool standing() const { return duty >= 1.0; }
};

/// Where each foot is planned to be: the foothold it stands on (of the cycle it landed in) and
/// the next one, and the swing curve between them. The controller sets the footholds between
/// updates (land, setNextFoothold); fill and footReference read them during an update.
class GaitPlan {
 public:
  /// `feet`: where each foot stands at the start (the gait's feet order); ground_height: the
  /// feet frames' height when standing on flat ground; apex: the swing curve's height above it.
  GaitPlan(Gait gait, const std::vector<Vec3>& feet, double ground_height, double apex);

  const Gait& gait() const { return gait_; }
  int numFeet() const { return gait_.numFeet(); }
  double groundHeight() const { return ground_; }
  /// The foothold foot c stands on, the cycle it landed in, and its next foothold.
  const Vec3& foothold(int c) const { return hold_[static_cast<size_t>(c)]; }
  int landedCycle(int c) const { return landed_[static_cast<size_t>(c)]; }
  const Vec3& nextFoothold(int c) const { return next_[static_cast<size_t>(c)]; }

  /// Foot c landed in cycle n at p (its height is set to the ground's).
  void land(int c, int n, const Vec3& p);
  void setNextFoothold(int c, const Vec3& p);

  /// The foot's reference at t: its foothold while it stands in the cycle it landed in, the
  /// next foothold in a later stance, and during the swing between them, s in [0, 1],
  ///   p(s) = p0 + (3 r^2 - 2 r^3) (p1 - p0) + c s^2 (1 - s)^3 e_z,  r = min(1, s / 0.8),
  /// c = apex / ((2/5)^2 (3/5)^3): it starts and ends at rest, peaks at the apex at s = 2/5,
  /// ends its horizontal motion at s = 0.8 and descends slowly to the ground (docs/walking.md).
  /// vel: its time derivative, if not null.
  void footReference(int c, double t, Vec3& p, Vec3* vel = nullptr) const;

  /// Stage i of `schedule` (time t + i dtau) gets the stance feet of the gait at its time
  /// and their footReference; touch-down constraints on (docs/walking.md). The schedule's
  /// contacts are the gait's feet, in order.
  void fill(double t, double dtau, ContactSchedule& schedule) const;

 private:
  Gait gait_;
  double ground_, apex_;
  std::vector<Vec3> hold_, next_;
  std::vector<int> landed_;
};

}  // namespace idmpc
