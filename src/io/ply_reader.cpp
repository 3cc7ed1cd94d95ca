#include "io/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

enum class PlyScalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyScalarInfo {
  PlyScalar type;
  std::string_view name;   // PLY 1.0 name
  std::string_view alias;  // sized alias used by newer writers
  std::size_t n_bytes;
  bool is_integer;
  double min;
  double max;
};

constexpr std::array<PlyScalarInfo, 8> kScalars = {{
    {PlyScalar::kInt8, "char", "int8", 1, true, -128.0, 127.0},
    {PlyScalar::kUint8, "uchar", "uint8", 1, true, 0.0, 255.0},
    {PlyScalar::kInt16, "short", "int16", 2, true, -32768.0, 32767.0},
    {PlyScalar::kUint16, "ushort", "uint16", 2, true, 0.0, 65535.0},
    {PlyScalar::kInt32, "int", "int32", 4, true, -2147483648.0, 2147483647.0},
    {PlyScalar::kUint32, "uint", "uint32", 4, true, 0.0, 4294967295.0},
    {PlyScalar::kFloat32, "float", "float32", 4, false, -std::numeric_limits<double>::infinity(),
     std::numeric_limits<double>::infinity()},
    {PlyScalar::kFloat64, "double", "float64", 8, false, -std::numeric_limits<double>::infinity(),
     std::numeric_limits<double>::infinity()},
}};

const PlyScalarInfo& Info(PlyScalar type) { return kScalars[static_cast<std::size_t>(type)]; }

std::optional<PlyScalar> ParseScalarType(std::string_view name) {
  for (const PlyScalarInfo& info : kScalars) {
    if (name == info.name || name == info.alias) return info.type;
  }
  return std::nullopt;
}

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

// What a property means to us; everything else is read and dropped.
enum class PropertyRole { kIgnore, kX, kY, kZ, kNx, kNy, kNz, kRed, kGreen, kBlue, kLabel, kFaceIndices };

struct PlyProperty {
  std::string name;
  std::string type_name;  // as spelled in the header, for messages
  bool is_list = false;
  PlyScalar count_type = PlyScalar::kUint8;  // lists only
  std::string count_type_name;
  PlyScalar type = PlyScalar::kFloat32;      // the value, or each list item
  PropertyRole role = PropertyRole::kIgnore;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::optional<LengthUnit> unit_in_comment;
  std::size_t body_offset = 0;     // first byte after the end_header line
  std::size_t n_header_lines = 0;  // lines up to and including end_header
};

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

char ToLower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

// "units: mm", "units: m", "units: millimetres", ... anywhere in a comment; nullopt otherwise.
std::optional<LengthUnit> UnitInComment(std::string_view comment) {
  std::string lower(comment);
  std::transform(lower.begin(), lower.end(), lower.begin(), ToLower);
  const std::size_t at = lower.find("units:");
  if (at == std::string::npos) return std::nullopt;
  std::size_t i = at + 6;
  while (i < lower.size() && (lower[i] == ' ' || lower[i] == '\t')) ++i;
  std::size_t end = i;
  while (end < lower.size() && lower[end] >= 'a' && lower[end] <= 'z') ++end;
  const std::string_view word = std::string_view(lower).substr(i, end - i);
  if (word == "mm" || word == "millimetre" || word == "millimetres" || word == "millimeter" ||
      word == "millimeters") {
    return LengthUnit::kMillimetre;
  }
  if (word == "m" || word == "metre" || word == "metres" || word == "meter" || word == "meters") {
    return LengthUnit::kMetre;
  }
  return std::nullopt;
}

PropertyRole VertexRole(std::string_view name) {
  if (name == "x") return PropertyRole::kX;
  if (name == "y") return PropertyRole::kY;
  if (name == "z") return PropertyRole::kZ;
  if (name == "nx") return PropertyRole::kNx;
  if (name == "ny") return PropertyRole::kNy;
  if (name == "nz") return PropertyRole::kNz;
  if (name == "red" || name == "diffuse_red" || name == "r") return PropertyRole::kRed;
  if (name == "green" || name == "diffuse_green" || name == "g") return PropertyRole::kGreen;
  if (name == "blue" || name == "diffuse_blue" || name == "b") return PropertyRole::kBlue;
  if (name == "zone" || name == "label") return PropertyRole::kLabel;
  return PropertyRole::kIgnore;
}

