#include "xml_scan.hpp"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>
#include <vector>

#include "idmpc/error.hpp"

namespace idmpc::detail {
namespace {

// The markup of the document, scanned in one linear pass before tinyxml parses it. tinyxml
// (and urdfdom, which parses the text with it again) recurses once per nesting level, so a
// deeply nested document would overflow the stack before it could be refused. The scan reads
// the markup the way tinyxml 2.6 does, for a strict subset of XML, and refuses what lies
// outside that subset, so that the depth it counts is the depth tinyxml reaches:
//  * no NUL byte, and every UTF-8 lead byte followed by its continuation bytes: tinyxml reads
//    a lead byte and the next one to three bytes as one character, whatever they are, so a
//    broken sequence would hide the '<' of an end tag from it;
//  * no U+FEFF, U+FFFE or U+FFFF but a byte-order mark at the start (tinyxml skips them as
//    white space);
//  * attribute values in quotes, and in the XML declaration values without spaces, '<' or
//    '>' (tinyxml reads the declaration's attributes word by word and could read past its
//    '?>');
//  * an end tag inside an element names that element, then white space may follow before its
//    '>' (tinyxml stops there otherwise).
// Comments, CDATA sections and the other <! and <? constructs are skipped as tinyxml skips
// them. At a construct cut off by the end of the text the scan stops: tinyxml reports it.
constexpr size_t kMaxXmlDepth = 200;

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

class MarkupScan {
 public:
  MarkupScan(const std::string& xml, const std::string& what) : x_(xml), what_(what) {}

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
      } else if (startsNoCase(k, "<!doctype")) {
        k = doctypeEnd(k);
      } else {
        // <!DOCTYPE, <?name, an end tag outside every element, '<' before a space: tinyxml
        // reads each as an unknown node up to the next '>'.
        k = after(k + 1, ">");
      }
      if (k == std::string::npos) return;
    }
  }

 private:
  [[noreturn]] void refuse(size_t at, const std::string& what) const {
    const auto line = 1 + std::count(x_.begin(), x_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    fail(what_, ": malformed XML at line ", line, ": ", what);
  }

  void checkBytes() const {
    const size_t n = x_.size();
    for (size_t k = 0; k < n; ++k) {
      const auto b = static_cast<unsigned char>(x_[k]);
      if (b == 0) refuse(k, "a NUL byte");
      const size_t len = b >= 0xC2 && b <= 0xDF ? 2 : b >= 0xE0 && b <= 0xEF ? 3 : b >= 0xF0 && b <= 0xF4 ? 4 : 1;
      for (size_t i = 1; i < len; ++i) {
        if (k + i >= n || (static_cast<unsigned char>(x_[k + i]) & 0xC0) != 0x80) {
          refuse(k, "a byte sequence that is not UTF-8");
        }
      }
      if (b == 0xEF && (k != 0 || x_.compare(0, 3, "\xEF\xBB\xBF") != 0) &&
          (x_.compare(k, 3, "\xEF\xBB\xBF") == 0 || x_.compare(k, 3, "\xEF\xBF\xBE") == 0 ||
           x_.compare(k, 3, "\xEF\xBF\xBF") == 0)) {
        refuse(k, "the character U+FEFF, U+FFFE or U+FFFF (only a byte-order mark at the start)");
      }
      k += len - 1;
    }
  }

  bool startsNoCase(size_t k, const char* word) const {
    for (size_t i = 0; word[i] != '\0'; ++i) {
      if (k + i >= x_.size() || std::tolower(static_cast<unsigned char>(x_[k + i])) != word[i]) return false;
    }
    return true;
  }
  // A DOCTYPE without an internal subset is skipped, as tinyxml does. One with a subset
  // ('[' ... ']') declares entities tinyxml would not expand: "&m;" would stay in the text and
  // the subset's own '>' would end the DOCTYPE early, so the document would read wrong.
  size_t doctypeEnd(size_t k) const {
    const size_t gt = x_.find('>', k), bracket = x_.find('[', k);
    if (bracket != std::string::npos && (gt == std::string::npos || bracket < gt)) {
      refuse(k, "a DOCTYPE with an internal subset ('[ ... ]': entity or element declarations); "
                "XML entities are not expanded, write the values in place");
    }
    return gt == std::string::npos ? gt : gt + 1;
  }
  // The position after the first `end` from k, or npos.
  size_t after(size_t k, const char* end) const {
    const size_t e = x_.find(end, k);
    return e == std::string::npos ? e : e + std::char_traits<char>::length(end);
  }
  size_t skipSpace(size_t j) const {
    while (j < x_.size() && xmlSpace(x_[j])) ++j;
    return j;
  }
  size_t skipName(size_t j) const {
    while (j < x_.size() && xmlNameChar(x_[j])) ++j;
    return j;
  }
  std::string openName(size_t i) const { return x_.substr(open_[i].first, open_[i].second); }

  // An attribute at j (a name is there): name = "value" or name = 'value'. Returns the
  // position after the closing quote, npos when the text ends first.
  size_t attributeEnd(size_t j, const std::string& in, bool declaration) const {
    j = skipSpace(skipName(j));
    if (j >= x_.size()) return std::string::npos;
    if (x_[j] != '=') refuse(j, "an attribute without '=' in " + in);
    j = skipSpace(j + 1);
    if (j >= x_.size()) return std::string::npos;
    if (x_[j] != '"' && x_[j] != '\'') refuse(j, "an attribute value without quotes in " + in);
    const size_t close = x_.find(x_[j], j + 1);
    if (close == std::string::npos) return close;
    if (declaration) {
      for (size_t i = j + 1; i < close; ++i) {
        if (xmlSpace(x_[i]) || x_[i] == '<' || x_[i] == '>') {
          refuse(i, "a space, '<' or '>' inside a value of the XML declaration");
        }
      }
    }
    return close + 1;
  }

  size_t declarationEnd(size_t k) const {
    size_t j = k + 5;
    for (;;) {
      j = skipSpace(j);
      if (j >= x_.size()) return std::string::npos;
      if (x_.compare(j, 2, "?>") == 0) return j + 2;
      if (!xmlNameStart(x_[j])) refuse(j, "the XML declaration holds something that is not an attribute");
      j = attributeEnd(j, "the XML declaration", true);
      if (j == std::string::npos) return j;
    }
  }

  size_t startTagEnd(size_t k) {
    const size_t name = k + 1;
    size_t j = skipName(name);
    const std::string in = "<" + x_.substr(name, j - name) + ">";
    for (;;) {
      j = skipSpace(j);
      if (j >= x_.size()) return std::string::npos;
      if (x_[j] == '/') {
        if (j + 1 < x_.size() && x_[j + 1] == '>') return j + 2;
        refuse(j, "'/' not followed by '>' in " + in);
      }
      if (x_[j] == '>') {
        open_.emplace_back(name, in.size() - 2);
        if (open_.size() > kMaxXmlDepth) {
          fail(what_, ": elements nested deeper than ", kMaxXmlDepth, " levels");
        }
        return j + 1;
      }
      if (!xmlNameStart(x_[j])) refuse(j, "an attribute name expected in " + in);
      j = attributeEnd(j, in, false);
      if (j == std::string::npos) return j;
    }
  }

  size_t endTagEnd(size_t k) {
    const auto [name, len] = open_.back();
    // tinyxml reads the name, then white space, then '>'.
    size_t j = k + 2;
    if (x_.compare(j, len, x_, name, len) == 0) j = skipSpace(j + len);
    if (j >= x_.size()) return std::string::npos;
    if (j == k + 2 || x_[j] != '>') {
      const size_t e = std::min(x_.find('>', k), x_.size());
      refuse(k, "the end tag '" + x_.substr(k, std::min<size_t>(e + 1 - k, 40)) +
                    "' does not close <" + openName(open_.size() - 1) + ">");
    }
    open_.pop_back();
    return j + 1;
  }

  const std::string& x_;
  const std::string& what_;
  std::vector<std::pair<size_t, size_t>> open_;  // the open elements: name position, length
};

}  // namespace

void checkXmlMarkup(const std::string& xml, const std::string& what) { MarkupScan(xml, what).run(); }

std::string readXmlFile(const std::string& path, const char* kind, size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    fail(kind, " file '", path, "' cannot be read: it is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(kind, " file '", path, "' cannot be opened (missing or unreadable)");
  std::string text;
  std::vector<char> block(size_t{1} << 16);
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())), in.gcount() > 0) {
    text.append(block.data(), static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      fail(kind, " file '", path, "' is larger than ", max_bytes >> 20, " MiB (larger than ", max_bytes,
           " bytes, the most the reader takes)");
    }
  }
  if (in.bad()) fail(kind, " file '", path, "' cannot be read");
  if (text.empty()) fail(kind, " file '", path, "' is empty");
  return text;
}

}  // namespace idmpc::detail
