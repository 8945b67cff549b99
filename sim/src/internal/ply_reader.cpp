#include "internal/ply_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace graspd::sim::internal {
namespace {

enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct ScalarName {
  std::string_view name;
  Scalar type;
};
/// The format's type names, the old ones and the sized ones.
constexpr std::array<ScalarName, 16> kScalarNames{{{"char", Scalar::kInt8},
                                                   {"int8", Scalar::kInt8},
                                                   {"uchar", Scalar::kUint8},
                                                   {"uint8", Scalar::kUint8},
                                                   {"short", Scalar::kInt16},
                                                   {"int16", Scalar::kInt16},
                                                   {"ushort", Scalar::kUint16},
                                                   {"uint16", Scalar::kUint16},
                                                   {"int", Scalar::kInt32},
                                                   {"int32", Scalar::kInt32},
                                                   {"uint", Scalar::kUint32},
                                                   {"uint32", Scalar::kUint32},
                                                   {"float", Scalar::kFloat32},
                                                   {"float32", Scalar::kFloat32},
                                                   {"double", Scalar::kFloat64},
                                                   {"float64", Scalar::kFloat64}}};

std::size_t size_of(Scalar t) {
  switch (t) {
    case Scalar::kInt8:
    case Scalar::kUint8:
      return 1;
    case Scalar::kInt16:
    case Scalar::kUint16:
      return 2;
    case Scalar::kInt32:
    case Scalar::kUint32:
    case Scalar::kFloat32:
      return 4;
    case Scalar::kFloat64:
      return 8;
  }
  return 8;
}

bool is_integer(Scalar t) { return t != Scalar::kFloat32 && t != Scalar::kFloat64; }

std::string_view name_of(Scalar t) {
  for (const auto& n : kScalarNames) {
    if (n.type == t) return n.name;
  }
  return "?";
}

/// The range of an integer type.
std::pair<double, double> range_of(Scalar t) {
  switch (t) {
    case Scalar::kInt8:
      return {-128.0, 127.0};
    case Scalar::kUint8:
      return {0.0, 255.0};
    case Scalar::kInt16:
      return {-32768.0, 32767.0};
    case Scalar::kUint16:
      return {0.0, 65535.0};
    case Scalar::kInt32:
      return {-2147483648.0, 2147483647.0};
    default:
      return {0.0, 4294967295.0};
  }
}

struct Property {
  std::string name;
  Scalar type = Scalar::kFloat32;    ///< of the value, or of a list's items
  std::optional<Scalar> count_type;  ///< set for a list
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::size_t body_begin = 0;  ///< the byte after the end_header line
  int body_line = 0;           ///< the line number of the body's first line
};

std::runtime_error header_error(int line, const std::string& what) {
  return std::runtime_error("PLY header line " + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t at = 0;
  while (true) {
    at = line.find_first_not_of(" \t\r", at);
    if (at == std::string_view::npos) return words;
    const std::size_t end = std::min(line.find_first_of(" \t\r", at), line.size());
    words.push_back(line.substr(at, end - at));
    at = end;
  }
}

std::optional<Scalar> scalar_named(std::string_view name) {
  for (const auto& n : kScalarNames) {
    if (n.name == name) return n.type;
  }
  return std::nullopt;
}

Scalar type_word(std::string_view word, int line) {
  if (const auto t = scalar_named(word)) return *t;
  throw header_error(line, "unknown type '" + std::string(word) +
                               "' (a PLY type is char, uchar, short, ushort, int, uint, float, double, or "
                               "int8 ... float64)");
}

Header read_header(std::string_view file) {
  Header h;
  bool has_format = false;
  std::size_t at = 0;
  for (int line = 1;; ++line) {
    if (at >= file.size()) throw header_error(line, "the file ends before the header's end_header line");
    const std::size_t end = std::min(file.find('\n', at), file.size());
    const std::string_view text = file.substr(at, end - at);
    const std::vector<std::string_view> w = split(text);
    at = end + 1;
    if (line == 1) {
      if (w.size() != 1 || !begins_as_ply(w[0]) || w[0].size() != 3) {
        throw header_error(line, "a PLY file begins with a line 'ply'");
      }
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header" && w.size() == 1) {
      if (!has_format) throw header_error(line, "no format line before end_header");
      for (const auto& e : h.elements) {
        if (e.count > 0 && e.properties.empty()) {
          throw header_error(
              line, "element '" + e.name + "' has " + std::to_string(e.count) + " instances but no properties");
        }
      }
      h.body_begin = std::min(at, file.size());
      h.body_line = line + 1;
      return h;
    }
    if (w[0] == "format" && w.size() == 3) {
      if (w[1] == "ascii") {
        h.format = Format::kAscii;
      } else if (w[1] == "binary_little_endian") {
        h.format = Format::kBinaryLittleEndian;
      } else if (w[1] == "binary_big_endian") {
        h.format = Format::kBinaryBigEndian;
      } else {
        throw header_error(
            line, "unknown format '" + std::string(w[1]) + "' (ascii, binary_little_endian or binary_big_endian)");
      }
      has_format = true;
    } else if (w[0] == "element" && w.size() == 3) {
      Element e;
      e.name = std::string(w[1]);
      const auto [end_of_count, error] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (error != std::errc() || end_of_count != w[2].data() + w[2].size()) {
        throw header_error(line, "element '" + e.name + "': '" + std::string(w[2]) + "' is not a count");
      }
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property" && (w.size() == 3 || (w.size() == 5 && w[1] == "list"))) {
      if (h.elements.empty()) throw header_error(line, "a property before the first element");
      Property p;
      if (w.size() == 5) {
        p.count_type = type_word(w[2], line);
        if (!is_integer(*p.count_type)) {
          throw header_error(line, "a list's count is of an integer type, not " + std::string(w[2]));
        }
        p.type = type_word(w[3], line);
      } else {
        p.type = type_word(w[1], line);
      }
      p.name = std::string(w.back());
      h.elements.back().properties.push_back(std::move(p));
    } else {
      const std::size_t shown = std::min<std::size_t>(text.find_last_not_of(" \t\r") + 1, 80);
      throw header_error(line, "'" + std::string(text.substr(0, shown)) +
                                   "' is not a header line (format, comment, obj_info, element, property or "
                                   "end_header, each with its words)");
    }
  }
}

/// Which value of the body is being read, for messages.
struct Place {
  const Element* element = nullptr;
  std::uint64_t index = 0;
  const Property* property = nullptr;

  std::string text() const {
    return element->name + " " + std::to_string(index) + " of " + std::to_string(element->count) + " (property '" +
           property->name + "')";
  }
};

/// The values of an ascii body: words separated by spaces, tabs and line ends.
class AsciiValues {
 public:
  AsciiValues(std::string_view body, int first_line) : body_(body), line_(first_line) {}

  double value(Scalar type, const Place& at) {
    const std::string_view word = next(at);
    double v = 0;
    if (is_integer(type)) {
      std::int64_t i = 0;
      const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), i);
      const auto [low, high] = range_of(type);
      if (error != std::errc() || end != word.data() + word.size() || i < low || i > high) {
        throw failure(at, "'" + std::string(word) + "' is not a value of type " + std::string(name_of(type)));
      }
      v = static_cast<double>(i);
    } else {
      const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), v);
      if (error != std::errc() || end != word.data() + word.size()) {
        throw failure(at, "'" + std::string(word) + "' is not a number");
      }
    }
    return v;
  }

  std::runtime_error failure(const Place& at, const std::string& what) const {
    return std::runtime_error("PLY line " + std::to_string(line_) + ", " + at.text() + ": " + what);
  }

 private:
  std::string_view next(const Place& at) {
    while (pos_ < body_.size() && std::strchr(" \t\r\n", body_[pos_]) != nullptr) {
      if (body_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= body_.size()) throw std::runtime_error("PLY: the file ends inside " + at.text());
    const std::size_t begin = pos_;
    while (pos_ < body_.size() && std::strchr(" \t\r\n", body_[pos_]) == nullptr) ++pos_;
    return body_.substr(begin, pos_ - begin);
  }

  std::string_view body_;
  std::size_t pos_ = 0;
  int line_;
};

