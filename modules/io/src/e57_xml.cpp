// A small XML parser for the XML section of E57 files.
//
// What: the subset of XML 1.0 that E57 writers produce and readers must accept: one root
// element; elements with attributes (single or double quotes); character data with the five
// predefined entities and numeric character references (&#N; &#xH;, encoded as UTF-8); CDATA
// sections; comments, processing instructions and the XML declaration (skipped); a DOCTYPE without
// an internal subset (skipped). Namespaces are not resolved: a prefixed name stays "pre:name".
// Not supported (rejected): DTD internal subsets and entities other than the predefined ones.
//
// How: recursive descent over the text with a cursor and a line counter; elements nest at most
// 256 deep (an E57 tree is about 6 deep), so a hostile file cannot exhaust the stack.
//
// Cost: O(text) time; the DOM holds every element's name, attributes and text once.
//
// Reference: W3C, Extensible Markup Language (XML) 1.0, fifth edition, 2008 (productions for
// element, Attribute, CharData, CDSect, Comment, PI, Reference).

#include "e57_format.h"

#include <cctype>

namespace voxnav::io::e57detail {

namespace {

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  XmlElement document() {
    skipMisc(true);
    if (!peek('<')) fail("expected the root element");
    XmlElement root = element(0);
    skipMisc(false);
    if (pos_ < s_.size()) fail("unexpected content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw XmlError{line_, message}; }

  [[nodiscard]] bool peek(char c) const { return pos_ < s_.size() && s_[pos_] == c; }
  [[nodiscard]] bool startsWith(const char* p) const { return s_.compare(pos_, std::strlen(p), p) == 0; }

  void advance(std::size_t n) {
    for (std::size_t i = 0; i < n && pos_ < s_.size(); ++i) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  void skipSpace() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n'))
      advance(1);
  }
  /// Skips up to and including `terminator`; fails when it never comes.
  void skipPast(const char* terminator, const char* what) {
    const std::size_t at = s_.find(terminator, pos_);
    if (at == std::string::npos) fail(std::string("unterminated ") + what);
    advance(at + std::strlen(terminator) - pos_);
  }
  /// Whitespace, comments, processing instructions (and, before the root, a DOCTYPE).
  void skipMisc(bool prolog) {
    for (;;) {
      skipSpace();
      if (startsWith("<?")) {
        skipPast("?>", "processing instruction");
      } else if (startsWith("<!--")) {
        skipPast("-->", "comment");
      } else if (prolog && startsWith("<!DOCTYPE")) {
        const std::size_t gt = s_.find('>', pos_);
        const std::size_t bracket = s_.find('[', pos_);
        if (bracket != std::string::npos && (gt == std::string::npos || bracket < gt))
          fail("DTD internal subsets are not supported");
        skipPast(">", "DOCTYPE");
      } else {
        return;
      }
    }
  }

  static bool nameStart(unsigned char c) { return std::isalpha(c) || c == '_' || c == ':' || c >= 0x80; }
  static bool nameChar(unsigned char c) { return nameStart(c) || std::isdigit(c) || c == '-' || c == '.'; }

  std::string name() {
    if (pos_ >= s_.size() || !nameStart(static_cast<unsigned char>(s_[pos_]))) fail("expected a name");
    const std::size_t start = pos_;
    while (pos_ < s_.size() && nameChar(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    return s_.substr(start, pos_ - start);
  }

  static void appendUtf8(std::string& out, unsigned long cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  /// At '&': decodes one reference into `out`.
  void reference(std::string& out) {
    const std::size_t semi = s_.find(';', pos_);
    if (semi == std::string::npos || semi - pos_ > 12) fail("unterminated entity reference");
    const std::string ref = s_.substr(pos_ + 1, semi - pos_ - 1);
    if (ref == "lt")
      out += '<';
    else if (ref == "gt")
      out += '>';
    else if (ref == "amp")
      out += '&';
    else if (ref == "quot")
      out += '"';
    else if (ref == "apos")
      out += '\'';
    else if (ref.size() >= 2 && ref[0] == '#') {
      const bool hex = ref[1] == 'x';
      const std::string digits = ref.substr(hex ? 2 : 1);
      if (digits.empty()) fail("bad character reference '&" + ref + ";'");
      unsigned long cp = 0;
      for (char c : digits) {
        const int d = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                      : (hex && std::isxdigit(static_cast<unsigned char>(c)))
                          ? std::tolower(static_cast<unsigned char>(c)) - 'a' + 10
                          : -1;
        if (d < 0) fail("bad character reference '&" + ref + ";'");
        cp = cp * (hex ? 16 : 10) + static_cast<unsigned long>(d);
        if (cp > 0x10FFFF) fail("bad character reference '&" + ref + ";'");
      }
      if (cp == 0) fail("bad character reference '&" + ref + ";'");
      appendUtf8(out, cp);
    } else {
      fail("unknown entity '&" + ref + ";'");
    }
    advance(semi + 1 - pos_);
  }

  std::string attributeValue() {
    if (!peek('"') && !peek('\'')) fail("expected a quoted attribute value");
    const char quote = s_[pos_];
    advance(1);
    std::string value;
    while (pos_ < s_.size() && s_[pos_] != quote) {
      if (s_[pos_] == '<') fail("'<' in an attribute value");
      if (s_[pos_] == '&') {
        reference(value);
      } else {
        value += s_[pos_];
        advance(1);
      }
    }
    if (pos_ >= s_.size()) fail("unterminated attribute value");
    advance(1);
    return value;
  }

  XmlElement element(int depth) {
    if (depth > 256) fail("elements nested deeper than 256");
    XmlElement e;
    e.line = line_;
    advance(1);  // '<'
    e.name = name();
    for (;;) {
      const std::size_t before = pos_;
      skipSpace();
      if (peek('/')) {
        advance(1);
        if (!peek('>')) fail("expected '>' after '/' in <" + e.name + ">");
        advance(1);
        return e;
      }
      if (peek('>')) {
        advance(1);
        break;
      }
      if (pos_ == before) fail("expected whitespace, '>' or '/>' in <" + e.name + ">");
      std::string key = name();
      skipSpace();
      if (!peek('=')) fail("expected '=' after attribute '" + key + "'");
      advance(1);
      skipSpace();
      std::string value = attributeValue();
      if (e.attribute(key) != nullptr) fail("duplicate attribute '" + key + "' in <" + e.name + ">");
      e.attributes.emplace_back(std::move(key), std::move(value));
    }
    // Content.
    for (;;) {
      if (pos_ >= s_.size()) fail("element <" + e.name + "> (line " + std::to_string(e.line) + ") is not closed");
      const char c = s_[pos_];
      if (c == '<') {
        if (startsWith("</")) {
          advance(2);
          const std::string closing = name();
          if (closing != e.name)
            fail("</" + closing + "> closes <" + e.name + "> (line " + std::to_string(e.line) + ")");
          skipSpace();
          if (!peek('>')) fail("expected '>' in </" + closing + ">");
          advance(1);
          return e;
        }
        if (startsWith("<![CDATA[")) {
          advance(9);
          const std::size_t end = s_.find("]]>", pos_);
          if (end == std::string::npos) fail("unterminated CDATA section");
          e.text.append(s_, pos_, end - pos_);
          advance(end + 3 - pos_);
        } else if (startsWith("<!--")) {
          skipPast("-->", "comment");
        } else if (startsWith("<?")) {
          skipPast("?>", "processing instruction");
        } else {
          e.children.push_back(element(depth + 1));
        }
      } else if (c == '&') {
        reference(e.text);
      } else {
        e.text += c;
        advance(1);
      }
    }
  }

  const std::string& s_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

XmlElement parseXml(const std::string& text) { return Parser(text).document(); }

std::string xmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace voxnav::io::e57detail
