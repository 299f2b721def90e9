#include "idmpc/rbd/yaml_document.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "idmpc/error.hpp"

namespace idmpc {
namespace {

// Receives the events of a YAML document and keeps none of them (loadYamlDocument counts the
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

}  // namespace

std::string readYamlFile(const std::string& path, const std::string& where, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(where, ": cannot read ", what, " '", path, "': it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(where, ": cannot read ", what, " '", path, "': no such readable file");
  std::string text(kMaxYamlBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) fail(where, ": cannot read ", what, " '", path, "': read error");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxYamlBytes) {
    fail(where, ": ", what, " '", path, "' is longer than ", kMaxYamlBytes, " bytes; such a file is a few lines");
  }
  return text;
}

YAML::Node loadYamlDocument(const std::string& text, const std::string& where) {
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
  return root;
}

int yamlLine(const YAML::Node& node) { return node.Mark().line + 1; }

const char* yamlKind(const YAML::Node& n) {
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  if (n.IsNull()) return "empty";
  return "a scalar";
}

}  // namespace idmpc