/// The values of a binary body, in the file's byte order.
class BinaryValues {
 public:
  BinaryValues(std::string_view body, std::size_t body_begin, bool big_endian)
      : body_(body), begin_(body_begin), swap_(big_endian != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)) {}

  double value(Scalar type, const Place& at) {
    const std::size_t n = size_of(type);
    if (body_.size() - pos_ < n) throw std::runtime_error("PLY: the file ends inside " + at.text());
    std::array<unsigned char, 8> b{};
    std::memcpy(b.data(), body_.data() + pos_, n);
    pos_ += n;
    if (swap_) std::reverse(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    switch (type) {
      case Scalar::kInt8:
        return as<std::int8_t>(b);
      case Scalar::kUint8:
        return as<std::uint8_t>(b);
      case Scalar::kInt16:
        return as<std::int16_t>(b);
      case Scalar::kUint16:
        return as<std::uint16_t>(b);
      case Scalar::kInt32:
        return as<std::int32_t>(b);
      case Scalar::kUint32:
        return as<std::uint32_t>(b);
      case Scalar::kFloat32:
        return as<float>(b);
      case Scalar::kFloat64:
        return as<double>(b);
    }
    return 0;
  }

  std::runtime_error failure(const Place& at, const std::string& what) const {
    return std::runtime_error("PLY byte " + std::to_string(begin_ + pos_) + ", " + at.text() + ": " + what);
  }

 private:
  template <typename T>
  static double as(const std::array<unsigned char, 8>& b) {
    T v;
    std::memcpy(&v, b.data(), sizeof v);
    return static_cast<double>(v);
  }

  std::string_view body_;
  std::size_t begin_;
  std::size_t pos_ = 0;
  bool swap_;
};

