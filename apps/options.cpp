#include "options.hpp"

#include "commands.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/yaml_document.hpp"

namespace idmpc::apps {

namespace {

int lineOf(const YAML::Node& n) { return yamlLine(n); }
const char* kindOf(const YAML::Node& n) { return yamlKind(n); }

}  // namespace

bool isDecimalInteger(const std::string& text) {
  std::size_t k = text.empty() || (text[0] != '+' && text[0] != '-') ? 0 : 1;
  const std::size_t digits = text.size() - k;
  if (digits == 0 || (digits > 1 && text[k] == '0')) return false;
  for (; k < text.size(); ++k) {
    if (text[k] < '0' || text[k] > '9') return false;
  }
  return true;
}

CLI::Validator nonEmptyValue() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        return value.empty() ? "must not be empty (an empty value is not read as 0)" : "";
      },
      "", "non-empty");
}

CLI::Validator decimalIntegerValue() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (value.empty() || isDecimalInteger(value)) return "";  // empty: nonEmptyValue says it
        return "must be a decimal integer with no leading zero (not octal 010 or hexadecimal "
               "0x10), got '" + value + "'";
      },
      "", "decimal integer");
}

OptionTable::OptionTable(CLI::App* cmd, std::string command)
    : cmd_(cmd), command_(std::move(command)) {
  cmd_->add_option("--config", config_, "YAML file with settings (command-line options win)");
}

void OptionTable::declare(const std::string& key, Entry entry) {
  if (!entries_.emplace(key, std::move(entry)).second) {
    fail(command_, ": the YAML key '", key, "' is declared twice");  // a bug in the command
  }
}

void OptionTable::applyConfig() const {
  if (!config_.empty()) applyConfigText(readYamlFile(config_, command_, "config"), config_);
  for (const auto& finish : finishers_) finish();
}

void OptionTable::applyConfigText(const std::string& text, const std::string& source) const {
  const std::string where = command_ + ": config '" + source + "'";
  const YAML::Node root = loadYamlDocument(text, where);
  if (root.IsNull()) return;  // an empty file sets nothing
  if (!root.IsMap()) {
    fail(where, " must be a map of `key: value` lines, but its top level is ", kindOf(root));
  }
  std::set<std::string> seen;
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) {
      fail(where, ", line ", lineOf(kv.first), ": a key must be a name, got ", kindOf(kv.first));
    }
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      fail(where, ", line ", lineOf(kv.first), ": key '", key, "' is given twice");
    }
    applyEntry(kv.first, kv.second, source);
  }
}

void OptionTable::applyEntry(const YAML::Node& key_node, const YAML::Node& value,
                             const std::string& source) const {
  const std::string key = key_node.Scalar();
  const std::string where =
      command_ + ": config '" + source + "', line " + std::to_string(lineOf(key_node));
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [k, e] : entries_) known += (known.empty() ? "" : ", ") + k;
    fail(where, ": unknown key '", key, "' (known keys: ", known, ")");
  }
  const Entry& entry = it->second;
  if (entry.list && value.IsSequence()) {
    if (value.size() > kMaxListLength) {
      fail(where, ": key '", key, "' has ", value.size(), " entries, at most ", kMaxListLength);
    }
    for (const YAML::Node& item : value) {
      if (!item.IsScalar()) {
        fail(where, ": key '", key, "' must be ", entry.type, ", but an entry is ", kindOf(item));
      }
    }
  } else if (!value.IsScalar()) {
    fail(where, ": key '", key, "' must be ", entry.type, ", got ", kindOf(value));
  }
  // As on the command line (README, "Option values"): '' is not a value, and an integer is
  // decimal; yaml-cpp would read 010 as octal 8 and 0x10 as 16.
  if (value.IsScalar() && value.Scalar().empty()) {
    fail(where, ": key '", key, "' must not be empty");
  }
  if (entry.integer) {
    const auto checkDecimal = [&](const YAML::Node& n) {
      if (!isDecimalInteger(n.Scalar())) {
        fail(where, ": key '", key, "' must be ", entry.type, ", got '", n.Scalar(),
             "' (decimal, with no leading zero: not octal 010 or hexadecimal 0x10)");
      }
    };
    if (value.IsScalar()) {
      checkDecimal(value);
    } else {
      for (const YAML::Node& item : value) checkDecimal(item);
    }
  }
  try {
    entry.set(value, entry.option->count() == 0);  // given on the command line: it wins
  } catch (const YAML::Exception&) {
    fail(where, ": key '", key, "' must be ", entry.type, ", got '",
         value.IsScalar() ? value.Scalar() : YAML::Dump(value), "'");
  }
}

void addMujocoOnlyCommand(CLI::App& app, const std::string& name, const std::string& description) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->allow_extras();
  cmd->callback([name] {
    fail(name, " needs MuJoCo, and this idmpc was built without it (install libmujoco-dev and "
         "libqhull-dev, then rebuild)");
  });
}

}  // namespace idmpc::apps
