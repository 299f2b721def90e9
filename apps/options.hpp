#pragma once

// Every option of a command declared once, for the command line and for a YAML file at the
// same time: the flag, the YAML key, the field it sets and the help. A YAML file (--config)
// sets the fields whose options the command line did not give; command-line values win.
//
// A config file is one YAML document holding one map of distinct scalar keys to scalar
// values, at most kMaxConfigBytes long; anything else is an idmpc::Error naming the file, the
// key and the line (docs/layers.md, "Checks").

#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "idmpc/experiments/settings_table.hpp"

namespace idmpc::apps {

/// True for a decimal integer as the program reads one: an optional sign and digits with no
/// leading zero ("12", "-3", "0"; not "010", which C and YAML 1.1 read as octal 8, nor "0x10"
/// or "1e3"). README, "Option values".
bool isDecimalInteger(const std::string& text);

/// Refuses an empty value: CLI11 converts '' to 0 (README, "Option values"). Every option of
/// the program carries it.
CLI::Validator nonEmptyValue();

/// Refuses an integer that isDecimalInteger does not accept. Every integer option carries it.
CLI::Validator decimalIntegerValue();

class OptionTable {
 public:
  /// Config files longer than this are refused before they are parsed.
  static constexpr std::size_t kMaxConfigBytes = 256 * 1024;
  /// A list value holds at most this many entries.
  static constexpr std::size_t kMaxListLength = 1000;

  /// `command` names the command in error messages ("swingup").
  OptionTable(CLI::App* cmd, std::string command);

  /// Declares `flag` (e.g. "--dt") with YAML key `key` (e.g. "sampling_period") for `field`.
  template <class T>
  CLI::Option* add(const std::string& flag, const std::string& key, T& field,
                   const std::string& help) {
    static_assert(std::is_same_v<T, int> || std::is_same_v<T, double> ||
                      std::is_same_v<T, bool> || std::is_same_v<T, std::string> ||
                      std::is_same_v<T, std::vector<int>> ||
                      std::is_same_v<T, std::vector<double>>,
                  "OptionTable: options are int, double, bool, std::string or a vector of "
                  "int or double");
    CLI::Option* opt = cmd_->add_option(flag, field, help)->capture_default_str();
    constexpr bool list = std::is_same_v<T, std::vector<int>> || std::is_same_v<T, std::vector<double>>;
    constexpr bool integer = std::is_same_v<T, int> || std::is_same_v<T, std::vector<int>>;
    opt->check(nonEmptyValue());
    if constexpr (integer) opt->check(decimalIntegerValue());
    declare(key, {opt, typeName<T>(), list, integer, [&field](const YAML::Node& n, bool assign) {
                   // Converted (and so checked) even when the command line wins.
                   T value;
                   if constexpr (list) {
                     if (n.IsScalar()) {
                       value = {n.as<typename T::value_type>()};
                     } else {
                       for (const YAML::Node& item : n) value.push_back(item.as<typename T::value_type>());
                     }
                   } else {
                     value = n.as<T>();
                   }
                   if (assign) field = value;
                 }});
    return opt;
  }

  /// Declares every setting of an experiment's table (experiments/settings_table.hpp) for the
  /// fields of `s`, which must outlive the table. A choice is read as its name and set when
  /// applyConfig() runs (a wrong name is the experiment's idmpc::Error then).
  template <class S>
  void addSettings(const experiments::SettingsTable<S>& table, S& s) {
    for (const experiments::Setting<S>& setting : table) {
      std::visit(
          [&](const auto& access) {
            using A = std::decay_t<decltype(access)>;
            if constexpr (std::is_same_v<A, experiments::SettingChoice<S>>) {
              std::string& text = choices_.emplace_back(access.get(s));
              add(setting.flag, setting.key, text, setting.help);
              finishers_.push_back([&s, &text, set = access.set] { set(s, text); });
            } else {
              add(setting.flag, setting.key, access(s), setting.help);
            }
          },
          setting.access);
    }
  }

  /// Applies the --config file, if one was given, then sets the choices of addSettings.
  /// Throws idmpc::Error for an unreadable or oversized file and for everything
  /// applyConfigText refuses.
  void applyConfig() const;

  /// Applies config text; `source` names it in messages (the file name). Throws idmpc::Error
  /// for a YAML syntax error, more than one document, a top level that is not a map, a key
  /// that is not a scalar, a duplicated or unknown key, a value that is missing, a sequence or
  /// a map (for a list option: anything but a flat sequence of at most kMaxListLength
  /// scalars, or one scalar), an empty value (''), an integer that is not decimal
  /// (isDecimalInteger: `N: 010` is refused, not read as octal 8), and a value of the wrong
  /// type.
  void applyConfigText(const std::string& text, const std::string& source) const;

 private:
  struct Entry {
    CLI::Option* option = nullptr;
    const char* type = "";  // "an integer", ... for messages
    bool list = false;      // a sequence of scalars (or one scalar) is expected
    bool integer = false;   // int or a list of int: each scalar must be isDecimalInteger
    std::function<void(const YAML::Node&, bool)> set;
  };
  template <class T>
  static const char* typeName() {
    if constexpr (std::is_same_v<T, int>) return "an integer";
    if constexpr (std::is_same_v<T, double>) return "a number";
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_same_v<T, std::vector<int>>) return "a list of integers";
    if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
    return "a string";
  }
  void declare(const std::string& key, Entry entry);
  void applyEntry(const YAML::Node& key, const YAML::Node& value, const std::string& source) const;

  CLI::App* cmd_;
  std::string command_;
  std::string config_;
  std::map<std::string, Entry> entries_;
  std::deque<std::string> choices_;  // the text of each choice option (stable references)
  std::vector<std::function<void()>> finishers_;
};

}  // namespace idmpc::apps