/// Which properties of an element the mesh keeps.
struct Wanted {
  std::array<int, 3> xyz{-1, -1, -1};  ///< the vertex's x, y, z
  int indices = -1;                    ///< the face's vertex index list
};

Wanted wanted_of(const Element& e) {
  Wanted w;
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    const int k = static_cast<int>(i);
    if (e.name == "vertex" && !p.count_type) {
      if (p.name == "x") w.xyz[0] = k;
      if (p.name == "y") w.xyz[1] = k;
      if (p.name == "z") w.xyz[2] = k;
    }
    if (e.name == "face" && p.count_type && (p.name == "vertex_indices" || p.name == "vertex_index")) w.indices = k;
  }
  return w;
}

template <typename Values>
void read_body(Values& values, const Header& h, PlyMesh& out) {
  bool read_vertices = false, read_faces = false;
  std::uint64_t faces = 0;
  std::vector<std::int64_t> list;
  for (const Element& e : h.elements) {
    const Wanted want = wanted_of(e);
    const bool vertices = e.name == "vertex" && !read_vertices;
    const bool polygons = e.name == "face" && !read_faces && want.indices >= 0;
    if (vertices && std::count(want.xyz.begin(), want.xyz.end(), -1) > 0 && e.count > 0) {
      throw std::runtime_error("PLY: element 'vertex' has no x, y and z properties");
    }
    Place at{&e, 0, nullptr};
    for (at.index = 0; at.index < e.count; ++at.index) {
      Eigen::Vector3f p = Eigen::Vector3f::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        at.property = &prop;
        if (!prop.count_type) {
          const double v = values.value(prop.type, at);
          for (int axis = 0; axis < 3 && vertices; ++axis) {
            if (want.xyz[static_cast<std::size_t>(axis)] != static_cast<int>(k)) continue;
            // (a double beyond float's range would be undefined behaviour to convert)
            if (!(std::abs(v) <= std::numeric_limits<float>::max())) {
              throw values.failure(at, "a coordinate that is not a finite float");
            }
            p[axis] = static_cast<float>(v);
          }
          continue;
        }
        const double count = values.value(*prop.count_type, at);
        if (count < 0)
          throw values.failure(at, "a list of " + std::to_string(static_cast<std::int64_t>(count)) + " values");
        const bool keep = polygons && want.indices == static_cast<int>(k);
        list.clear();
        for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(count); ++i) {
          const double v = values.value(prop.type, at);
          if (keep) list.push_back(std::isfinite(v) ? static_cast<std::int64_t>(std::clamp(v, -1e18, 1e18)) : -1);
        }
        if (keep && list.size() >= 3) {
          out.face_indices.insert(out.face_indices.end(), list.begin(), list.end());
          out.face_ends.push_back(out.face_indices.size());
          out.face_numbers.push_back(faces);
        }
        if (keep) ++faces;
      }
      if (vertices) out.vertices.push_back(p);
    }
    read_vertices = read_vertices || vertices;
    read_faces = read_faces || polygons;
  }
}

}  // namespace

bool begins_as_ply(std::string_view head) {
  return head.size() >= 3 && std::tolower(static_cast<unsigned char>(head[0])) == 'p' &&
         std::tolower(static_cast<unsigned char>(head[1])) == 'l' &&
         std::tolower(static_cast<unsigned char>(head[2])) == 'y';
}

PlyMesh read_ply(std::string_view file) {
  const Header h = read_header(file);
  PlyMesh out;
  const std::string_view body = file.substr(h.body_begin);
  if (h.format == Format::kAscii) {
    AsciiValues values(body, h.body_line);
    read_body(values, h, out);
  } else {
    BinaryValues values(body, h.body_begin, h.format == Format::kBinaryBigEndian);
    read_body(values, h, out);
  }
  return out;
}

}  // namespace graspd::sim::internal
