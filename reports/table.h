// An in-memory table rendered as GitHub Markdown, CSV (RFC 4180, docs/file-formats.md dialect) and
// LaTeX (booktabs rules), so that every table of a report exists in the three forms from one
// source.
//
// A column has a header, an optional unit and a number format. Cells are numbers, strings or empty.
// Markdown and LaTeX show numbers with the column's format; CSV always writes the shortest text
// that reads back to the same double (FormatDouble), because a CSV is for further processing, not
// reading. Headers read "header (unit)" in every form. Non-finite numbers show as "nan"/"inf" in
// CSV and as an em dash in Markdown and LaTeX.
//
// Escaping: Markdown escapes \ ` * _ [ ] < > | ~ so that text shows literally; LaTeX escapes
// \ { } _ % & # $ ^ ~ < > | and writes a leading minus of a number as $-$; CSV quotes a field
// holding , " CR or LF and doubles its quotes. Line breaks inside a cell become spaces in Markdown
// and LaTeX.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aerosens::reports {

// How numbers of one column are shown in Markdown and LaTeX.
struct NumberFormat {
  enum class Style {
    kFixed,       // printf %.Nf
    kScientific,  // printf %.Ne
    kGeneral,     // printf %.Ng (N significant digits)
    kInteger,     // rounded to the nearest integer
  };
  Style style = Style::kGeneral;
  int precision = 4;       // digits after the point (fixed, scientific) or significant (general)
  bool show_plus = false;  // "+0.03" instead of "0.03" (error levels)

  static NumberFormat Fixed(int digits, bool plus = false) { return {Style::kFixed, digits, plus}; }
  static NumberFormat Scientific(int digits) { return {Style::kScientific, digits, false}; }
  static NumberFormat General(int digits) { return {Style::kGeneral, digits, false}; }
  static NumberFormat Integer() { return {Style::kInteger, 0, false}; }
};

// Text of `v` in `format`; "nan", "inf" or "-inf" when not finite; never "-0".
std::string FormatNumber(double v, const NumberFormat& format);

// Factor levels as labels ("-0.15", "0", "+0.03"): `significant` digits, a sign on non-zero values;
// a level smaller than 1e-9 times the largest magnitude (the rounding residue of start + i * step)
// shows as "0".
std::vector<std::string> LevelLabels(const std::vector<double>& levels, int significant = 4);

struct TableColumn {
  std::string header;  // shown text, e.g. "vertical RMSE"
  std::string unit;    // e.g. "m/s"; empty for dimensionless or text columns
  NumberFormat format;
};

// A cell: empty, a number or a text. Converts implicitly from double and strings so that rows can
// be written as brace lists: table.AddRow({"CL0", 0.03, TableCell()}).
class TableCell {
 public:
  TableCell() = default;
  TableCell(double number) : kind_(Kind::kNumber), number_(number) {}  // NOLINT(runtime/explicit)
  TableCell(std::string text)
      : kind_(Kind::kText), text_(std::move(text)) {}            // NOLINT(runtime/explicit)
  TableCell(const char* text) : TableCell(std::string(text)) {}  // NOLINT(runtime/explicit)

  bool is_empty() const { return kind_ == Kind::kEmpty; }
  bool is_number() const { return kind_ == Kind::kNumber; }
  bool is_text() const { return kind_ == Kind::kText; }
  double number() const { return number_; }
  const std::string& text() const { return text_; }

 private:
  enum class Kind { kEmpty, kNumber, kText };
  Kind kind_ = Kind::kEmpty;
  double number_ = 0.0;
  std::string text_;
};

class Table {
 public:
  Table() = default;
  explicit Table(std::string caption) : caption_(std::move(caption)) {}

  const std::string& caption() const { return caption_; }
  void set_caption(std::string caption) { caption_ = std::move(caption); }

  // Adds a column; returns its index. Columns must all be added before the first row, and their
  // header texts must differ (std::logic_error otherwise).
  std::size_t AddColumn(std::string header, std::string unit = "", NumberFormat format = {});
  // Adds a row; it must have exactly one cell per column (std::logic_error otherwise).
  void AddRow(std::vector<TableCell> cells);

  const std::vector<TableColumn>& columns() const { return columns_; }
  const std::vector<std::vector<TableCell>>& rows() const { return rows_; }
  std::size_t num_rows() const { return rows_.size(); }

  // "header (unit)" or "header".
  static std::string HeaderText(const TableColumn& column);

 private:
  std::string caption_;
  std::vector<TableColumn> columns_;
  std::vector<std::vector<TableCell>> rows_;
};

// Escapes text for the three forms (see the header comment).
std::string EscapeMarkdown(const std::string& text);
std::string EscapeLatex(const std::string& text);

// A GitHub-flavoured Markdown pipe table (no caption; text columns left-, number columns
// right-aligned).
std::string RenderMarkdown(const Table& table);
// CSV: a header row, then one record per row.
std::string RenderCsv(const Table& table);
// A booktabs tabular (needs \usepackage{booktabs}), with the caption as a leading comment.
std::string RenderLatex(const Table& table);

// Paths of a table written in the three forms.
struct TableFiles {
  std::filesystem::path markdown, csv, latex;
};
// Writes <stem>.md, <stem>.csv and <stem>.tex atomically (AtomicFile).
TableFiles WriteTable(const Table& table, const std::filesystem::path& stem);

}  // namespace aerosens::reports