std::string LineError(std::size_t line, std::string_view what) {
  return "line " + std::to_string(line) + ": " + std::string(what);
}

constexpr std::string_view kTypeList = "char, uchar, short, ushort, int, uint, float, double or int8 .. float64";

PlyHeader ParseHeader(const std::filesystem::path& path, std::string_view bytes) {
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n") {
    throw FileError(path, "does not start with 'ply'; expected a PLY file");
  }
  PlyHeader header;
  bool has_format = false;
  bool has_end = false;
  std::size_t pos = 0;
  std::size_t line_number = 0;
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    const std::size_t next = end == std::string_view::npos ? bytes.size() : end + 1;
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view line = bytes.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = next;
    ++line_number;
    if (line_number == 1) continue;  // "ply"
    const std::vector<std::string_view> words = SplitWords(line);
    if (words.empty()) continue;
    const std::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") {
      if (!header.unit_in_comment) header.unit_in_comment = UnitInComment(line);
    } else if (keyword == "format") {
      const std::string rest = words.size() > 1 ? std::string(line.substr(line.find(words[1]))) : std::string();
      if (words.size() != 3 || words[2] != "1.0" ||
          (words[1] != "ascii" && words[1] != "binary_little_endian" && words[1] != "binary_big_endian")) {
        throw FileError(path, LineError(line_number, "format '" + rest +
                                                         "' is not supported; expected ascii, "
                                                         "binary_little_endian or binary_big_endian 1.0"));
      }
      header.format = words[1] == "ascii"                  ? PlyFormat::kAscii
                      : words[1] == "binary_little_endian" ? PlyFormat::kBinaryLittleEndian
                                                           : PlyFormat::kBinaryBigEndian;
      has_format = true;
    } else if (keyword == "element") {
      std::uint64_t count = 0;
      if (words.size() != 3) {
        throw FileError(path, LineError(line_number, "'" + std::string(line) +
                                                         "' is not an element line; expected e.g. 'element vertex 8'"));
      }
      const auto [ptr, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), count);
      if (ec != std::errc{} || ptr != words[2].data() + words[2].size()) {
        throw FileError(path, LineError(line_number, "element " + std::string(words[1]) + " has count '" +
                                                         std::string(words[2]) + "'; expected a whole number"));
      }
      header.elements.push_back({std::string(words[1]), count, {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) {
        throw FileError(path, LineError(line_number, "property before any element; expected 'element <name> <count>' first"));
      }
      PlyElement& element = header.elements.back();
      PlyProperty property;
      const bool is_list = words.size() >= 2 && words[1] == "list";
      if ((is_list && words.size() != 5) || (!is_list && words.size() != 3)) {
        throw FileError(path, LineError(line_number, "'" + std::string(line) +
                                                         "' is not a property line; expected 'property <type> <name>' "
                                                         "or 'property list <count type> <item type> <name>'"));
      }
      property.is_list = is_list;
      property.name = std::string(words.back());
      property.type_name = std::string(words[words.size() - 2]);
      const std::optional<PlyScalar> type = ParseScalarType(property.type_name);
      if (!type) {
        throw FileError(path, LineError(line_number, "property " + property.name + " has type '" + property.type_name +
                                                         "'; expected " + std::string(kTypeList)));
      }
      property.type = *type;
      if (is_list) {
        property.count_type_name = std::string(words[2]);
        const std::optional<PlyScalar> count_type = ParseScalarType(words[2]);
        if (!count_type || !Info(*count_type).is_integer) {
          throw FileError(path, LineError(line_number, "list " + property.name + " has count type '" +
                                                           property.count_type_name +
                                                           "'; expected an integer type (uchar, ushort, uint, ...)"));
        }
        property.count_type = *count_type;
      }
      if (element.name == "vertex" && !is_list) property.role = VertexRole(property.name);
      if (element.name == "face" && is_list && (property.name == "vertex_indices" || property.name == "vertex_index")) {
        if (!Info(property.type).is_integer) {
          throw FileError(path, LineError(line_number, "face list " + property.name + " has item type '" +
                                                           property.type_name + "'; expected an integer type"));
        }
        property.role = PropertyRole::kFaceIndices;
      }
      // A property named twice keeps only its first role.
      for (const PlyProperty& earlier : element.properties) {
        if (earlier.role == property.role) property.role = PropertyRole::kIgnore;
      }
      element.properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      has_end = true;
      break;
    } else {
      throw FileError(path, LineError(line_number, "unknown header keyword '" + std::string(keyword) +
                                                       "'; expected format, comment, element, property or end_header"));
    }
  }
  if (!has_end) throw FileError(path, "the header has no 'end_header' line; expected a PLY header");
  if (!has_format) throw FileError(path, "the header has no 'format' line; expected e.g. 'format binary_little_endian 1.0'");
  header.body_offset = pos;
  header.n_header_lines = line_number;

  const auto vertex = std::find_if(header.elements.begin(), header.elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == header.elements.end()) {
    throw FileError(path, "the header declares no 'element vertex'; expected vertices with x, y, z");
  }
  for (const auto& [role, name] : {std::pair{PropertyRole::kX, "x"}, std::pair{PropertyRole::kY, "y"},
                                   std::pair{PropertyRole::kZ, "z"}}) {
    if (std::none_of(vertex->properties.begin(), vertex->properties.end(),
                     [role = role](const PlyProperty& p) { return p.role == role; })) {
      throw FileError(path, std::string("element vertex has no property ") + name + "; expected properties x, y and z");
    }
  }
  for (const PlyElement& element : header.elements) {
    if (element.name != "face" || element.count == 0) continue;
    if (std::none_of(element.properties.begin(), element.properties.end(),
                     [](const PlyProperty& p) { return p.role == PropertyRole::kFaceIndices; })) {
      throw FileError(path, "element face has no 'vertex_indices' list; expected 'property list uchar int vertex_indices'");
    }
  }
  return header;
}

