// PLY meshes (ascii, binary little and big endian): the vertex element's
// x, y, z and the face element's vertex_indices (or vertex_index) list;
// every other property and element is skipped by its declared type.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/byte_reader.h"
#include "io/mesh_decoders.h"
#include "io/text_scanner.h"
#include "rangebrep/errors.h"

namespace rangebrep::io_internal {
namespace {

enum class Format { kAscii, kLittle, kBig };

struct Type {
  int bytes = 0;
  bool is_float = false;
  bool is_signed = false;
};

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type;  // lists only
  Type type;        // the value, or each list entry
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  size_t body = 0;  // offset of the first data byte
};

bool ParseType(std::string_view name, Type* type) {
  struct Named {
    const char* name;
    Type type;
  };
  static const Named kTypes[] = {
      {"char", {1, false, true}},    {"int8", {1, false, true}},
      {"uchar", {1, false, false}},  {"uint8", {1, false, false}},
      {"short", {2, false, true}},   {"int16", {2, false, true}},
      {"ushort", {2, false, false}}, {"uint16", {2, false, false}},
      {"int", {4, false, true}},     {"int32", {4, false, true}},
      {"uint", {4, false, false}},   {"uint32", {4, false, false}},
      {"float", {4, true, true}},    {"float32", {4, true, true}},
      {"double", {8, true, true}},   {"float64", {8, true, true}},
  };
  for (const Named& t : kTypes) {
    if (name == t.name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

Header ParseHeader(const std::string& bytes, const std::string& path) {
  Header header;
  bool have_format = false;
  size_t pos = 0;
  int line_number = 0;
  auto fail = [&](const std::string& problem) {
    throw InputError(path, "PLY header line " + std::to_string(line_number) +
                               ": " + problem);
  };
  for (;;) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) {
      throw InputError(path, "truncated PLY header: no end_header line");
    }
    std::string_view line(bytes.data() + pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<std::string_view> words = Words(line);
    if (line_number == 1) {
      if (words.size() != 1 || words[0] != "ply") {
        fail("not a PLY file (wrong magic)");
      }
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") {
      continue;
    }
    if (words[0] == "end_header") break;
    if (words[0] == "format") {
      if (words.size() < 2) fail("format line without a format");
      if (words[1] == "ascii") {
        header.format = Format::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = Format::kLittle;
      } else if (words[1] == "binary_big_endian") {
        header.format = Format::kBig;
      } else {
        fail("unknown format \"" + std::string(words[1]) + "\"");
      }
      have_format = true;
    } else if (words[0] == "element") {
      int64_t count = 0;
      if (words.size() != 3 || !ParseInt64(words[2], &count) || count < 0) {
        fail("malformed element line (expected \"element NAME COUNT\")");
      }
      header.elements.push_back({std::string(words[1]), count, {}});
    } else if (words[0] == "property") {
      if (header.elements.empty()) fail("property before any element");
      Property property;
      if (words.size() == 5 && words[1] == "list") {
        property.is_list = true;
        if (!ParseType(words[2], &property.count_type) ||
            !ParseType(words[3], &property.type)) {
          fail("unknown property type in list");
        }
        if (property.count_type.is_float) fail("list count must be integer");
        property.name = std::string(words[4]);
      } else if (words.size() == 3) {
        if (!ParseType(words[1], &property.type)) {
          fail("unknown property type \"" + std::string(words[1]) + "\"");
        }
        property.name = std::string(words[2]);
      } else {
        fail("malformed property line");
      }
      header.elements.back().properties.push_back(property);
    } else {
      fail("unknown keyword \"" + std::string(words[0]) + "\"");
    }
  }
  if (!have_format) throw InputError(path, "PLY header has no format line");
  header.body = pos;
  return header;
}

// Reads the values of the body in its format; every value as a double
// (exact for all PLY integer types).
class BodyReader {
 public:
  BodyReader(const std::string& bytes, const Header& header,
             const std::string& path)
      : format_(header.format),
        binary_(std::string_view(bytes).substr(header.body), path, "PLY data"),
        text_(std::string_view(bytes).substr(header.body), path, "PLY data",
              /*comments=*/false),
        path_(path) {}

  size_t remaining() const {
    return format_ == Format::kAscii ? text_.remaining() : binary_.remaining();
  }

  double Value(const Type& type) {
    if (format_ == Format::kAscii) {
      const double value = text_.Double("PLY value");
      if (!type.is_float &&
          (!std::isfinite(value) || value != std::floor(value))) {
        text_.Fail("PLY integer property holds a fraction or non-number");
      }
      return value;
    }
    const bool big = format_ == Format::kBig;
    switch (type.bytes) {
      case 1: {
        const uint8_t u = binary_.U8();
        return type.is_signed ? static_cast<int8_t>(u) : u;
      }
      case 2: {
        const uint16_t u = binary_.U16(big);
        return type.is_signed ? static_cast<int16_t>(u) : u;
      }
      case 4: {
        const uint32_t u = binary_.U32(big);
        if (type.is_float) {
          float f;
          std::memcpy(&f, &u, sizeof f);
          return f;
        }
        return type.is_signed ? static_cast<int32_t>(u) : u;
      }
      default: {
        const uint64_t u = binary_.U64(big);
        double d;
        std::memcpy(&d, &u, sizeof d);
        return d;
      }
    }
  }

  // A list's entry count, refused if it cannot fit in what is left.
  int64_t ListCount(const Property& property) {
    const double count = Value(property.count_type);
    const int64_t min_bytes =
        format_ == Format::kAscii ? 2 : property.type.bytes;
    if (count < 0 || count > static_cast<double>(remaining() / min_bytes + 1)) {
      throw InputError(path_, "truncated PLY data or absurd list length " +
                                  FormatNumber(count) + " in property " +
                                  property.name);
    }
    return static_cast<int64_t>(count);
  }

  void Skip(const Property& property) {
    if (!property.is_list) {
      Value(property.type);
      return;
    }
    const int64_t n = ListCount(property);
    for (int64_t i = 0; i < n; ++i) Value(property.type);
  }

 private:
  Format format_;
  ByteReader binary_;
  TextScanner text_;
  std::string path_;
};

// The least number of bytes one instance of the element can take.
int64_t MinBytes(const Element& element, Format format) {
  int64_t bytes = 0;
  for (const Property& p : element.properties) {
    if (format == Format::kAscii) {
      bytes += 2;  // a digit and a separator
    } else {
      bytes += p.is_list ? p.count_type.bytes : p.type.bytes;
    }
  }
  return bytes;
}

}  // namespace

bool HasPlyMagic(const std::string& bytes) {
  return bytes.compare(0, 4, "ply\n") == 0 ||
         bytes.compare(0, 5, "ply\r\n") == 0;
}

PolygonMesh DecodePly(const std::string& bytes, const std::string& path,
                      int64_t max_elements) {
  const Header header = ParseHeader(bytes, path);

  // Refuse counts the body cannot hold before allocating anything.
  int64_t budget = static_cast<int64_t>(bytes.size() - header.body) + 1;
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  for (const Element& element : header.elements) {
    if (element.count > max_elements) {
      throw InputError(
          path, "absurd PLY element count: " + std::to_string(element.count) +
                    " " + element.name + " (limit " +
                    std::to_string(max_elements) + ")");
    }
    const int64_t min_bytes = MinBytes(element, header.format);
    if (min_bytes > 0 && element.count > budget / min_bytes) {
      throw InputError(path, "truncated PLY data or absurd counts: " +
                                 std::to_string(element.count) + " " +
                                 element.name + " cannot fit in the file");
    }
    budget -= element.count * min_bytes;
    if (element.name == "vertex" && vertex == nullptr) vertex = &element;
    if (element.name == "face" && face == nullptr) face = &element;
  }
  if (vertex == nullptr) {
    throw InputError(path, "PLY file has no vertex element");
  }
  int xyz[3] = {-1, -1, -1};
  for (size_t i = 0; i < vertex->properties.size(); ++i) {
    const Property& p = vertex->properties[i];
    for (int k = 0; k < 3; ++k) {
      if (p.name == std::string(1, static_cast<char>('x' + k))) {
        if (p.is_list) {
          throw InputError(path, "PLY vertex property " + p.name +
                                     " is a list, not a number");
        }
        xyz[k] = static_cast<int>(i);
      }
    }
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
    throw InputError(path, "PLY vertex element lacks x, y or z");
  }
  int indices = -1;
  if (face != nullptr) {
    for (size_t i = 0; i < face->properties.size(); ++i) {
      const Property& p = face->properties[i];
      if (p.name == "vertex_indices" || p.name == "vertex_index") {
        if (!p.is_list || p.type.is_float) {
          throw InputError(path, "PLY face property " + p.name +
                                     " must be a list of integers");
        }
        indices = static_cast<int>(i);
        break;
      }
    }
    if (indices < 0) {
      throw InputError(path, "PLY face element has no vertex_indices list");
    }
  }

  PolygonMesh mesh;
  BodyReader in(bytes, header, path);
  for (const Element& element : header.elements) {
    if (element.properties.empty()) continue;
    const bool is_vertex = &element == vertex;
    const bool is_face = &element == face;
    if (is_vertex) mesh.vertices.resize(static_cast<size_t>(element.count));
    if (is_face) mesh.faces.resize(static_cast<size_t>(element.count));
    for (int64_t e = 0; e < element.count; ++e) {
      for (size_t i = 0; i < element.properties.size(); ++i) {
        const Property& p = element.properties[i];
        const int index = static_cast<int>(i);
        if (is_vertex && !p.is_list &&
            (index == xyz[0] || index == xyz[1] || index == xyz[2])) {
          const double value = in.Value(p.type);
          if (!std::isfinite(value)) {
            throw InputError(path, "PLY vertex " + std::to_string(e) +
                                       " has a non-finite coordinate");
          }
          const int k = index == xyz[0] ? 0 : index == xyz[1] ? 1 : 2;
          mesh.vertices[static_cast<size_t>(e)][k] = value;
        } else if (is_face && index == indices) {
          const int64_t n = in.ListCount(p);
          if (n < 3) {
            throw InputError(path, "PLY face " + std::to_string(e) + " has " +
                                       std::to_string(n) +
                                       " vertices (at least 3 needed)");
          }
          std::vector<int>& loop = mesh.faces[static_cast<size_t>(e)];
          loop.resize(static_cast<size_t>(n));
          for (int64_t k = 0; k < n; ++k) {
            const double v = in.Value(p.type);
            if (v < 0 || v >= static_cast<double>(vertex->count)) {
              throw InputError(
                  path, "PLY face " + std::to_string(e) + ": vertex index " +
                            FormatNumber(v) + " out of range (" +
                            std::to_string(vertex->count) + " vertices)");
            }
            loop[static_cast<size_t>(k)] = static_cast<int>(v);
          }
        } else {
          in.Skip(p);
        }
      }
    }
  }
  return mesh;
}

}  // namespace rangebrep::io_internal
