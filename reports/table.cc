#include "reports/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/common/atomic_file.h"
#include "core/common/csv.h"

namespace aerosens::reports {
namespace {

constexpr const char* kMarkdownMissing = "\u2014";  // em dash
constexpr const char* kLatexMissing = "---";

bool IsNumberColumn(const Table& table, std::size_t col) {
  for (const auto& row : table.rows()) {
    if (row[col].is_number()) return true;
  }
  return false;
}

std::string CellText(const TableCell& cell, const NumberFormat& format) {
  if (cell.is_number()) return FormatNumber(cell.number(), format);
  return cell.text();
}

std::string WithoutLineBreaks(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

}  // namespace

std::string FormatNumber(double v, const NumberFormat& format) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  const int precision = std::max(0, std::min(format.precision, 17));
  switch (format.style) {
    case NumberFormat::Style::kFixed:
      std::snprintf(buffer, sizeof buffer, format.show_plus ? "%+.*f" : "%.*f", precision, v);
      break;
    case NumberFormat::Style::kScientific:
      std::snprintf(buffer, sizeof buffer, format.show_plus ? "%+.*e" : "%.*e", precision, v);
      break;
    case NumberFormat::Style::kGeneral:
      std::snprintf(buffer, sizeof buffer, format.show_plus ? "%+.*g" : "%.*g",
                    std::max(1, precision), v);
      break;
    case NumberFormat::Style::kInteger:
      std::snprintf(buffer, sizeof buffer, format.show_plus ? "%+.0f" : "%.0f", std::round(v));
      break;
  }
  std::string text = buffer;
  // A value that rounds to zero shows without a sign ("-0.00" and "+0.00" read as "0.00").
  bool all_zero = true;
  for (char c : text) {
    if (c >= '1' && c <= '9') all_zero = false;
    if (c == 'e') break;
  }
  if (all_zero && (text[0] == '-' || text[0] == '+')) text.erase(0, 1);
  return text;
}

std::vector<std::string> LevelLabels(const std::vector<double>& levels, int significant) {
  double scale = 0.0;
  for (double v : levels) {
    if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
  }
  std::vector<std::string> labels;
  labels.reserve(levels.size());
  for (double v : levels) {
    const double snapped = std::abs(v) <= 1e-9 * scale ? 0.0 : v;
    labels.push_back(
        FormatNumber(snapped, NumberFormat{NumberFormat::Style::kGeneral, significant, true}));
  }
  return labels;
}

std::size_t Table::AddColumn(std::string header, std::string unit, NumberFormat format) {
  if (!rows_.empty()) throw std::logic_error("Table::AddColumn after the first row");
  TableColumn column{std::move(header), std::move(unit), format};
  // One name per column, so that pandas and R read the CSV form unambiguously.
  for (const TableColumn& c : columns_) {
    if (HeaderText(c) == HeaderText(column))
      throw std::logic_error("Table::AddColumn: column '" + HeaderText(column) + "' twice");
  }
  columns_.push_back(std::move(column));
  return columns_.size() - 1;
}

void Table::AddRow(std::vector<TableCell> cells) {
  if (cells.size() != columns_.size()) {
    throw std::logic_error("Table::AddRow: " + std::to_string(cells.size()) + " cells for " +
                           std::to_string(columns_.size()) + " columns");
  }
  rows_.push_back(std::move(cells));
}

std::string Table::HeaderText(const TableColumn& column) {
  return column.unit.empty() ? column.header : column.header + " (" + column.unit + ")";
}

std::string EscapeMarkdown(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : WithoutLineBreaks(text)) {
    switch (c) {
      case '\\':
      case '`':
      case '*':
      case '_':
      case '[':
      case ']':
      case '<':
      case '>':
      case '|':
      case '~':
        out += '\\';
        [[fallthrough]];
      default:
        out += c;
    }
  }
  return out;
}

std::string EscapeLatex(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : WithoutLineBreaks(text)) {
    switch (c) {
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '<':
        out += "\\textless{}";
        break;
      case '>':
        out += "\\textgreater{}";
        break;
      case '|':
        out += "\\textbar{}";
        break;
      case '{':
      case '}':
      case '_':
      case '%':
      case '&':
      case '#':
      case '$':
        out += '\\';
        out += c;
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string RenderMarkdown(const Table& table) {
  const auto& columns = table.columns();
  std::string out = "|";
  for (const auto& column : columns) out += " " + EscapeMarkdown(Table::HeaderText(column)) + " |";
  out += "\n|";
  for (std::size_t c = 0; c < columns.size(); ++c)
    out += IsNumberColumn(table, c) ? " ---: |" : " :--- |";
  out += "\n";
  for (const auto& row : table.rows()) {
    out += "|";
    for (std::size_t c = 0; c < columns.size(); ++c) {
      std::string text;
      if (row[c].is_number()) {
        const double v = row[c].number();
        text = std::isfinite(v) ? FormatNumber(v, columns[c].format) : kMarkdownMissing;
      } else {
        text = EscapeMarkdown(CellText(row[c], columns[c].format));
      }
      out += " " + text + " |";
    }
    out += "\n";
  }
  return out;
}

std::string RenderCsv(const Table& table) {
  const auto& columns = table.columns();
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) out += ',';
    out += CsvQuote(Table::HeaderText(columns[c]));
  }
  out += '\n';
  for (const auto& row : table.rows()) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) out += ',';
      if (row[c].is_number()) {
        out += FormatDouble(row[c].number());
      } else if (row[c].is_text()) {
        out += CsvQuote(row[c].text());
      }
    }
    out += '\n';
  }
  return out;
}

std::string RenderLatex(const Table& table) {
  const auto& columns = table.columns();
  std::string out;
  if (!table.caption().empty()) out += "% " + WithoutLineBreaks(table.caption()) + "\n";
  out += "% Requires \\usepackage{booktabs}.\n\\begin{tabular}{";
  for (std::size_t c = 0; c < columns.size(); ++c) out += IsNumberColumn(table, c) ? 'r' : 'l';
  out += "}\n\\toprule\n";
  for (std::size_t c = 0; c < columns.size(); ++c) {
    out += (c > 0 ? " & " : "") + EscapeLatex(Table::HeaderText(columns[c]));
  }
  out += " \\\\\n\\midrule\n";
  for (const auto& row : table.rows()) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) out += " & ";
      if (row[c].is_number()) {
        if (!std::isfinite(row[c].number())) {
          out += kLatexMissing;
          continue;
        }
        std::string text = FormatNumber(row[c].number(), columns[c].format);
        if (text[0] == '-') text = "$-$" + text.substr(1);
        if (text[0] == '+') text = "$+$" + text.substr(1);
        out += text;
      } else {
        out += EscapeLatex(CellText(row[c], columns[c].format));
      }
    }
    out += " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n";
  return out;
}

TableFiles WriteTable(const Table& table, const std::filesystem::path& stem) {
  TableFiles files;
  files.markdown = stem;
  files.markdown += ".md";
  files.csv = stem;
  files.csv += ".csv";
  files.latex = stem;
  files.latex += ".tex";
  WriteFileAtomically(files.markdown, RenderMarkdown(table));
  WriteFileAtomically(files.csv, RenderCsv(table));
  WriteFileAtomically(files.latex, RenderLatex(table));
  return files;
}

}  // namespace aerosens::reports
