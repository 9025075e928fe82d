#include "model/ply_check.h"

#include <algorithm>

#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {
namespace {

struct Property {
  bool is_list = false;
  int count_size = 0;  // bytes of the list length (lists only)
  int value_size = 0;  // bytes of one value
};

struct Element {
  std::string name;
  long count = 0;
  std::vector<Property> properties;
};

int typeSize(const std::string& type) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},   {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},   {"ushort", 2},
      {"int16", 2},  {"uint16", 2}, {"int", 4},    {"uint", 4},    {"int32", 4},   {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

uint64_t readUnsigned(const char* p, int size, bool big_endian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const uint8_t byte = static_cast<uint8_t>(p[big_endian ? i : size - 1 - i]);
    v = (v << 8) | byte;
  }
  return v;
}

}  // namespace

void checkPlyStructure(const std::filesystem::path& path) {
  const std::string bytes = readFile(path);
  if (bytes.compare(0, 3, "ply") != 0 && bytes.compare(0, 3, "PLY") != 0) return;
  auto fail = [&](const std::string& problem) { throw DataError(ErrorKind::kBadModel, path, "", problem); };
  const size_t header_end = bytes.find("end_header");
  if (header_end == std::string::npos) fail("PLY header has no end_header");
  size_t body = bytes.find('\n', header_end);
  if (body == std::string::npos) fail("PLY header is not terminated by a newline");
  ++body;
  std::istringstream header(bytes.substr(0, header_end));
  std::string line, format;
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      words >> format;
    } else if (keyword == "element") {
      Element e;
      if (!(words >> e.name >> e.count) || e.count < 0) fail("bad element line: " + line);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) fail("property before any element");
      std::string type;
      words >> type;
      Property p;
      if (type == "list") {
        std::string count_type, value_type;
        words >> count_type >> value_type;
        p.is_list = true;
        p.count_size = typeSize(count_type);
        p.value_size = typeSize(value_type);
      } else {
        p.value_size = typeSize(type);
      }
      if (p.value_size == 0 || (p.is_list && p.count_size == 0)) fail("unknown property type: " + line);
      elements.back().properties.push_back(p);
    }
  }
  if (format == "ascii") {
    // One line per element entry; a truncated file has fewer lines than the header promises.
    long needed = 0;
    for (const Element& e : elements) needed += e.count;
    long lines = 0;
    std::istringstream data(bytes.substr(body));
    while (std::getline(data, line)) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
    }
    if (lines < needed) {
      fail("truncated: the header promises " + std::to_string(needed) + " data lines, the file has " +
           std::to_string(lines));
    }
    return;
  }
  if (format != "binary_little_endian" && format != "binary_big_endian") fail("unknown PLY format '" + format + "'");
  const bool big_endian = format == "binary_big_endian";
  // Before walking the entries: every entry takes at least its fixed-size properties and its
  // lists' counts, so a count the file cannot hold is truncation, found without looping over
  // (or letting assimp allocate for) billions of entries.
  size_t least = 0;
  for (const Element& e : elements) {
    size_t entry = 0;
    for (const Property& p : e.properties) entry += p.is_list ? p.count_size : p.value_size;
    const size_t left = bytes.size() - std::min(bytes.size(), body + least);
    if (entry > 0 && static_cast<uint64_t>(e.count) > left / entry) {
      fail("truncated: the header promises " + std::to_string(e.count) + " entries of element '" + e.name +
           "' (at least " + std::to_string(entry) + " bytes each), the file has " + std::to_string(left) +
           " bytes left for them");
    }
    least += entry * static_cast<size_t>(e.count);
  }
  size_t offset = body;
  for (const Element& e : elements) {
    for (long i = 0; i < e.count; ++i) {
      for (const Property& p : e.properties) {
        if (!p.is_list) {
          offset += p.value_size;
          continue;
        }
        if (offset + p.count_size > bytes.size()) {
          fail("truncated: element '" + e.name + "' entry " + std::to_string(i) + " of " + std::to_string(e.count) +
               " runs past the end of the file (" + std::to_string(bytes.size()) + " bytes)");
        }
        const uint64_t n = readUnsigned(bytes.data() + offset, p.count_size, big_endian);
        offset += p.count_size + n * p.value_size;
      }
      if (offset > bytes.size()) {
        fail("truncated: element '" + e.name + "' entry " + std::to_string(i) + " of " +
             std::to_string(e.count) + " runs past the end of the file (" + std::to_string(bytes.size()) +
             " bytes)");
      }
    }
  }
}

}  // namespace lchf