// Where a value is read, for messages: "vertex 4 property y".
struct ValueLocation {
  const PlyElement* element;
  std::uint64_t item;
  const PlyProperty* property;
  bool is_count;  // the list's count rather than an item
};

// The body, as a stream of scalars in either encoding.
class PlyBody {
 public:
  PlyBody(const std::filesystem::path& path, std::string_view bytes, const PlyHeader& header)
      : path_(path), bytes_(bytes), pos_(header.body_offset), format_(header.format),
        line_(header.n_header_lines + 1),
        swap_((header.format == PlyFormat::kBinaryBigEndian) != (std::endian::native == std::endian::big)) {}

  [[nodiscard]] bool IsAscii() const { return format_ == PlyFormat::kAscii; }
  [[nodiscard]] std::size_t BytesLeft() const { return bytes_.size() - pos_; }

  // Reads one value; false when the body has ended. Throws for a malformed ASCII number.
  bool Read(PlyScalar type, const ValueLocation& where, double& value) {
    if (IsAscii()) return ReadAscii(type, where, value);
    const std::size_t n_bytes = Info(type).n_bytes;
    if (BytesLeft() < n_bytes) return false;
    const char* p = bytes_.data() + pos_;
    pos_ += n_bytes;
    switch (type) {
      case PlyScalar::kInt8: value = Load<std::int8_t>(p); break;
      case PlyScalar::kUint8: value = Load<std::uint8_t>(p); break;
      case PlyScalar::kInt16: value = Load<std::int16_t>(p); break;
      case PlyScalar::kUint16: value = Load<std::uint16_t>(p); break;
      case PlyScalar::kInt32: value = Load<std::int32_t>(p); break;
      case PlyScalar::kUint32: value = Load<std::uint32_t>(p); break;
      case PlyScalar::kFloat32: value = static_cast<double>(Load<float>(p)); break;
      case PlyScalar::kFloat64: value = Load<double>(p); break;
    }
    return true;
  }

