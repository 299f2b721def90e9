#include "idmpc/rbd/srdf.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include <tinyxml.h>

#include "idmpc/error.hpp"
#include "idmpc/rbd/configuration.hpp"

namespace idmpc {
namespace {

// The nesting of the markup, scanned in one linear pass before tinyxml parses the text.
// tinyxml 2.6 recurses once per nesting level (and again when it frees the document), so a
// deeply nested text would overflow the stack before it could be refused. The scan accepts
// a strict subset of XML on which it reads the structure exactly as tinyxml does, and refuses
// the rest, so that the depth it counts is the depth tinyxml reaches:
//  * no NUL byte; every UTF-8 lead byte (0xC2-0xF4) followed by its continuation bytes
//    (tinyxml takes a lead byte and the next one to three bytes as one character, which would
//    hide a '<' or a quote from it); no U+FEFF, U+FFFE or U+FFFF but a byte-order mark at the
//    start (tinyxml skips them as white space);
//  * every attribute value in quotes;
//  * an XML declaration of the form <?xml name="value" ...?> with values of letters, digits
//    and ._:- only (tinyxml reads the declaration word by word, not as a tag);
//  * an end tag inside an element closes that element (tinyxml stops at any other).
// Comments, CDATA sections and the other <! and <? constructs are skipped as tinyxml skips
// them: to the first "-->", "]]>" or '>'. Where the text ends inside a construct the scan
// stops, and tinyxml reports the error.
constexpr size_t kMaxSrdfDepth = 200;

bool xmlSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
// tinyxml takes every byte from 127 up for a letter.
bool xmlNameStart(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 127 || std::isalpha(u) != 0 || c == '_';
}
bool xmlNameChar(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 127 || std::isalnum(u) != 0 || c == '_' || c == '-' || c == '.' || c == ':';
}
bool declarationNameChar(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 127 && (std::isalnum(u) != 0 || c == '_' || c == '-' || c == '.' || c == ':');
}

class NestingScan {
 public:
  NestingScan(const std::string& xml, const std::string& source) : x_(xml), source_(source) {}

  void run() {
    checkBytes();
    size_t k = x_.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    while ((k = x_.find('<', k)) != std::string::npos) {
      if (startsNoCase(k, "<?xml")) {
        k = declarationEnd(k);
      } else if (x_.compare(k, 4, "<!--") == 0) {
        k = after(k + 4, "-->");
      } else if (x_.compare(k, 9, "<![CDATA[") == 0) {
        k = after(k + 9, "]]>");
      } else if (x_.compare(k, 2, "</") == 0 && !open_.empty()) {
        k = endTagEnd(k);
      } else if (k + 1 < x_.size() && xmlNameStart(x_[k + 1])) {
        k = startTagEnd(k);
      } else {
        // <!DOCTYPE, <?name, an end tag outside every element, '<' before a non-letter:
        // tinyxml reads each as an unknown node up to the next '>'.
        k = after(k + 1, ">");
      }
      if (k == std::string::npos) return;
    }
  }

