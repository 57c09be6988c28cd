#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace ihm {

struct CsvRow {
  int line = 0;  // 1-based line number where the row starts
  std::vector<std::string> fields;
};

// RFC 4180 CSV: comma-separated, double-quoted fields may hold commas and "" for a quote, CRLF
// or LF line ends. Throws InputError (file:line) on an unterminated quote.
std::vector<CsvRow> ParseCsv(const std::string& text, const std::string& file);
std::vector<CsvRow> ReadCsv(const std::filesystem::path& file);

// Parses "a,b,c" (spaces allowed) into exactly `count` finite numbers; throws InputError naming
// `where` and `field` otherwise.
std::vector<double> ParseNumberList(const std::string& text, std::size_t count,
                                    const std::string& where, const std::string& field);

}  // namespace ihm