  // What follows the last element, or nullopt when only whitespace (ASCII) or nothing does.
  [[nodiscard]] std::optional<std::string> Leftover() {
    if (IsAscii()) {
      SkipSpace();
      if (pos_ < bytes_.size()) return "text after the last element (line " + std::to_string(line_) + ") was ignored";
      return std::nullopt;
    }
    if (pos_ < bytes_.size()) return std::to_string(BytesLeft()) + " bytes after the last element were ignored";
    return std::nullopt;
  }

 private:
  template <typename T>
  T Load(const char* p) const {
    std::array<char, sizeof(T)> raw{};
    std::memcpy(raw.data(), p, sizeof(T));
    if (swap_) std::reverse(raw.begin(), raw.end());
    return std::bit_cast<T>(raw);
  }

  void SkipSpace() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (c != ' ' && c != '\t' && c != '\r') {
        break;
      }
      ++pos_;
    }
  }

  bool ReadAscii(PlyScalar type, const ValueLocation& where, double& value) {
    SkipSpace();
    if (pos_ >= bytes_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && bytes_[pos_] != ' ' && bytes_[pos_] != '\t' && bytes_[pos_] != '\r' &&
           bytes_[pos_] != '\n') {
      ++pos_;
    }
    const std::string_view token = bytes_.substr(start, pos_ - start);
    std::string_view digits = token;
    if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
    const char* end = digits.data() + digits.size();
    const PlyScalarInfo& info = Info(type);
    bool ok = false;
    if (info.is_integer) {
      long long integer = 0;
      const auto [ptr, ec] = std::from_chars(digits.data(), end, integer);
      ok = ec == std::errc{} && ptr == end;
      value = static_cast<double>(integer);
      if (!ok) {  // "3.0" for an int is tolerated
        const auto [fptr, fec] = std::from_chars(digits.data(), end, value);
        ok = fec == std::errc{} && fptr == end && std::isfinite(value) && value == std::floor(value);
      }
      ok = ok && value >= info.min && value <= info.max;
    } else {
      const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
      // Out-of-range magnitudes become infinities, which the caller rejects by name.
      if (ec == std::errc::result_out_of_range && ptr == end) {
        value = digits[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
        ok = true;
      } else {
        ok = ec == std::errc{} && ptr == end;
      }
    }
    if (!ok) {
      const std::string type_name = where.is_count ? where.property->count_type_name : where.property->type_name;
      std::string expected = (type_name.front() == 'i' ? "an " : "a ") + type_name;
      if (info.is_integer) {
        expected += " (a whole number from " + std::to_string(static_cast<long long>(info.min)) + " to " +
                    std::to_string(static_cast<long long>(info.max)) + ")";
      }
      throw FileError(path_, LineError(line_, where.element->name + " " + std::to_string(where.item) + " property " +
                                                  where.property->name + (where.is_count ? " count" : "") + " is '" +
                                                  std::string(token) + "'; expected " + expected));
    }
    return true;
  }

  const std::filesystem::path& path_;
  std::string_view bytes_;
  std::size_t pos_;
  PlyFormat format_;
  std::size_t line_;
  bool swap_;
};

std::string PluralName(const PlyElement& element) {
  if (element.name == "vertex") return "vertices";
  if (element.name == "face") return "faces";
  return "'" + element.name + "' elements";
}

// Fewest bytes one item of `element` can take, to cap reservations by what the body can hold.
std::size_t MinItemBytes(const PlyElement& element, bool is_ascii) {
  std::size_t n_bytes = 0;
  for (const PlyProperty& p : element.properties) {
    n_bytes += is_ascii ? 2 : Info(p.is_list ? p.count_type : p.type).n_bytes;
  }
  return std::max<std::size_t>(n_bytes, 1);
}

struct FileTriangle {
  std::int64_t index[3];
  std::uint64_t file_face;
};

