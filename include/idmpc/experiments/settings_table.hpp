#pragma once

// Each setting of an experiment declared once (docs/experiments.md, "Settings"): its key (in a
// YAML file and in summary.json), its command-line flag, its name in messages, its help, the
// field it sets and its range. The command line and the YAML reader (apps/options.hpp),
// validate() and the summary writer all read the one table, so adding a setting is one line:
//
//   {"raibert_gain", "--raibert-gain", "the Raibert gain", "foothold += gain (v - v_cmd) [s]",
//    field(&WalkSettings::raibert_gain), in(0.0, 10.0)},
//
// What relates two settings (a minimum below a reference, a period above another) stays in
// validate(), beside the table's checks.

#include <functional>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "idmpc/error.hpp"

namespace idmpc::experiments {

/// The values a setting may take: finite and lo <= x <= hi (lo < x with lo_open). Integers
/// and the entries of lists are checked the same way. `any` leaves a field unchecked (a
/// string, a choice, a flag).
struct SettingRange {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool any = true;
};
/// [lo, hi].
inline SettingRange in(double lo, double hi) { return {lo, hi, false, false}; }
/// (lo, hi].
inline SettingRange above(double lo, double hi) { return {lo, hi, true, false}; }

/// A setting that is one of a few names, stored as the experiment's enum: read and written as
/// its name.
template <class S>
struct SettingChoice {
  std::function<std::string(const S&)> get;
  std::function<void(S&, const std::string&)> set;  ///< throws idmpc::Error for another name
};

template <class S>
using SettingAccess = std::variant<std::function<int&(S&)>, std::function<double&(S&)>, std::function<bool&(S&)>,
                                   std::function<std::string&(S&)>, std::function<std::vector<int>&(S&)>,
                                   std::function<std::vector<double>&(S&)>, SettingChoice<S>>;

template <class S>
struct Setting {
  const char* key;   ///< YAML and summary.json key ("raibert_gain")
  const char* flag;  ///< command-line option ("--raibert-gain")
  const char* name;  ///< in messages ("the Raibert gain")
  const char* help;  ///< the option's help
  SettingAccess<S> access;
  SettingRange range = {};
};

/// The field `member` of S (or of its part `outer`), for Setting::access.
template <class S, class T>
std::function<T&(S&)> field(T S::*member) {
  return [member](S& s) -> T& { return s.*member; };
}
template <class S, class P, class T>
std::function<T&(S&)> field(P S::*outer, T P::*member) {
  return [outer, member](S& s) -> T& { return (s.*outer).*member; };
}
/// An enum field of S by its names (`name_of` and `parse`, e.g. gaitKindName, parseGaitKind).
template <class S, class E>
SettingChoice<S> choice(E S::*member, const char* (*name_of)(E), E (*parse)(const std::string&)) {
  return {[member, name_of](const S& s) { return std::string(name_of(s.*member)); },
          [member, parse](S& s, const std::string& text) { s.*member = parse(text); }};
}

/// A bool field of S read as one of two names ("vjp" for true, "matrix" for false, say).
template <class S>
SettingChoice<S> namedFlag(bool S::*member, const char* key, const char* yes, const char* no) {
  return {[member, yes, no](const S& s) { return std::string(s.*member ? yes : no); },
          [member, key, yes, no](S& s, const std::string& text) {
            if (text != yes && text != no) fail(key, " must be ", yes, " or ", no, ", got '", text, "'");
            s.*member = text == yes;
          }};
}

template <class S>
using SettingsTable = std::vector<Setting<S>>;

/// Checks every setting of `table` in `s` against its range: an idmpc::Error naming the
/// experiment, the setting and its flag, the range and the value, e.g. "walk: the Raibert gain
/// (--raibert-gain) must be finite and in [0, 10], got 12".
template <class S>
void checkSettings(const char* experiment, const SettingsTable<S>& table, const S& s);

/// Calls visit(setting, value) for each setting, value a const int&, double&, bool&,
/// std::string&, std::vector<int>& or std::vector<double>& (a choice as its name, a string).
template <class S, class Visit>
void forEachValue(const SettingsTable<S>& table, const S& s, Visit&& visit) {
  S& mutable_s = const_cast<S&>(s);  // the accessors give references; nothing is written
  for (const Setting<S>& setting : table) {
    std::visit(
        [&](const auto& access) {
          using A = std::decay_t<decltype(access)>;
          if constexpr (std::is_same_v<A, SettingChoice<S>>) {
            const std::string name = access.get(s);
            visit(setting, name);
          } else {
            visit(setting, static_cast<const std::decay_t<decltype(access(mutable_s))>&>(access(mutable_s)));
          }
        },
        setting.access);
  }
}

namespace detail {
void checkSettingValue(const char* experiment, const char* name, const char* flag, double x, const SettingRange& r);
}  // namespace detail

template <class S>
void checkSettings(const char* experiment, const SettingsTable<S>& table, const S& s) {
  forEachValue(table, s, [&](const Setting<S>& setting, const auto& value) {
    using V = std::decay_t<decltype(value)>;
    if (setting.range.any) return;
    if constexpr (std::is_same_v<V, int> || std::is_same_v<V, double>) {
      detail::checkSettingValue(experiment, setting.name, setting.flag, static_cast<double>(value), setting.range);
    } else if constexpr (std::is_same_v<V, std::vector<int>> || std::is_same_v<V, std::vector<double>>) {
      for (const auto& x : value) {
        detail::checkSettingValue(experiment, setting.name, setting.flag, static_cast<double>(x), setting.range);
      }
    }
  });
}

}  // namespace idmpc::experiments
