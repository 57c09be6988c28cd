#include "scoring/internal/text_table.h"

#include <sstream>

namespace ihm::scoring::internal {
namespace {

std::string LatexEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '%':
      case '_':
      case '&':
      case '#':
      case '$':
      case '{':
      case '}':
        out += '\\';
        out += c;
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string MarkdownOf(const TextTable& table) {
  std::ostringstream md;
  for (std::size_t r = 0; r < table.size(); ++r) {
    md << "|";
    for (const std::string& cell : table[r]) md << (cell.empty() ? "" : " " + cell) << " |";
    md << "\n";
    if (r == 0) {
      md << "|";
      for (std::size_t c = 0; c < table[0].size(); ++c) md << "---|";
      md << "\n";
    }
  }
  return md.str();
}

std::string HtmlOf(const TextTable& table, const std::string& caption) {
  std::ostringstream html;
  html << "<div class=\"wide\"><table><caption>" << Escape(caption) << "</caption>\n";
  for (std::size_t r = 0; r < table.size(); ++r) {
    const char* tag = r == 0 ? "th" : "td";
    html << "<tr>";
    for (const std::string& cell : table[r])
      html << "<" << tag << ">" << Escape(cell) << "</" << tag << ">";
    html << "</tr>\n";
  }
  html << "</table></div>\n";
  return html.str();
}

std::string CsvOf(const TextTable& table) {
  std::ostringstream csv;
  for (const auto& row : table) {
    for (std::size_t c = 0; c < row.size(); ++c)  // a missing value ("–") is an empty field
      csv << (c ? "," : "") << (row[c] == "–" ? "" : CsvField(row[c]));
    csv << "\n";
  }
  return csv.str();
}

std::string LatexOf(const TextTable& table, const std::string& caption) {
  if (table.empty()) return "";
  std::ostringstream tex;
  tex << "% needs \\usepackage{booktabs}\n\\begin{table}\n\\centering\n\\caption{"
      << LatexEscape(caption) << "}\n\\begin{tabular}{l" << std::string(table[0].size() - 1, 'r')
      << "}\n\\toprule\n";
  for (std::size_t r = 0; r < table.size(); ++r) {
    for (std::size_t c = 0; c < table[r].size(); ++c) {
      const std::string& cell = table[r][c];
      tex << (c ? " & " : "") << (cell == "–" ? "--" : LatexEscape(cell));
    }
    tex << " \\\\\n";
    if (r == 0) tex << "\\midrule\n";
  }
  tex << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return tex.str();
}

}  // namespace ihm::scoring::internal
