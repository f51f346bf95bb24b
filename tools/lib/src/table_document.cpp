#include "rall/tools/table_document.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <utility>

#include "rall/base/atomic_write.hpp"

namespace rall::tools {

using nlohmann::json;

namespace {

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i == 0 ? "" : separator) + parts[i];
  return out;
}

// Whether a cell reads as a figure: a dash, or text starting with a digit, sign, point or '>'.
bool is_figure(const std::string& cell) {
  if (cell.empty() || cell == "–" || cell == "-" || cell == "NaN") return true;
  const char c = cell.front();
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == '>';
}

ColumnAlign column_align(const TableGrid& grid, std::size_t column) {
  if (column < grid.align.size()) return grid.align[column];
  if (column == 0) return ColumnAlign::kLeft;
  for (const auto& row : grid.rows)
    if (column < row.size() && !is_figure(row[column])) return ColumnAlign::kLeft;
  return ColumnAlign::kRight;
}

// A row with as many cells as the header, so that a short row still makes a well-formed table.
std::vector<std::string> padded(std::vector<std::string> cells, std::size_t width) {
  cells.resize(std::max(width, cells.size()));
  return cells;
}

// "Simulated radar. These results..." -> {"Simulated radar.", " These results..."}; the whole
// text is the first part when it has one sentence.
std::pair<std::string, std::string> split_first_sentence(const std::string& text) {
  const std::size_t end = text.find(". ");
  if (end == std::string::npos) return {text, ""};
  return {text.substr(0, end + 1), text.substr(end + 1)};
}

// ---- Markdown ----

std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string markdown_row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const std::string& cell : cells) out += " " + markdown_cell(cell) + " |";
  return out;
}

std::string markdown_grid(const TableGrid& grid) {
  std::string out = markdown_row(grid.header) + "\n|";
  for (std::size_t c = 0; c < grid.header.size(); ++c) {
    out += column_align(grid, c) == ColumnAlign::kRight ? "---:|" : "---|";
  }
  for (const auto& row : grid.rows) out += "\n" + markdown_row(padded(row, grid.header.size()));
  return out;
}

std::string markdown_bullets(const std::vector<std::string>& bullets) {
  std::vector<std::string> lines;
  for (const std::string& bullet : bullets) lines.push_back("- " + bullet);
  return join(lines, "\n");
}

// ---- LaTeX ----

const std::vector<std::pair<std::string_view, std::string_view>>& latex_symbols() {
  static const std::vector<std::pair<std::string_view, std::string_view>> symbols = {
      {"°", "\\textdegree{}"},
      {"±", "$\\pm$"},
      {"†", "$\\dagger$"},
      {"≤", "$\\leq$"},
      {"≥", "$\\geq$"},
      {"×", "$\\times$"},
      {"σ", "$\\sigma$"},
      {"θ", "$\\theta$"},
      {"→", "$\\rightarrow$"},
      {"–", "--"},
      {"—", "---"},
      {"³", "$^3$"},
      {"²", "$^2$"},
      {"µ", "$\\mu$"},
      {"&", "\\&"},
      {"%", "\\%"},
      {"$", "\\$"},
      {"#", "\\#"},
      {"_", "\\_"},
      {"{", "\\{"},
      {"}", "\\}"},
      {"~", "\\textasciitilde{}"},
      {"^", "\\textasciicircum{}"},
      {"\\", "\\textbackslash{}"}};
  return symbols;
}

// Escapes LaTeX's specials and maps our symbols; inline Markdown is taken literally.
std::string latex_plain(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    bool mapped = false;
    for (const auto& [symbol, latex] : latex_symbols()) {
      if (text.compare(i, symbol.size(), symbol) == 0) {
        out += latex;
        i += symbol.size();
        mapped = true;
        break;
      }
    }
    if (!mapped) out += text[i++];
  }
  return out;
}

