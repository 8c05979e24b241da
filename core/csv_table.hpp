#pragma once
/// @file
/// The one reader of the workbench's CSV tables (trajectories, histories):
/// comma-separated, `#` comment lines and blank lines skipped, fields
/// trimmed of blanks, a trailing comma is a trailing empty field, the first
/// non-comment line the header. Numbers are read by csvNumber, which refuses
/// empty fields, trailing text, overflow (1e400) and inf/nan, naming the
/// file, line and column (InputError).
#include <string>
#include <vector>

namespace srw {

struct CsvRow {
  int line = 0;  ///< 1-based line number in the file
  std::vector<std::string> fields;
};

struct CsvTable {
  std::string source;  ///< file name, for messages
  CsvRow header;       ///< empty fields when the text has no header line
  std::vector<CsvRow> rows;
  /// "line N (header)", for messages about the header.
  std::string headerWhere() const;
};

/// Splits `text` into header and rows; every row must have the header's
/// number of fields (InputError naming the line otherwise).
CsvTable parseCsvTable(const std::string& text, const std::string& source);

/// The whole text of an input file; InputError "is a directory, not a file"
/// or "cannot open the file".
std::string readInputText(const std::string& file_name);

/// Reads the file (readInputText) and parses it.
CsvTable readCsvTable(const std::string& file_name);

/// The number in field `column` of `row` (the column named from the header).
double csvNumber(const CsvTable& table, const CsvRow& row, std::size_t column);

}  // namespace srw
