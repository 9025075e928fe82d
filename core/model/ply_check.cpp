#include "model/ply_check.h"

#include <algorithm>

#include <cstring>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {
namespace {

struct Property {
  std::string name;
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
  auto fail = [&](const std::string& problem) { throw DataError(ErrorKind::kBadModel, path, "", problem); };
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  const bool magic = bytes.compare(0, 3, "ply") == 0 || bytes.compare(0, 3, "PLY") == 0;
  // A .ply that is not one would go to every other importer of assimp, some of which hung on
  // such bytes (found by tests/fuzz).
  if (!magic && extension == ".ply") fail("not a PLY file: it does not start with 'ply'");
  if (!magic) return;
  // end_header on a line of its own, and a header of printable text only: a control character
  // (a vertical tab before end_header) made assimp read the header differently and loop.
  size_t header_end = std::string::npos;
  for (size_t at = bytes.find("\nend_header"); at != std::string::npos; at = bytes.find("\nend_header", at + 1)) {
    const size_t after = at + 11;
    if (after == bytes.size() || bytes[after] == '\n' || bytes[after] == '\r') {
      header_end = at + 1;
      break;
    }
  }
  if (header_end == std::string::npos) fail("PLY header has no end_header line");
  for (size_t i = 0; i < header_end; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c > 0x7e)
      fail("PLY header holds a control or non-ASCII character at byte " + std::to_string(i));
  }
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
      // One format line, as the PLY specification has it: a second one switched the reader
      // from text to binary mid-header, and assimp leaked on what followed (found by tests/fuzz).
      if (!format.empty()) fail("the PLY header gives its format twice");
      words >> format;
      if (format.empty()) fail("bad format line: " + line);
    } else if (keyword == "element") {
      Element e;
      std::string rest;
      if (!(words >> e.name >> e.count) || e.count < 0 || (words >> rest)) fail("bad element line: " + line);
      if (std::any_of(elements.begin(), elements.end(), [&](const Element& o) { return o.name == e.name; }))
        fail("element '" + e.name.substr(0, 40) + "' is declared twice");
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
      std::string rest;
      if (!(words >> p.name) || (words >> rest)) fail("bad property line: " + line);
      if (p.value_size == 0 || (p.is_list && p.count_size == 0)) fail("unknown property type: " + line);
      elements.back().properties.push_back(p);
    } else if (keyword != "ply" && keyword != "PLY" && keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      // Anything else is a damaged header; assimp's readers hung on some (found by tests/fuzz).
      fail("unknown PLY header line: " + line.substr(0, 80));
    }
  }
  const auto vertex = std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) fail("the PLY header declares no vertex element");
  for (const char* axis : {"x", "y", "z"}) {
    if (std::none_of(vertex->properties.begin(), vertex->properties.end(), [&](const Property& p) { return p.name == axis; }))
      fail(std::string("the vertex element has no property ") + axis);
  }
  // An element whose entries have no properties holds nothing the file can bound (a property
  // line run into the element line left one: assimp then spent seconds per hundred thousand).
  for (const Element& e : elements) {
    if (e.count > 0 && e.properties.empty()) fail("element '" + e.name + "' has entries but no properties");
  }
  if (format == "ascii") {
    // One line per element entry, with exactly the numbers its properties call for: assimp's
    // reader misreads other lines (and leaks on its error paths), so they never reach it. Its
    // reader separates numbers by spaces and tabs only: a vertical tab or form feed, which
    // std::istream takes as a space too, misaligned it and it leaked (found by tests/fuzz).
    for (size_t i = body; i < bytes.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(bytes[i]);
      if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c > 0x7e)
        fail("ASCII PLY data holds a control or non-ASCII character at byte " + std::to_string(i));
      // A carriage return only as a CRLF line end: assimp ends a line at a lone one, which
      // splits an entry in two and misaligns the rest (found by tests/fuzz).
      if (c == '\r' && (i + 1 == bytes.size() || bytes[i + 1] != '\n'))
        fail("ASCII PLY data holds a carriage return that does not end a line at byte " + std::to_string(i));
    }
    // The entries read in place (the bytes are checked above: the only separators left within
    // a line are spaces, tabs and a CRLF's carriage return): an istringstream per line and a
    // string per number took twice as long as assimp's own reading of the file (8 LINEMOD
    // meshes, 11 MB of ASCII: 0.2 s of every `lchf detect`).
    const char* at = bytes.data() + body;
    const char* const data_end = bytes.data() + bytes.size();
    auto isBlank = [](std::string_view l) { return l.find_first_not_of(" \t\r") == std::string_view::npos; };
    auto readLine = [&]() {  // the next line (without its '\n'); at == data_end afterwards at the end
      const char* newline = static_cast<const char*>(std::memchr(at, '\n', static_cast<size_t>(data_end - at)));
      const char* line_end = newline != nullptr ? newline : data_end;
      const std::string_view l(at, static_cast<size_t>(line_end - at));
      at = newline != nullptr ? newline + 1 : data_end;
      return l;
    };
    auto nextLine = [&](const Element& e, long i) {
      while (at < data_end) {
        const std::string_view l = readLine();
        if (!isBlank(l)) return l;
      }
      fail("truncated: the header promises " + std::to_string(e.count) + " entries of element '" + e.name +
           "', the file ends at entry " + std::to_string(i));
      return std::string_view();  // (fail throws)
    };
    // The next whitespace-separated word of `words` (consumed), empty when none is left.
    auto nextWord = [](std::string_view* words) {
      const size_t begin = words->find_first_not_of(" \t\r");
      if (begin == std::string_view::npos) {
        *words = {};
        return std::string_view();
      }
      size_t end = words->find_first_of(" \t\r", begin);
      if (end == std::string_view::npos) end = words->size();
      const std::string_view word = words->substr(begin, end - begin);
      words->remove_prefix(end);
      return word;
    };
    auto number = [&](std::string_view* words, const Element& e, long i) {
      const std::string_view token = nextWord(words);
      if (token.empty()) fail("element '" + e.name + "' entry " + std::to_string(i) + " has too few values");
      // assimp's number reader takes no '+' sign: "+3" as a face's corner count misaligned its
      // faces and its triangulation aborted the process (found by tests/fuzz).
      if (token[0] == '+') fail("element '" + e.name + "' entry " + std::to_string(i) + ": a '+' sign ('" + std::string(token.substr(0, 40)) + "')");
      // strtod stops at the separator (or the string's terminating NUL) after the token.
      char* end = nullptr;
      const double v = std::strtod(token.data(), &end);
      if (end != token.data() + token.size() || !std::isfinite(v))
        fail("element '" + e.name + "' entry " + std::to_string(i) + ": '" + std::string(token.substr(0, 40)) + "' is not a number");
      return v;  // (finite and whole)
    };
    for (const Element& e : elements) {
      for (long i = 0; i < e.count; ++i) {
        std::string_view words = nextLine(e, i);
        for (const Property& p : e.properties) {
          if (!p.is_list) {
            number(&words, e, i);
            continue;
          }
          const double n = number(&words, e, i);
          if (n < 0 || n != std::floor(n) || n > 1e6)
            fail("element '" + e.name + "' entry " + std::to_string(i) + ": a list length of " + std::to_string(n));
          for (long k = 0; k < static_cast<long>(n); ++k) number(&words, e, i);
        }
        if (!nextWord(&words).empty()) fail("element '" + e.name + "' entry " + std::to_string(i) + " has more values than its properties");
      }
    }
    // Nothing after the last entry: assimp read such lines as more entries.
    while (at < data_end) {
      if (!isBlank(readLine())) fail("ASCII PLY data goes on after the entries its header declares");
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
  long vertex_count = 0;
  for (const Element& e : elements)
    if (e.name == "vertex") vertex_count = e.count;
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
        const bool corners = e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (corners && offset + p.count_size + n * p.value_size <= bytes.size()) {
          // A face has 3 or more corners, each an index of a vertex: assimp's post-processing
          // aborted the process on others (found by tests/fuzz).
          if (n < 3) fail("face " + std::to_string(i) + " has " + std::to_string(n) + " corners");
          for (uint64_t k = 0; k < n; ++k) {
            const uint64_t index = readUnsigned(bytes.data() + offset + p.count_size + k * p.value_size, p.value_size, big_endian);
            if (index >= static_cast<uint64_t>(vertex_count))
              fail("face " + std::to_string(i) + " uses vertex " + std::to_string(index) + " of " + std::to_string(vertex_count));
          }
        }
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