// latex_plain, with `code` as \texttt and **bold** as \textbf; an unpaired marker stays literal.
std::string latex_text(std::string_view text) {
  std::string out;
  std::size_t plain_from = 0;
  for (std::size_t i = 0; i < text.size();) {
    const bool code = text[i] == '`';
    const bool bold = text.compare(i, 2, "**") == 0;
    const std::string_view marker = code ? "`" : "**";
    const std::size_t end = code || bold ? text.find(marker, i + marker.size()) : std::string::npos;
    if (end == std::string::npos) {
      i += code || bold ? marker.size() : 1;
      continue;
    }
    const std::string_view inner = text.substr(i + marker.size(), end - i - marker.size());
    out += latex_plain(text.substr(plain_from, i - plain_from));
    out += code ? "\\texttt{" + latex_plain(inner) + "}" : "\\textbf{" + latex_text(inner) + "}";
    i = end + marker.size();
    plain_from = i;
  }
  return out + latex_plain(text.substr(plain_from));
}

// Each line of `text` as a % comment; comments are not typeset, so the text stays as written.
std::string latex_comment(const std::string& text) {
  std::string out = "% ";
  for (char c : text) out += c == '\n' ? std::string("\n% ") : std::string(1, c);
  return out;
}

std::string latex_row(const std::vector<std::string>& cells) {
  std::vector<std::string> escaped;
  for (const std::string& cell : cells) escaped.push_back(latex_text(cell));
  return join(escaped, " & ") + " \\\\";
}

std::string latex_banner(const std::string& banner) {
  const auto [first, rest] = split_first_sentence(banner);
  return "\\textbf{" + latex_text(first) + "}" + latex_text(rest);
}

std::string latex_table(const TableSection& section, const TableDocument& doc) {
  const TableGrid& grid = section.grid;
  const std::string& caption = section.heading.empty() ? doc.title : section.heading;
  std::vector<std::string> spec;
  for (std::size_t c = 0; c < grid.header.size(); ++c) {
    spec.push_back(column_align(grid, c) == ColumnAlign::kRight ? "r" : "l");
  }
  std::vector<std::string> lines = {"\\begin{table}[t]", "\\centering",
                                    "\\caption{" + latex_text(caption) + "}"};
  if (!section.label.empty()) lines.push_back("\\label{" + section.label + "}");
  lines.push_back("\\begin{tabular}{" + join(spec, " ") + "}");
  lines.push_back("\\toprule");
  lines.push_back(latex_row(grid.header));
  lines.push_back("\\midrule");
  for (std::size_t r = 0; r < grid.rows.size(); ++r) {
    const auto& rules = grid.rule_before_row;
    // Row 0 already follows the header's \midrule.
    if (r > 0 && std::find(rules.begin(), rules.end(), r) != rules.end()) {
      lines.push_back("\\midrule");
    }
    lines.push_back(latex_row(padded(grid.rows[r], grid.header.size())));
  }
  lines.push_back("\\bottomrule");
  lines.push_back("\\end{tabular}");
  if (!doc.banner.empty()) lines.push_back("\\par\\footnotesize " + latex_banner(doc.banner));
  lines.push_back("\\end{table}");
  return join(lines, "\n");
}

std::vector<std::string> latex_comments(const std::vector<std::string>& paragraphs,
                                        const std::string& prefix = "") {
  std::vector<std::string> out;
  for (const std::string& p : paragraphs) out.push_back(latex_comment(prefix + p));
  return out;
}

void append(std::vector<std::string>& blocks, const std::vector<std::string>& more) {
  blocks.insert(blocks.end(), more.begin(), more.end());
}

}  // namespace

