#include "clients/cli/text_table.hpp"

#include "services/common/error.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ostream>

namespace swarmtwin::cli {

namespace {
// Display width of a UTF-8 string: counts code points, not bytes.
std::size_t Width(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// A number, optionally followed by a percent sign ("12.5", "-3", "80.0 %"): right-aligned.
bool LooksNumeric(const std::string& s) {
  std::string text = s;
  while (!text.empty() && (text.back() == '%' || text.back() == ' ')) text.pop_back();
  if (text.empty()) return false;
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}
}  // namespace

void TextTable::AddRow(std::vector<std::string> row) {
  SWARMTWIN_DEMAND(row.size() == header_.size());
  rows_.push_back(std::move(row));
}

void TextTable::Print(std::ostream& out, const std::string& title) const {
  std::vector<std::size_t> widths(header_.size(), 0);
  for (std::size_t c = 0; c < header_.size(); ++c) widths[c] = Width(header_[c]);
  for (const auto& row : rows_) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], Width(row[c]));
  }
  auto line = [&](const std::vector<std::string>& cells, bool header) {
    std::string text;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string pad(widths[c] - Width(cells[c]), ' ');
      const bool right = !header && numbers_right_ && LooksNumeric(cells[c]);
      if (c > 0) text += "  ";
      text += right ? pad + cells[c] : cells[c] + (c + 1 < cells.size() ? pad : "");
    }
    out << text << '\n';
  };
  if (!title.empty()) out << title << '\n';
  line(header_, true);
  std::vector<std::string> rule;
  for (const auto w : widths) rule.emplace_back(w, '-');
  line(rule, true);
  for (const auto& row : rows_) line(row, false);
}

std::string Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, format, args);
  va_end(args);
  return out;
}

}  // namespace swarmtwin::cli
