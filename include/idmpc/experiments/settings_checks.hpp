#pragma once

// Every numeric setting of the experiments is checked before anything runs or is written:
// finite, in range and consistent (a duration of inf or a period of 1e-12 would try to
// reserve an impossible log; a zero duration would report a run that never ran). Each
// throws idmpc::Error naming the experiment, the setting and the value.

#include <string>

namespace idmpc::experiments {

struct SwingUpSettings;
struct SweepSettings;
struct TwistSettings;
struct WalkSettings;

void validate(const SwingUpSettings& s);
void validate(const SweepSettings& s);
void validate(const TwistSettings& s);
void validate(const WalkSettings& s);  // also declared in walk_experiment.hpp

namespace checks {
/// finite and lo < x <= hi (lo_open) or lo <= x <= hi.
void range(const char* experiment, const char* name, double x, double lo, double hi,
           bool lo_open);
void count(const char* experiment, const char* name, long long x, long long lo, long long hi);
/// The closed loop: sampling period in (0, 1] s, duration in (0, 1e6] s and at most 1e7
/// control periods; the horizon: N, kmax, Tf, alpha, h.
void loop(const char* experiment, double duration, double sampling_period);
void horizon(const char* experiment, int N, int kmax, double Tf, double alpha, double h);
}  // namespace checks

}  // namespace idmpc::experiments
