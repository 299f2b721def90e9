#pragma once

// Every option of a command declared once, for the command line and for a YAML file at the
// same time: the flag, the YAML key, the field it sets and the help. A YAML file (--config)
// sets the fields whose options the command line did not give; command-line values win.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "idmpc/error.hpp"

namespace idmpc::apps {

class OptionTable {
 public:
  /// `command` names the command in error messages ("swingup").
  OptionTable(CLI::App* cmd, std::string command) : cmd_(cmd), command_(std::move(command)) {
    cmd_->add_option("--config", config_, "YAML file with settings (command-line options win)");
  }

  /// Declares `flag` (e.g. "--dt") with YAML key `key` (e.g. "sampling_period") for `field`.
  template <class T>
  CLI::Option* add(const std::string& flag, const std::string& key, T& field,
                   const std::string& help) {
    CLI::Option* opt = cmd_->add_option(flag, field, help)->capture_default_str();
    entries_[key] = {opt, [&field](const YAML::Node& n) { field = n.as<T>(); }};
    return opt;
  }

  /// Applies the --config file, if one was given. Throws idmpc::Error for an unreadable
  /// file, an unknown key or a value of the wrong type, naming the file and the key.
  void applyConfig() const {
    if (config_.empty()) return;
    YAML::Node y;
    try {
      y = YAML::LoadFile(config_);
    } catch (const std::exception& e) {
      fail(command_, ": cannot read config '", config_, "': ", e.what());
    }
    if (!y.IsMap() && !y.IsNull()) fail(command_, ": config '", config_, "' is not a YAML map");
    for (const auto& kv : y) {
      const std::string key = kv.first.as<std::string>();
      const auto it = entries_.find(key);
      if (it == entries_.end()) fail(command_, ": unknown key '", key, "' in config '", config_, "'");
      if (it->second.option->count() > 0) continue;  // given on the command line: it wins
      try {
        it->second.set(kv.second);
      } catch (const YAML::Exception& e) {
        fail(command_, ": config '", config_, "': key '", key, "': ", e.what());
      }
    }
  }

 private:
  struct Entry {
    CLI::Option* option = nullptr;
    std::function<void(const YAML::Node&)> set;
  };
  CLI::App* cmd_;
  std::string command_;
  std::string config_;
  std::map<std::string, Entry> entries_;
};

}  // namespace idmpc::apps
