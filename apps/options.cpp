#include "options.hpp"

#include "commands.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "idmpc/error.hpp"

namespace idmpc::apps {

namespace {

// Receives the events of a YAML document and keeps none of them (applyConfigText counts the
// documents with it).
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

int lineOf(const YAML::Node& n) { return n.Mark().line + 1; }

const char* kindOf(const YAML::Node& n) {
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  if (n.IsNull()) return "empty";
  return "a scalar";
}

}  // namespace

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
  if (config_.empty()) return;
  std::ifstream in(config_, std::ios::binary);
  if (!in) fail(command_, ": cannot read config '", config_, "': no such readable file");
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) fail(command_, ": cannot read config '", config_, "': read error (a folder?)");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes) {
    fail(command_, ": config '", config_, "' is longer than ", kMaxConfigBytes,
         " bytes; a settings file is a few lines");
  }
  applyConfigText(text, config_);
}

void OptionTable::applyConfigText(const std::string& text, const std::string& source) const {
  const std::string where = command_ + ": config '" + source + "'";
  // The documents are counted first, at most two, and only the first is loaded. Debian's
  // yaml-cpp 0.7 YAML::LoadAll never returns on some invalid text (",-" and others found by
  // tests/fuzz/fuzz_config: its parser reports an empty document again and again without
  // reading on, and LoadAll collects them until memory runs out); each call of
  // HandleNextDocument does return.
  int documents = 0;
  YAML::Node root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
    if (documents > 1) {
      fail(where, " holds 2 YAML documents or more (or text yaml-cpp reads as such); one is "
           "expected");
    }
    if (documents == 1) root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(where, ": not valid YAML: ", e.what());
  }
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
  try {
    entry.set(value, entry.option->count() == 0);  // given on the command line: it wins
  } catch (const YAML::Exception&) {
    fail(where, ": key '", key, "' must be ", entry.type, ", got '",
         value.IsScalar() ? value.Scalar() : YAML::Dump(value), "'");
  }
}

bool parseDerivatives(const char* command, const std::string& value) {
  if (value != "vjp" && value != "matrix") fail(command, ": --derivatives must be vjp or matrix, got '", value, "'");
  return value == "vjp";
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
