#include "dataset/results_csv.h"

#include <cctype>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {
namespace {

constexpr const char* kHeader = kResultsCsvHeader;

std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

double parseNumber(const std::filesystem::path& path, const std::string& entry, const std::string& text) {
  size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  while (used < text.size() && std::isspace(static_cast<unsigned char>(text[used]))) ++used;
  if (used == 0 || used != text.size()) {
    throw DataError(ErrorKind::kWrongType, path, entry, "'" + text + "' is not a number");
  }
  if (!std::isfinite(value)) throw DataError(ErrorKind::kNonFinite, path, entry, "number is not finite");
  return value;
}

std::vector<double> parseNumbers(const std::filesystem::path& path, const std::string& entry,
                                 const std::string& text, size_t expected) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string token;
  while (in >> token) values.push_back(parseNumber(path, entry, token));
  if (values.size() != expected) {
    throw DataError(ErrorKind::kWrongCount, path, entry,
                    "expected " + std::to_string(expected) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

}  // namespace

std::vector<ResultRow> readResultsCsv(const std::filesystem::path& path) {
  const std::string text = readFile(path);
  std::istringstream in(text);
  std::string line;
  std::vector<ResultRow> rows;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a byte-order mark
    if (line_number == 1 && !line.empty() && std::isalpha(static_cast<unsigned char>(line[0]))) {
      // A header: the BOP one, or the columns are not what the rows would be read as.
      if (line != kHeader)
        throw DataError(ErrorKind::kInvalidValue, path, "line 1", "the header must be '" + std::string(kHeader) + "', not '" +
                                                                     line.substr(0, 200) + "'");
      continue;
    }
    const std::string entry = "line " + std::to_string(line_number);
    const std::vector<std::string> fields = splitOn(line, ',');
    if (fields.size() != 7) {
      throw DataError(ErrorKind::kWrongCount, path, entry,
                      "expected 7 comma-separated fields, got " + std::to_string(fields.size()));
    }
    ResultRow row;
    // Ids are whole numbers an int holds: 2.2e23 was cast to int (undefined; found by tests/fuzz)
    // and 0.5 read as 0.
    auto id = [&](const std::string& what, const std::string& field) {
      const double v = parseNumber(path, entry + " " + what, field);
      if (!(v >= 0.0 && v <= 2147483647.0) || v != std::floor(v))
        throw DataError(ErrorKind::kInvalidValue, path, entry + " " + what, "must be a whole number from 0 to 2147483647");
      return static_cast<int>(v);
    };
    row.scene_id = id("scene_id", fields[0]);
    row.im_id = id("im_id", fields[1]);
    row.obj_id = id("obj_id", fields[2]);
    row.score = parseNumber(path, entry + " score", fields[3]);
    const std::vector<double> r = parseNumbers(path, entry + " R", fields[4], 9);
    const std::vector<double> t = parseNumbers(path, entry + " t", fields[5], 3);
    row.time_s = parseNumber(path, entry + " time", fields[6]);
    Eigen::Matrix3d rotation;
    rotation << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    if (!checkRotation(rotation).isRotation(kStoredRotationTolerance)) {
      throw DataError(ErrorKind::kNotARotation, path, entry + " R", "not a rotation matrix");
    }
    row.cam_from_model = Rigid3d(nearestRotation(rotation), Eigen::Vector3d(t[0], t[1], t[2]));
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::string> resultsCsvRowLines(const std::filesystem::path& path) {
  std::istringstream in(readFile(path));
  std::vector<std::string> lines;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    if (line.empty()) continue;
    if (line_number == 1 && std::isalpha(static_cast<unsigned char>(line[0]))) continue;  // the header
    lines.push_back(line);
  }
  return lines;
}

void writeResultsCsv(const std::filesystem::path& path, const std::vector<ResultRow>& rows) {
  std::string out = std::string(kHeader) + "\n";
  char buffer[64];
  auto num = [&](double v) {
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return std::string(buffer);
  };
  for (const ResultRow& row : rows) {
    out += std::to_string(row.scene_id) + "," + std::to_string(row.im_id) + "," +
           std::to_string(row.obj_id) + "," + num(row.score) + ",";
    for (int i = 0; i < 9; ++i) {
      if (i > 0) out += ' ';
      out += num(row.cam_from_model.rotation(i / 3, i % 3));
    }
    out += ',';
    for (int i = 0; i < 3; ++i) {
      if (i > 0) out += ' ';
      out += num(row.cam_from_model.translation(i));
    }
    out += "," + num(row.time_s) + "\n";
  }
  writeFileAtomically(path, out);
}

}  // namespace lchf
