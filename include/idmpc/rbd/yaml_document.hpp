#pragma once

// Reading one YAML document safely, for the robot file and the command line's settings files.

#include <cstddef>
#include <string>

#include <yaml-cpp/yaml.h>

namespace idmpc {

/// The largest YAML file read (a settings or robot file is a few lines).
constexpr std::size_t kMaxYamlBytes = 256 * 1024;

/// The text of a YAML file, at most kMaxYamlBytes; idmpc::Error ("WHERE: cannot read WHAT
/// 'PATH': ..." or "WHERE: WHAT 'PATH' is longer than ...") for a missing or unreadable file, a
/// folder, or a longer file.
std::string readYamlFile(const std::string& path, const std::string& where, const std::string& what);
/// The one document of `text` (a null node for an empty text). idmpc::Error, prefixed by
/// `where`, for invalid YAML or two documents or more. Debian's yaml-cpp 0.7 YAML::LoadAll never
/// returns on some invalid text: the documents are counted first, event by event.
YAML::Node loadYamlDocument(const std::string& text, const std::string& where);
/// The 1-based line of a node, for messages.
int yamlLine(const YAML::Node& node);
/// "a map", "a sequence", "a scalar", "null".
const char* yamlKind(const YAML::Node& node);

}  // namespace idmpc