 private:
  size_t lineAt(size_t at) const {
    return 1 + static_cast<size_t>(
                   std::count(x_.begin(), x_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  }
  [[noreturn]] void refuse(size_t at, const std::string& what) const {
    fail("SRDF '", source_, "': malformed XML at line ", lineAt(at), ": ", what);
  }

  void checkBytes() const {
    const size_t n = x_.size();
    for (size_t k = 0; k < n; ++k) {
      const auto b = static_cast<unsigned char>(x_[k]);
      if (b == 0) refuse(k, "a NUL byte");
      const size_t len = b >= 0xC2 && b <= 0xDF   ? 2
                         : b >= 0xE0 && b <= 0xEF ? 3
                         : b >= 0xF0 && b <= 0xF4 ? 4
                                                  : 1;
      for (size_t i = 1; i < len; ++i) {
        if (k + i >= n || (static_cast<unsigned char>(x_[k + i]) & 0xC0) != 0x80) {
          refuse(k, "a byte sequence that is not UTF-8");
        }
      }
      if (len == 3 && k > 0 &&
          (x_.compare(k, 3, "\xEF\xBB\xBF") == 0 || x_.compare(k, 3, "\xEF\xBF\xBE") == 0 ||
           x_.compare(k, 3, "\xEF\xBF\xBF") == 0)) {
        refuse(k, "the character U+FEFF, U+FFFE or U+FFFF");
      }
      k += len - 1;
    }
  }

  bool startsNoCase(size_t k, const char* word) const {
    for (size_t i = 0; word[i] != '\0'; ++i) {
      if (k + i >= x_.size() || std::tolower(static_cast<unsigned char>(x_[k + i])) !=
                                    static_cast<unsigned char>(word[i])) {
        return false;
      }
    }
    return true;
  }
  size_t after(size_t from, const char* token) const {
    const size_t e = x_.find(token, from);
    return e == std::string::npos ? e : e + std::char_traits<char>::length(token);
  }
  size_t skipSpace(size_t j) const {
    while (j < x_.size() && xmlSpace(x_[j])) ++j;
    return j;
  }

  // <?xml name="value" ...?>, each value of letters, digits and ._:- only.
  size_t declarationEnd(size_t k) const {
    size_t j = k + 5;
    for (;;) {
      const size_t word = skipSpace(j);
      if (word >= x_.size()) return std::string::npos;
      if (x_.compare(word, 2, "?>") == 0) return word + 2;
      j = word;
      if (j == k + 5 || !declarationNameChar(x_[j]) || x_[j] == '-' || x_[j] == '.') {
        refuse(j, "the XML declaration is not of the form <?xml name=\"value\" ...?>");
      }
      while (j < x_.size() && declarationNameChar(x_[j])) ++j;
      j = skipSpace(j);
      if (j >= x_.size() || x_[j] != '=') {
        refuse(j, "the XML declaration is not of the form <?xml name=\"value\" ...?>");
      }
      j = skipSpace(j + 1);
      if (j >= x_.size() || (x_[j] != '"' && x_[j] != '\'')) {
        refuse(j, "the XML declaration is not of the form <?xml name=\"value\" ...?>");
      }
      const char quote = x_[j++];
      while (j < x_.size() && declarationNameChar(x_[j])) ++j;
      if (j >= x_.size() || x_[j] != quote) {
        refuse(j, "a value in the XML declaration holds characters other than letters, digits "
                  "and ._:-");
      }
      ++j;
    }
  }

  size_t startTagEnd(size_t k) {
    size_t j = k + 1;
    while (j < x_.size() && xmlNameChar(x_[j])) ++j;
    std::string name = x_.substr(k + 1, j - k - 1);
    const std::string in = "<" + name + ">";
    for (;;) {
      j = skipSpace(j);
      if (j >= x_.size()) return std::string::npos;
      if (x_[j] == '/') {
        if (j + 1 < x_.size() && x_[j + 1] == '>') return j + 2;
        refuse(j, "'/' not followed by '>' in " + in);
      }
      if (x_[j] == '>') {
        open_.push_back(std::move(name));
        if (open_.size() > kMaxSrdfDepth) {
          fail("SRDF '", source_, "': elements nested deeper than ", kMaxSrdfDepth,
               " levels (line ", lineAt(k), ")");
        }
        return j + 1;
      }
      if (!xmlNameStart(x_[j])) refuse(j, "an attribute name expected in " + in);
      while (j < x_.size() && xmlNameChar(x_[j])) ++j;
      j = skipSpace(j);
      if (j >= x_.size()) return std::string::npos;
      if (x_[j] != '=') refuse(j, "'=' expected after an attribute name in " + in);
      j = skipSpace(j + 1);
      if (j >= x_.size()) return std::string::npos;
      if (x_[j] != '"' && x_[j] != '\'') refuse(j, "an attribute value without quotes in " + in);
      const size_t close = x_.find(x_[j], j + 1);
      if (close == std::string::npos) return close;
      j = close + 1;
    }
  }

  size_t endTagEnd(size_t k) {
    const std::string& name = open_.back();
    size_t j = k + 2;
    if (x_.compare(j, name.size(), name) == 0) j = skipSpace(j + name.size());
    if (j >= x_.size()) return std::string::npos;
    if (j == k + 2 || x_[j] != '>') {
      const size_t e = std::min(x_.find('>', k), x_.size() - 1);
      refuse(k, "the end tag '" + x_.substr(k, std::min<size_t>(e + 1 - k, 40)) +
                    "' does not close <" + name + ">");
    }
    open_.pop_back();
    return j + 1;
  }

  const std::string& x_;
  const std::string& source_;
  std::vector<std::string> open_;  // the names of the open elements
};

// A text for a message: at most 60 characters of it.
std::string shown(const std::string& text) {
  return text.size() <= 60 ? text : text.substr(0, 57) + "...";
}

// A joint's value attribute: one or more finite numbers separated by white space, each token
// read whole (std::from_chars: no locale, no hexadecimal; one leading '+' is allowed).
std::vector<double> jointValues(const char* text, const std::string& where) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    const char* first = token.c_str();
    const char* last = first + token.size();
    if (*first == '+' && first + 1 < last && first[1] != '-' && first[1] != '+') ++first;
    double x = 0.0;
    const auto [end, ec] = std::from_chars(first, last, x);
    if (ec != std::errc() || end != last || !std::isfinite(x)) {
      fail(where, ": '", shown(token), "' is not a finite number");
    }
    values.push_back(x);
  }
  if (values.empty()) fail(where, ": the value is empty");
  return values;
}

// An attribute, or nullptr when it is missing or empty.
const char* attribute(const TiXmlElement* e, const char* name) {
  const char* a = e->Attribute(name);
  return a != nullptr && a[0] != '\0' ? a : nullptr;
}

SrdfGroupState readGroupState(const TiXmlElement* e, const Srdf& srdf, const std::string& source) {
  const char* name = attribute(e, "name");
  if (name == nullptr) {
    fail("SRDF '", source, "': <group_state> at line ", e->Row(), " has no name");
  }
  if (srdf.hasGroupState(name)) {
    fail("SRDF '", source, "': group_state '", name, "' is defined twice (line ", e->Row(), ")");
  }
  const char* group = attribute(e, "group");
  if (group == nullptr) {
    fail("SRDF '", source, "': group_state '", name, "' (line ", e->Row(), ") has no group");
  }
  SrdfGroupState state{name, group, {}};
  const std::string in = "SRDF '" + source + "': group_state '" + state.name + "'";
  for (const TiXmlElement* j = e->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const char* joint = attribute(j, "name");
    if (joint == nullptr) fail(in, ": <joint> at line ", j->Row(), " has no name");
    const char* value = attribute(j, "value");
    if (value == nullptr) {
      fail(in, ": <joint name=\"", joint, "\"> at line ", j->Row(), " has no value");
    }
    std::ostringstream where;
    where << in << ": <joint name=\"" << joint << "\" value=\"" << shown(value) << "\"> at line "
          << j->Row();
    if (!state.joint_values.emplace(joint, jointValues(value, where.str())).second) {
      fail(in, ": joint '", joint, "' is listed twice (line ", j->Row(), ")");
    }
  }
  return state;
}

SrdfDisabledCollision readDisabledCollision(const TiXmlElement* e, const std::string& source) {
  const char* link1 = attribute(e, "link1");
  const char* link2 = attribute(e, "link2");
  if (link1 == nullptr || link2 == nullptr) {
    fail("SRDF '", source, "': <disable_collisions> at line ", e->Row(), " has no ",
         link1 == nullptr ? "link1" : "link2");
  }
  const char* reason = e->Attribute("reason");
  return SrdfDisabledCollision{link1, link2, reason != nullptr ? reason : ""};
}

}  // namespace

bool Srdf::hasGroupState(const std::string& name) const {
  return std::any_of(group_states.begin(), group_states.end(),
                     [&](const SrdfGroupState& s) { return s.name == name; });
}

const SrdfGroupState& Srdf::groupState(const std::string& name) const {
  for (const SrdfGroupState& s : group_states) {
    if (s.name == name) return s;
  }
  std::ostringstream os;
  os << "SRDF '" << source << "': no group_state '" << name << "'; ";
  if (group_states.empty()) {
    os << "the file has none";
  } else {
    os << "the states are:";
    for (const SrdfGroupState& s : group_states) os << " " << s.name;
  }
  throw Error(os.str());
}

Srdf readSrdfFromString(const std::string& xml, const std::string& source) {
  if (xml.size() > kMaxSrdfBytes) {
    fail("SRDF '", source, "' has ", xml.size(), " bytes, more than the ", kMaxSrdfBytes,
         " (64 MiB) idmpc reads");
  }
  NestingScan(xml, source).run();
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    // tinyxml gives no location (row 0) for some errors, such as an empty document.
    std::ostringstream at;
    if (doc.ErrorRow() > 0) at << " at line " << doc.ErrorRow() << ", column " << doc.ErrorCol();
    fail("SRDF '", source, "': malformed XML", at.str(), ": ", doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) fail("SRDF '", source, "': no <robot> element");
  Srdf srdf;
  srdf.source = source;
  if (const char* name = robot->Attribute("name")) srdf.robot = name;
  for (const TiXmlElement* e = robot->FirstChildElement("group_state"); e != nullptr;
       e = e->NextSiblingElement("group_state")) {
    srdf.group_states.push_back(readGroupState(e, srdf, source));
  }
  for (const TiXmlElement* e = robot->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    srdf.disabled_collisions.push_back(readDisabledCollision(e, source));
  }
  return srdf;
}

Srdf readSrdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("SRDF file '", path, "' cannot be opened (missing or unreadable)");
  // Read in blocks, so that a file over the limit (or a device without end) is refused after
  // kMaxSrdfBytes + 1 bytes, without a buffer of that size.
  std::string text;
  char block[1 << 16];
  while (in.read(block, sizeof block), in.gcount() > 0) {
    text.append(block, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxSrdfBytes) {
      fail("SRDF file '", path, "' is larger than ", kMaxSrdfBytes, " bytes (64 MiB)");
    }
  }
  if (in.bad()) fail("SRDF file '", path, "' cannot be read (a directory?)");
  if (text.empty()) fail("SRDF file '", path, "' is empty");
  return readSrdfFromString(text, path);
}

