#pragma once
// One presentation model for every table the harness writes (`rall table ...`, `rall reproduce
// tables`): a document of headed sections, each with prose, an optional grid and bullets. One
// Markdown writer and one booktabs writer render it, so every table family looks the same and
// its .tex is ready to paste into a paper.
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace rall::tools {

enum class ColumnAlign { kLeft, kRight };

// Cell text is plain UTF-8; the writers escape it (Markdown: '|'; LaTeX: & % $ # _ { } ~ ^ and
// the backslash, and the symbols used in our tables: ° ± † ≤ ≥ × σ θ → – — ³ ² µ; inline
// Markdown `code` and **bold** become \texttt and \textbf).
struct TableGrid {
  std::vector<std::string> header;
  std::vector<ColumnAlign> align;  // one per header cell; empty: the first left, then a column
                                   // right when every cell reads as a figure, else left
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> rule_before_row;  // a \midrule (Markdown: nothing) before these rows
};

struct TableSection {
  std::string heading;                   // Markdown "## heading"; LaTeX \caption (empty: title)
  std::vector<std::string> paragraphs;   // before the grid; LaTeX: % comments above the table
  TableGrid grid;                        // no header: no grid
  std::vector<std::string> bullets;      // after the grid; LaTeX: % comments
  std::vector<std::string> after_notes;  // paragraphs after the grid and bullets
  std::string label;                     // LaTeX \label (empty: none)
};

struct TableDocument {
  std::string title;   // Markdown "# title"; LaTeX: a % comment
  std::string banner;  // e.g. the simulated-radar note; Markdown "> **...**"; LaTeX % and a
                       // footnote line under each table
  std::vector<std::string> intro;  // paragraphs under the title
  std::vector<TableSection> sections;
};

std::string render_markdown(const TableDocument& doc);
// One table environment per section with a grid (\toprule, \midrule, \bottomrule; booktabs);
// prose as % comments. Needs \usepackage{booktabs} and, for the symbols, \usepackage{textcomp}
// (the header comment of the output says so).
std::string render_booktabs(const TableDocument& doc);

// Creates dir and writes dir/stem.json (the data, as given), dir/stem.md and dir/stem.tex, each
// atomically.
void write_table_files(const std::filesystem::path& dir, const std::string& stem,
                       const nlohmann::json& data, const TableDocument& doc);

// The simulated-radar banner for a table whose radar_source is "simulated" or "mixed" (empty
// for "real" or "none"); the same words in every table.
std::string simulated_radar_banner(const std::string& radar_source);

// A document with its title, the simulated-radar banner for radar_source and its intro.
TableDocument document_with_banner(std::string title, const std::string& radar_source,
                                   std::vector<std::string> intro);

// The radar_source of a table from its inputs' sources: "none" without any, the one source when
// they agree, else "mixed".
std::string combined_radar_source(const std::set<std::string>& sources);

// Number formatting shared by the tables: "%.{decimals}f", "NaN" for a NaN; for JSON values,
// null_text for null and "–" for a missing or non-numeric value.
std::string fixed_text(double v, int decimals = 2);
std::string number_text(const nlohmann::json& v, const char* null_text = "–", int decimals = 2);
// "trans / rot" from two keys of an object (number_text of each), "–" when it is not an object.
std::string pair_text(const nlohmann::json& j, const char* trans_key, const char* rot_key,
                      const char* null_text = "–");

// j[keys[0]][keys[1]]..., or a null where a key is missing or a level is not an object.
const nlohmann::json& json_lookup(const nlohmann::json& j, std::initializer_list<std::string> keys);

}  // namespace rall::tools
