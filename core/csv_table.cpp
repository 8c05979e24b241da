#include "core/csv_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/input_error.hpp"

namespace srw {
namespace {

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

std::string CsvTable::headerWhere() const { return "line " + std::to_string(header.line) + " (header)"; }

CsvTable parseCsvTable(const std::string& text, const std::string& source) {
  CsvTable table;
  table.source = source;
  std::istringstream stream(text);
  std::string line;
  int line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;
    CsvRow row{line_number, splitFields(content)};
    if (table.header.fields.empty()) {
      table.header = std::move(row);
      continue;
    }
    if (row.fields.size() != table.header.fields.size())
      throw InputError(source, "line " + std::to_string(line_number),
                       "expected " + std::to_string(table.header.fields.size()) + " fields (as the header), got " +
                           std::to_string(row.fields.size()));
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::string readInputText(const std::string& file_name) {
  std::error_code error;
  if (std::filesystem::is_directory(file_name, error)) throw InputError(file_name, "", "is a directory, not a file");
  std::ifstream in(file_name, std::ios::binary);
  if (!in) throw InputError(file_name, "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CsvTable readCsvTable(const std::string& file_name) { return parseCsvTable(readInputText(file_name), file_name); }

double csvNumber(const CsvTable& table, const CsvRow& row, std::size_t column) {
  const std::string& field = row.fields.at(column);
  const std::string where = "line " + std::to_string(row.line) + ", column '" + table.header.fields.at(column) + "'";
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(field.c_str(), &end);
  if (field.empty() || end != field.c_str() + field.size())
    throw InputError(table.source, where, "expected a finite number, got '" + field + "'");
  if (errno == ERANGE && std::abs(value) > 1.0)
    throw InputError(table.source, where, "'" + field + "' overflows a double (the largest is about 1.8e308)");
  if (!std::isfinite(value)) throw InputError(table.source, where, "must be a finite number, got '" + field + "'");
  return value;  // an underflow to (near) zero is a harmless rounding
}

}  // namespace srw
