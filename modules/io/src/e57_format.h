#pragma once
// E57 internals shared by the reader (e57.cpp) and the writer (e57_writer.cpp): page geometry,
// little-endian fields, and a small XML DOM (e57_xml.cpp). Internal to the io module.

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace voxnav::io::e57detail {

constexpr std::uint64_t kPhysicalPage = 1024;
constexpr std::uint64_t kLogicalPage = 1020;  // each page ends with its 4-byte CRC-32C
constexpr std::size_t kFileHeaderSize =
    48;  // signature[8], major, minor (u32), length, xml offset, xml length, page size (u64)
constexpr std::size_t kSectionHeaderSize = 32;
constexpr std::size_t kMaxPacket = 64 * 1024;
constexpr std::uint8_t kIndexPacket = 0, kDataPacket = 1, kEmptyPacket = 2;
constexpr std::uint8_t kCompressedVectorSection = 1;

inline std::uint64_t logicalToPhysical(std::uint64_t logical) {
  return (logical / kLogicalPage) * kPhysicalPage + logical % kLogicalPage;
}
/// Returns false when `physical` points into a page's checksum.
inline bool physicalToLogical(std::uint64_t physical, std::uint64_t& logical) {
  const std::uint64_t within = physical % kPhysicalPage;
  if (within >= kLogicalPage) return false;
  logical = (physical / kPhysicalPage) * kLogicalPage + within;
  return true;
}

template <typename T>
T getLE(const std::uint8_t* p) {
  T v{};
  std::uint8_t b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[i];  // the file is little-endian; so are our targets
  std::memcpy(&v, b, sizeof(T));
  return v;
}

template <typename T>
void putLE(std::vector<std::uint8_t>& out, T v) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.insert(out.end(), b, b + sizeof(T));
}

template <typename T>
void setLE(std::vector<std::uint8_t>& out, std::size_t at, T v) {
  std::memcpy(out.data() + at, &v, sizeof(T));
}

/// Bits per value of an Integer / ScaledInteger field: ceil(log2(maximum - minimum + 1)).
inline int bitsNeeded(std::int64_t minimum, std::int64_t maximum) {
  std::uint64_t range = static_cast<std::uint64_t>(maximum) - static_cast<std::uint64_t>(minimum);
  int bits = 0;
  while (range != 0) {
    ++bits;
    range >>= 1;
  }
  return bits;
}

/// One XML element: name (with any namespace prefix), attributes, character data (entities
/// decoded, CDATA included, concatenated), child elements.
struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;
  std::vector<XmlElement> children;
  int line = 0;

  [[nodiscard]] const std::string* attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes) {
      if (k == key) return &v;
    }
    return nullptr;
  }
  [[nodiscard]] const XmlElement* child(const std::string& childName) const {
    for (const auto& c : children) {
      if (c.name == childName) return &c;
    }
    return nullptr;
  }
};

/// A syntax error: the line (1-based) and what was wrong.
struct XmlError {
  int line;
  std::string message;
};

/// Parses a whole XML document (declaration, comments, processing instructions and a DOCTYPE
/// without internal subset are skipped) and returns its root element. Throws XmlError.
XmlElement parseXml(const std::string& text);

/// `text` with &, <, >, " escaped for XML character data and attribute values.
std::string xmlEscape(const std::string& text);

}  // namespace voxnav::io::e57detail
