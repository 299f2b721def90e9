#pragma once

// Every numeric setting of the experiments is checked before anything runs or is written:
// finite, in range and consistent (a duration of inf or a period of 1e-12 would try to
// reserve an impossible log; a duration shorter than one period would report a run that
// never ran). Each
// throws idmpc::Error naming the experiment, the setting and the value.

#include <iosfwd>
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

/// A request of more threads than the machine has cores is lowered to the cores where the
/// worker team is built (teamSize in util/parallel_for.hpp; docs/layers.md, "Threads"). This
/// writes the one-line note of it on `out` (nothing for null), once per process:
/// "idmpc: note: --threads 8 lowered to 2, the machine's cores".
void noteLoweredThreads(int threads, std::ostream* out);

namespace checks {
/// finite and lo < x <= hi (lo_open) or lo <= x <= hi.
void range(const char* experiment, const char* name, double x, double lo, double hi,
           bool lo_open);
void count(const char* experiment, const char* name, long long x, long long lo, long long hi);
/// The closed loop: sampling period in (0, 1] s, duration in (0, 1e6] s, at least one and at
/// most 1e7 control periods. The names are the settings as messages give them, with their
/// options.
void loop(const char* experiment, double duration, double sampling_period,
          const char* duration_name = "the duration (--duration)",
          const char* period_name = "the sampling period (--dt)");
}  // namespace checks

}  // namespace idmpc::experiments