std::string render_markdown(const TableDocument& doc) {
  std::vector<std::string> blocks;
  if (!doc.title.empty()) blocks.push_back("# " + doc.title);
  if (!doc.banner.empty()) {
    const auto [first, rest] = split_first_sentence(doc.banner);
    blocks.push_back("> **" + first + "**" + rest);
  }
  append(blocks, doc.intro);
  for (const TableSection& section : doc.sections) {
    if (!section.heading.empty()) blocks.push_back("## " + section.heading);
    append(blocks, section.paragraphs);
    if (!section.grid.header.empty()) blocks.push_back(markdown_grid(section.grid));
    if (!section.bullets.empty()) blocks.push_back(markdown_bullets(section.bullets));
    append(blocks, section.after_notes);
  }
  return join(blocks, "\n\n") + "\n";
}

std::string render_booktabs(const TableDocument& doc) {
  std::vector<std::string> blocks;
  if (!doc.title.empty()) blocks.push_back(latex_comment(doc.title));
  if (!doc.banner.empty()) blocks.push_back(latex_comment(doc.banner));
  append(blocks, latex_comments(doc.intro));
  for (const TableSection& section : doc.sections) {
    const bool has_grid = !section.grid.header.empty();
    if (!has_grid && !section.heading.empty()) blocks.push_back(latex_comment(section.heading));
    append(blocks, latex_comments(section.paragraphs));
    if (has_grid) blocks.push_back(latex_table(section, doc));
    if (!section.bullets.empty())
      blocks.push_back(join(latex_comments(section.bullets, "- "), "\n"));
    append(blocks, latex_comments(section.after_notes));
  }
  const std::string body = join(blocks, "\n\n");
  const bool needs_textcomp = body.find("\\textdegree") != std::string::npos;
  const std::string header =
      "% Generated by rall (tools/lib table_document); do not edit by hand.\n"
      "% Needs \\usepackage{booktabs}" +
      std::string(needs_textcomp ? " and \\usepackage{textcomp}" : "") + ".";
  return header + (body.empty() ? "" : "\n\n" + body) + "\n";
}

void write_table_files(const std::filesystem::path& dir, const std::string& stem, const json& data,
                       const TableDocument& doc) {
  std::filesystem::create_directories(dir);
  base::write_text_atomically(dir / (stem + ".json"), data.dump(2) + "\n");
  base::write_text_atomically(dir / (stem + ".md"), render_markdown(doc));
  base::write_text_atomically(dir / (stem + ".tex"), render_booktabs(doc));
}

std::string simulated_radar_banner(const std::string& radar_source) {
  const char* const over_real_maps =
      " on simulated radar over the release's real maps and trajectories. They are not the "
      "paper's data: the paper's columns are its real-radar results, shown for scale only.";
  if (radar_source == "simulated") {
    return std::string("Simulated radar. These results are") + over_real_maps;
  }
  if (radar_source == "mixed") {
    return std::string("Partly simulated radar. Some of these results are") + over_real_maps;
  }
  return "";
}

TableDocument document_with_banner(std::string title, const std::string& radar_source,
                                   std::vector<std::string> intro) {
  TableDocument doc;
  doc.title = std::move(title);
  doc.banner = simulated_radar_banner(radar_source);
  doc.intro = std::move(intro);
  return doc;
}

std::string combined_radar_source(const std::set<std::string>& sources) {
  if (sources.empty()) return "none";
  return sources.size() == 1 ? *sources.begin() : "mixed";
}

std::string fixed_text(double v, int decimals) {
  if (std::isnan(v)) return "NaN";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string number_text(const json& v, const char* null_text, int decimals) {
  if (v.is_number()) return fixed_text(v.get<double>(), decimals);
  return v.is_null() ? null_text : "–";
}

std::string pair_text(const json& j, const char* trans_key, const char* rot_key,
                      const char* null_text) {
  if (!j.is_object()) return "–";
  return number_text(j.value(trans_key, json()), null_text) + " / " +
         number_text(j.value(rot_key, json()), null_text);
}

const json& json_lookup(const json& j, std::initializer_list<std::string> keys) {
  static const json null;
  const json* node = &j;
  for (const std::string& key : keys) {
    if (!node->is_object() || !node->contains(key)) return null;
    node = &(*node)[key];
  }
  return *node;
}

}  // namespace rall::tools
