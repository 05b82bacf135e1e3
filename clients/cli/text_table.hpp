#pragma once
/// Plain-text tables for the CLI: a header row, aligned columns, numbers right-aligned.

#include <iosfwd>
#include <string>
#include <vector>

namespace swarmtwin::cli {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  /// A row must have as many cells as the header (SWARMTWIN_DEMAND).
  void AddRow(std::vector<std::string> row);
  /// Writes the table with two spaces between columns; a title line first if not empty.
  void Print(std::ostream& out, const std::string& title = {}) const;
  bool empty() const { return rows_.empty(); }
  /// Numbers are right-aligned unless this is off (key/value tables read better left-aligned).
  void set_numbers_right(bool right) { numbers_right_ = right; }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  bool numbers_right_{true};
};

/// printf-style formatting into a std::string.
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace swarmtwin::cli
