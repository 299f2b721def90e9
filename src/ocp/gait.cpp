#include "idmpc/ocp/gait.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "idmpc/error.hpp"

namespace idmpc {

const char* gaitKindName(GaitKind k) {
  switch (k) {
    case GaitKind::Stand: return "stand";
    case GaitKind::Trot: return "trot";
    case GaitKind::Pace: return "pace";
    case GaitKind::Crawl: return "crawl";
  }
  return "?";
}

GaitKind parseGaitKind(const std::string& s) {
  for (GaitKind k : {GaitKind::Stand, GaitKind::Trot, GaitKind::Pace, GaitKind::Crawl}) {
    if (s == gaitKindName(k)) return k;
  }
  fail("unknown gait '", s, "' (stand, trot, pace or crawl)");
}

// Feet LF, LH, RF, RH. Each foot's cycle starts with its stance; the offsets put every foot in
// stance at t_start, so that the gait begins from four feet on the ground.
Gait Gait::standard(GaitKind kind, double t_start, double period, double duty) {
  Gait g;
  g.t_start = t_start;
  switch (kind) {
    case GaitKind::Stand: g = {1.0, 1.0, {0.0, 0.0, 0.0, 0.0}, t_start}; break;
    case GaitKind::Trot: g = {0.5, 0.6, {0.0, 0.5, 0.5, 0.0}, t_start}; break;  // LF+RH, LH+RF
    case GaitKind::Pace: g = {0.5, 0.6, {0.0, 0.0, 0.5, 0.5}, t_start}; break;  // LF+LH, RF+RH
    // Foot c lifts off at (duty - offset_c) periods after t_start, modulo one: RH at 0.05,
    // RF at 0.3, LH at 0.55, LF at 0.8, a lateral-sequence walk with three feet always down.
    case GaitKind::Crawl: g = {1.2, 0.8, {0.0, 0.25, 0.5, 0.75}, t_start}; break;
  }
  if (kind != GaitKind::Stand) {
    if (period > 0.0) g.period = period;
    if (duty > 0.0) g.duty = duty;
  }
  g.check();
  return g;
}

void Gait::check() const {
  if (!(period > 0.0) || !std::isfinite(period)) fail("Gait: the period must be positive, got ", period);
  if (!(duty > 0.0 && duty <= 1.0)) fail("Gait: the duty factor must be in (0, 1], got ", duty);
  if (offsets.empty()) fail("Gait: no feet");
  for (double o : offsets) {
    if (!(o >= 0.0 && o < 1.0)) fail("Gait: a phase offset must be in [0, 1), got ", o);
  }
  if (!std::isfinite(t_start)) fail("Gait: t_start must be finite, got ", t_start);
}

namespace {

// The swing's horizontal motion ends at this fraction of it: the rest is a vertical descent.
constexpr double kHorizontal = 0.8;

// The phase of foot c at t (before t_start: the phase at t_start).
double phaseOf(const Gait& g, int foot, double t) {
  const double tt = t < g.t_start ? g.t_start : t;
  return (tt - g.t_start) / g.period + g.offsets.at(static_cast<size_t>(foot));
}

}  // namespace

// Before t_start the phase is held at its value there (phaseOf). A foot whose offset is at
// least the duty factor would start in its swing; the standard gaits have none. A standing
// gait has one endless stance: cycle 0.
int Gait::cycle(int foot, double t) const {
  if (standing()) return 0;
  return static_cast<int>(std::floor(phaseOf(*this, foot, t)));
}

bool Gait::stance(int foot, double t) const {
  if (standing() || t < t_start) return true;
  const double phi = phaseOf(*this, foot, t);
  return phi - std::floor(phi) < duty;
}

double Gait::liftoff(int foot, int n) const {
  return t_start + (n + duty - offsets.at(static_cast<size_t>(foot))) * period;
}

double Gait::touchdown(int foot, int n) const {
  return t_start + (n + 1 - offsets.at(static_cast<size_t>(foot))) * period;
}

GaitPlan::GaitPlan(Gait gait, const std::vector<Vec3>& feet, double ground_height, double apex)
    : gait_(std::move(gait)), ground_(ground_height), apex_(apex) {
  gait_.check();
  if (static_cast<int>(feet.size()) != gait_.numFeet()) {
    fail("GaitPlan: ", feet.size(), " feet given for a gait of ", gait_.numFeet());
  }
  if (!std::isfinite(ground_height)) fail("GaitPlan: the ground height must be finite");
  if (!(apex >= 0.0) || !std::isfinite(apex)) fail("GaitPlan: the swing apex must be >= 0, got ", apex);
  hold_ = feet;
  next_ = feet;
  for (int c = 0; c < gait_.numFeet(); ++c) {
    hold_[static_cast<size_t>(c)].z() = ground_;
    next_[static_cast<size_t>(c)].z() = ground_;
    landed_.push_back(gait_.cycle(c, gait_.t_start));
  }
}

void GaitPlan::land(int c, int n, const Vec3& p) {
  if (c < 0 || c >= numFeet()) fail("GaitPlan: foot index ", c, " out of range");
  hold_[static_cast<size_t>(c)] = Vec3(p.x(), p.y(), ground_);
  landed_[static_cast<size_t>(c)] = n;
}

void GaitPlan::setNextFoothold(int c, const Vec3& p) {
  if (c < 0 || c >= numFeet()) fail("GaitPlan: foot index ", c, " out of range");
  next_[static_cast<size_t>(c)] = Vec3(p.x(), p.y(), ground_);
}

void GaitPlan::footReference(int c, double t, Vec3& p, Vec3* vel) const {
  const size_t k = static_cast<size_t>(c);
  if (vel) vel->setZero();
  const int n = gait_.cycle(c, t);
  if (gait_.stance(c, t)) {
    p = n <= landed_[k] ? hold_[k] : next_[k];
    return;
  }
  if (n > landed_[k]) {  // a swing after the next landing: beyond what is planned
    p = next_[k];
    return;
  }
  const double t0 = gait_.liftoff(c, n), t1 = gait_.touchdown(c, n), T = t1 - t0;
  const double s = std::clamp((t - t0) / T, 0.0, 1.0);
  // Horizontal: a smooth step over the first kHorizontal of the swing; vertical: the apex at
  // s = 2/5, c s^2 (1 - s)^3 with c = apex / ((2/5)^2 (3/5)^3).
  const double sh = std::min(1.0, s / kHorizontal);
  const double c3 = apex_ * 3125.0 / 108.0;
  const Vec3 d = next_[k] - hold_[k];
  p = hold_[k] + (3.0 * sh * sh - 2.0 * sh * sh * sh) * d;
  p.z() += c3 * s * s * (1.0 - s) * (1.0 - s) * (1.0 - s);
  if (vel) {
    *vel = (sh < 1.0 ? 6.0 * sh * (1.0 - sh) / (kHorizontal * T) : 0.0) * d;
    vel->z() += c3 * s * (1.0 - s) * (1.0 - s) * (2.0 - 5.0 * s) / T;
  }
}

void GaitPlan::fill(double t, double dtau, ContactSchedule& schedule) const {
  if (schedule.numContacts() != numFeet()) {
    fail("GaitPlan::fill: the schedule has ", schedule.numContacts(), " contacts, the gait ", numFeet(), " feet");
  }
  if (!(dtau > 0.0)) fail("GaitPlan::fill: dtau must be positive, got ", dtau);
  schedule.setTouchdownConstraints(true);
  Vec3 p;
  for (int i = 0; i < schedule.numStages(); ++i) {
    const double ti = t + i * dtau;
    for (int c = 0; c < numFeet(); ++c) {
      const bool on = gait_.stance(c, ti);
      schedule.setActive(i, c, on);
      if (on) {
        footReference(c, ti, p);
        schedule.setPointReference(i, c, p);
      }
    }
  }
}

}  // namespace idmpc