std::uint8_t ColorByte(double value, PlyScalar type) {
  const double scaled = Info(type).is_integer ? value : value * 255.0;
  if (!(scaled > 0.0)) return 0;  // also NaN
  return static_cast<std::uint8_t>(std::lround(std::min(scaled, 255.0)));
}

// A `zone`/`label` property as an integer (rounded, NaN as 0, clamped to int32).
std::int32_t LabelValue(double value) {
  if (!(value == value)) return 0;
  const double clamped = std::clamp(value, static_cast<double>(std::numeric_limits<std::int32_t>::min()),
                                    static_cast<double>(std::numeric_limits<std::int32_t>::max()));
  return static_cast<std::int32_t>(std::lround(clamped));
}

}  // namespace

ModelFileContents ReadPly(const std::filesystem::path& path, std::string_view bytes) {
  const PlyHeader header = ParseHeader(path, bytes);
  PlyBody body(path, bytes, header);
  ModelFileContents out;
  out.format = header.format == PlyFormat::kAscii                ? "PLY ascii"
               : header.format == PlyFormat::kBinaryLittleEndian ? "PLY binary_little_endian"
                                                                 : "PLY binary_big_endian";
  out.unit_in_comment = header.unit_in_comment;

  const PlyElement* vertex_element = nullptr;
  const PlyElement* face_element = nullptr;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex" && vertex_element == nullptr) vertex_element = &element;
    if (element.name == "face" && face_element == nullptr) face_element = &element;
  }
  const auto has_role = [](const PlyElement& element, PropertyRole role) {
    return std::any_of(element.properties.begin(), element.properties.end(),
                       [role](const PlyProperty& p) { return p.role == role; });
  };
  const bool has_normals = has_role(*vertex_element, PropertyRole::kNx) &&
                           has_role(*vertex_element, PropertyRole::kNy) && has_role(*vertex_element, PropertyRole::kNz);
  const bool has_colors = has_role(*vertex_element, PropertyRole::kRed) &&
                          has_role(*vertex_element, PropertyRole::kGreen) &&
                          has_role(*vertex_element, PropertyRole::kBlue);
  const bool has_labels = has_role(*vertex_element, PropertyRole::kLabel);
  if (!has_normals && (has_role(*vertex_element, PropertyRole::kNx) || has_role(*vertex_element, PropertyRole::kNy) ||
                       has_role(*vertex_element, PropertyRole::kNz))) {
    out.warnings.push_back("the vertices have only some of nx, ny, nz; their normals were ignored");
  }
  out.n_file_vertices = static_cast<std::size_t>(vertex_element->count);
  out.n_file_faces = face_element != nullptr ? static_cast<std::size_t>(face_element->count) : 0;
  if (vertex_element->count > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw FileError(path, "the header declares " + std::to_string(vertex_element->count) +
                              " vertices; expected at most " + std::to_string(std::numeric_limits<int>::max()));
  }

  Mesh& mesh = out.mesh;
  std::vector<FileTriangle> triangles;
  std::size_t n_small_polygons = 0;
  std::vector<std::int64_t> polygon;
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == vertex_element;
    const bool is_face = &element == face_element;
    if (element.properties.empty()) continue;  // items of no bytes: nothing to read
    const std::uint64_t n_fit = body.BytesLeft() / MinItemBytes(element, body.IsAscii());
    const auto n_reserve = static_cast<std::size_t>(std::min(element.count, n_fit));
    if (is_vertex) {
      mesh.vertices.reserve(n_reserve);
      if (has_normals) mesh.normals.reserve(n_reserve);
      if (has_colors) mesh.colors.reserve(n_reserve);
      if (has_labels) mesh.labels.reserve(n_reserve);
    }
    if (is_face) triangles.reserve(n_reserve);
    for (std::uint64_t item = 0; item < element.count; ++item) {
      Eigen::Vector3f position = Eigen::Vector3f::Zero();
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      Rgb8 color;
      std::int32_t label = 0;
      for (const PlyProperty& property : element.properties) {
        const auto truncated = [&] {
          return FileError(path, "body ends after " + std::to_string(item) + " of " + std::to_string(element.count) +
                                     " " + PluralName(element) + "; the header promised more (truncated file?)");
        };
        double value = 0.0;
        if (!property.is_list) {
          if (!body.Read(property.type, {&element, item, &property, false}, value)) throw truncated();
          const auto as_float = static_cast<float>(value);
          switch (property.role) {
            case PropertyRole::kX: position.x() = as_float; break;
            case PropertyRole::kY: position.y() = as_float; break;
            case PropertyRole::kZ: position.z() = as_float; break;
            case PropertyRole::kNx: normal.x() = as_float; break;
            case PropertyRole::kNy: normal.y() = as_float; break;
            case PropertyRole::kNz: normal.z() = as_float; break;
            case PropertyRole::kRed: color.r = ColorByte(value, property.type); break;
            case PropertyRole::kGreen: color.g = ColorByte(value, property.type); break;
            case PropertyRole::kBlue: color.b = ColorByte(value, property.type); break;
            case PropertyRole::kLabel: label = LabelValue(value); break;
            case PropertyRole::kIgnore:
            case PropertyRole::kFaceIndices: break;
          }
          continue;
        }
        double count_value = 0.0;
        if (!body.Read(property.count_type, {&element, item, &property, true}, count_value)) throw truncated();
        if (count_value < 0.0) {
          throw FileError(path, element.name + " " + std::to_string(item) + " has a " + property.name +
                                    " list of " + std::to_string(static_cast<long long>(count_value)) +
                                    " items; expected a count of 0 or more");
        }
        const auto n_items = static_cast<std::uint64_t>(count_value);
        if (!body.IsAscii() && body.BytesLeft() / Info(property.type).n_bytes < n_items) throw truncated();
        const bool keep = is_face && property.role == PropertyRole::kFaceIndices;
        if (keep) polygon.clear();
        for (std::uint64_t k = 0; k < n_items; ++k) {
          if (!body.Read(property.type, {&element, item, &property, false}, value)) throw truncated();
          if (keep) polygon.push_back(static_cast<std::int64_t>(value));
        }
        if (keep) {
          if (polygon.size() < 3) {
            ++n_small_polygons;
          } else {
            for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
              triangles.push_back({{polygon[0], polygon[k], polygon[k + 1]}, item});
            }
          }
        }
      }
      if (!is_vertex) continue;
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(position[k])) {
          throw FileError(path, NonFiniteCoordinateProblem("vertex", static_cast<std::size_t>(item), position[k]));
        }
      }
      mesh.vertices.push_back(position);
      if (has_normals) mesh.normals.push_back(normal);
      if (has_colors) mesh.colors.push_back(color);
      if (has_labels) mesh.labels.push_back(label);
    }
  }
  if (const std::optional<std::string> leftover = body.Leftover()) out.warnings.push_back(*leftover);
  if (n_small_polygons > 0) {
    out.warnings.push_back(std::to_string(n_small_polygons) + " faces with fewer than 3 vertices were skipped");
  }

  const auto n_vertices = static_cast<std::int64_t>(mesh.vertices.size());
  mesh.faces.reserve(triangles.size());
  for (const FileTriangle& triangle : triangles) {
    for (const std::int64_t index : triangle.index) {
      if (index < 0) {
        throw FileError(path, "face " + std::to_string(triangle.file_face) + " refers to vertex " +
                                  std::to_string(index) + "; expected indices from 0 to " +
                                  std::to_string(n_vertices - 1));
      }
      if (index >= n_vertices) {
        throw FileError(path, "face " + std::to_string(triangle.file_face) + " refers to vertex " +
                                  std::to_string(index) + ", but there are only " + std::to_string(n_vertices) +
                                  " vertices");
      }
    }
    mesh.faces.emplace_back(static_cast<int>(triangle.index[0]), static_cast<int>(triangle.index[1]),
                            static_cast<int>(triangle.index[2]));
  }
  return out;
}

}  // namespace touchtrack
