#pragma once
// A report's tables as text: a grid of cells, the first row its header, written as Markdown,
// HTML, CSV or LaTeX (the paper's tables are meant to be pasted into a paper).
#include <string>
#include <vector>

namespace ihm::scoring::internal {

using TextTable = std::vector<std::vector<std::string>>;

std::string Escape(const std::string& text);    // for HTML: < > &
std::string CsvField(const std::string& text);  // quoted where it holds , " or a newline

std::string MarkdownOf(const TextTable& table);
std::string HtmlOf(const TextTable& table, const std::string& caption);
std::string CsvOf(const TextTable& table);
// A booktabs table (\toprule, \midrule, \bottomrule) in a table environment with the caption;
// LaTeX's special characters are escaped, "%" and "_" included.
std::string LatexOf(const TextTable& table, const std::string& caption);

}  // namespace ihm::scoring::internal
