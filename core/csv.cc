#include "core/csv.h"

#include <cmath>
#include <cstdlib>

#include "core/input_error.h"
#include "core/internal/text_file.h"

namespace ihm {

std::vector<CsvRow> ParseCsv(const std::string& text, const std::string& file) {
  std::vector<CsvRow> rows;
  CsvRow row;
  std::string field;
  bool quoted = false;
  bool row_has_content = false;
  int line = 1;
  row.line = 1;
  auto end_row = [&]() {
    if (row_has_content || !field.empty() || !row.fields.empty()) {
      row.fields.push_back(field);
      rows.push_back(row);
    }
    row = CsvRow{};
    field.clear();
    row_has_content = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      row_has_content = true;
    } else if (c == ',') {
      row.fields.push_back(field);
      field.clear();
      row_has_content = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_row();
      ++line;
      row.line = line;
    } else {
      field += c;
      row_has_content = true;
    }
  }
  if (quoted)
    throw InputError(file + ":" + std::to_string(row.line), "", "unterminated quoted field");
  end_row();
  return rows;
}

std::vector<CsvRow> ReadCsv(const std::filesystem::path& file) {
  return ParseCsv(internal::ReadTextFile(file, "CSV"), file.string());
}

std::vector<double> ParseNumberList(const std::string& text, std::size_t count,
                                    const std::string& where, const std::string& field) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(start, end - start);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? std::string() : item.substr(first, last - first + 1);
    char* parse_end = nullptr;
    const double value = std::strtod(item.c_str(), &parse_end);
    if (item.empty() || parse_end != item.c_str() + item.size() || !std::isfinite(value)) {
      throw InputError(where, field,
                       "\"" + item + "\" is not a finite number (in \"" + text + "\")");
    }
    values.push_back(value);
    start = end + 1;
  }
  if (values.size() != count) {
    throw InputError(where, field,
                     "expected " + std::to_string(count) + " comma-separated numbers, got " +
                         std::to_string(values.size()) + " (\"" + text + "\")");
  }
  return values;
}

}  // namespace ihm