VectorX groupStateConfiguration(const Model& model, const Srdf& srdf,
                                const std::string& state_name,
                                std::vector<std::string>* skipped) {
  const SrdfGroupState& state = srdf.groupState(state_name);
  VectorX q = neutralConfiguration(model);
  std::vector<std::string> written(static_cast<size_t>(model.nbodies));  // the SRDF name per body
  for (const auto& [name, values] : state.joint_values) {
    int body = 0;
    if (model.hasJoint(name)) {
      body = model.jointIndex(name);
    } else if (name == "root_joint" && model.hasFreeFlyerRoot()) {
      body = 1;
    }
    if (body == 0) {
      if (skipped != nullptr) skipped->push_back(name);
      continue;
    }
    const std::string where =
        "SRDF '" + srdf.source + "': group_state '" + state.name + "': joint '" + name + "'";
    if (!written[static_cast<size_t>(body)].empty()) {
      fail(where, " and joint '", written[static_cast<size_t>(body)],
           "' both name the model's joint '", model.joint_names[body], "'");
    }
    written[static_cast<size_t>(body)] = name;
    const JointModel& j = model.joints[body];
    if (static_cast<int>(values.size()) != j.nq) {
      fail(where, " has ", values.size(), " values; the model's ", jointKindName(j.kind),
           " joint '", model.joint_names[body], "' takes ", j.nq);
    }
    if (j.kind == JointKind::FreeFlyer) {
      // x y z qx qy qz qw, the layout of q (docs/conventions.md, "Joints and configuration").
      const Eigen::Map<const Eigen::Vector4d> quaternion(values.data() + 3);
      const double norm = quaternion.norm();
      if (!(std::abs(norm - 1.0) <= 1e-3)) {
        fail(where, " has the quaternion (", quaternion.transpose(), ") of norm ", norm,
             "; it must have unit norm (to within 1e-3)");
      }
      q.segment<3>(j.idx_q) = Eigen::Map<const Vec3>(values.data());
      q.segment<4>(j.idx_q + 3) = quaternion / norm;
    } else {
      const double x = values[0];
      const double lower = model.lower_position_limit[j.idx_q];
      const double upper = model.upper_position_limit[j.idx_q];
      if (!(x >= lower && x <= upper)) {
        fail(where, " = ", x, " is outside its position range [", lower, ", ", upper, "]");
      }
      q[j.idx_q] = x;
    }
  }
  return q;
}

}  // namespace idmpc
