#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rall/tools/table_document.hpp"

using namespace rall::tools;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

TableDocument small_document() {
  TableDocument doc;
  doc.title = "Title";
  doc.banner = "Simulated radar. Not the paper's data.";
  doc.intro = {"Intro one.", "Intro two."};
  TableSection section;
  section.heading = "Errors (m / °)";
  section.paragraphs = {"Before the grid."};
  section.grid.header = {"Name", "Value", "Note"};
  section.grid.align = {ColumnAlign::kLeft, ColumnAlign::kRight, ColumnAlign::kLeft};
  section.grid.rows = {{"a|b", "1.00", "x"}, {"c", "2.00"}};
  section.bullets = {"first", "second"};
  section.after_notes = {"After."};
  section.label = "tab:errors";
  TableSection prose;
  prose.heading = "Prose only";
  prose.paragraphs = {"No grid here."};
  doc.sections = {section, prose};
  return doc;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// The booktabs text of a one-section document with one cell.
std::string latex_of_cell(const std::string& cell) {
  TableDocument doc;
  TableSection section;
  section.heading = "h";
  section.grid.header = {"c"};
  section.grid.rows = {{cell}};
  doc.sections = {section};
  return render_booktabs(doc);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(TableDocumentMarkdown, SmallDocumentRendersExactly) {
  EXPECT_EQ(render_markdown(small_document()),
            "# Title\n"
            "\n"
            "> **Simulated radar.** Not the paper's data.\n"
            "\n"
            "Intro one.\n"
            "\n"
            "Intro two.\n"
            "\n"
            "## Errors (m / °)\n"
            "\n"
            "Before the grid.\n"
            "\n"
            "| Name | Value | Note |\n"
            "|---|---:|---|\n"
            "| a\\|b | 1.00 | x |\n"
            "| c | 2.00 |  |\n"
            "\n"
            "- first\n"
            "- second\n"
            "\n"
            "After.\n"
            "\n"
            "## Prose only\n"
            "\n"
            "No grid here.\n");
}

TEST(TableDocumentMarkdown, DefaultAlignmentIsFirstLeftOthersRight) {
  TableDocument doc;
  TableSection section;
  section.grid.header = {"a", "b", "c"};
  doc.sections = {section};
  EXPECT_EQ(render_markdown(doc), "| a | b | c |\n|---|---:|---:|\n");
}

TEST(TableDocumentBooktabs, RulesInOrderAndColumnSpec) {
  const std::string tex = render_booktabs(small_document());
  const std::size_t top = tex.find("\\toprule");
  const std::size_t mid = tex.find("\\midrule");
  const std::size_t bottom = tex.find("\\bottomrule");
  ASSERT_NE(top, std::string::npos) << tex;
  ASSERT_NE(mid, std::string::npos) << tex;
  ASSERT_NE(bottom, std::string::npos) << tex;
  EXPECT_LT(top, mid);
  EXPECT_LT(mid, bottom);
  EXPECT_EQ(count(tex, "\\begin{table}[t]"), 1u);  // the prose-only section has no table
  EXPECT_NE(tex.find("\\begin{tabular}{l r l}\n\\toprule\nName & Value & Note \\\\\n\\midrule\n"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find("\\caption{Errors (m / \\textdegree{})}\n\\label{tab:errors}"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find("\\usepackage{booktabs}"), std::string::npos);
  EXPECT_NE(tex.find("\\usepackage{textcomp}"), std::string::npos);
  EXPECT_NE(tex.find("\\par\\footnotesize \\textbf{Simulated radar.} Not the paper's data."),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find("% Before the grid."), std::string::npos);
  EXPECT_NE(tex.find("% - first"), std::string::npos);
  EXPECT_NE(tex.find("% Prose only"), std::string::npos);
  EXPECT_EQ(tex.back(), '\n');
  EXPECT_NE(tex.substr(tex.size() - 2), "\n\n");
}

TEST(TableDocumentBooktabs, EscapesSpecialsAndMapsSymbols) {
  EXPECT_NE(latex_of_cell("a_b & 50%").find("a\\_b \\& 50\\% \\\\"), std::string::npos);
  EXPECT_NE(latex_of_cell("3 °").find("3 \\textdegree{} \\\\"), std::string::npos);
  EXPECT_NE(latex_of_cell("±4").find("$\\pm$4 \\\\"), std::string::npos);
  EXPECT_NE(latex_of_cell("$#{}~^\\")
                .find("\\$\\#\\{\\}\\textasciitilde{}\\textasciicircum{}"
                      "\\textbackslash{} \\\\"),
            std::string::npos);
  EXPECT_NE(latex_of_cell("1 † ≤ 2 ≥ 3 × σ θ → 4–5 — µm³ m²")
                .find("1 $\\dagger$ $\\leq$ 2 $\\geq$ 3 $\\times$ $\\sigma$ $\\theta$ "
                      "$\\rightarrow$ 4--5 --- $\\mu$m$^3$ m$^2$ \\\\"),
            std::string::npos);
  EXPECT_NE(latex_of_cell("`a_b` is **met**").find("\\texttt{a\\_b} is \\textbf{met} \\\\"),
            std::string::npos);
  EXPECT_NE(latex_of_cell("one ` and ** stay").find("one ` and ** stay \\\\"), std::string::npos);
  EXPECT_NE(latex_of_cell("naïve").find("naïve \\\\"), std::string::npos);  // passes through
  EXPECT_EQ(latex_of_cell("plain").find("textcomp"), std::string::npos);
}

TEST(TableDocumentBooktabs, RuleBeforeRowLandsBeforeThatRow) {
  TableDocument doc;
  TableSection section;
  section.heading = "h";
  section.grid.header = {"k", "v"};
  section.grid.rows = {{"r0", "0"}, {"r1", "1"}, {"r2", "2"}};
  section.grid.rule_before_row = {0, 2};  // 0: the header's rule already separates it
  doc.sections = {section};
  const std::string tex = render_booktabs(doc);
  EXPECT_NE(tex.find("\\midrule\nr0 & 0 \\\\\nr1 & 1 \\\\\n\\midrule\nr2 & 2 \\\\\n\\bottomrule"),
            std::string::npos)
      << tex;
  EXPECT_EQ(count(tex, "\\midrule"), 2u);
  EXPECT_EQ(render_markdown(doc).find("midrule"), std::string::npos);
}

TEST(TableDocumentBooktabs, BracesBalanceWithSpecialsInCells) {
  TableDocument doc = small_document();
  doc.sections[0].grid.rows.push_back({"{ } `x` **y**", "a_{b}", "θ°"});
  const std::string tex = render_booktabs(doc);
  int depth = 0;
  for (std::size_t i = 0; i < tex.size(); ++i) {
    if (tex[i] == '%' && (i == 0 || tex[i - 1] != '\\')) {  // a comment: to the end of the line
      i = tex.find('\n', i);
      if (i == std::string::npos) break;
      continue;
    }
    if (tex[i] == '\\' && i + 1 < tex.size() && (tex[i + 1] == '{' || tex[i + 1] == '}')) {
      ++i;  // an escaped brace
      continue;
    }
    if (tex[i] == '{') ++depth;
    if (tex[i] == '}') --depth;
    ASSERT_GE(depth, 0) << tex.substr(0, i + 1);
  }
  EXPECT_EQ(depth, 0) << tex;
  EXPECT_EQ(count(tex, "\\begin{"), count(tex, "\\end{"));
}

TEST(TableDocument, SimulatedRadarBannerPerSource) {
  const std::string simulated = simulated_radar_banner("simulated");
  EXPECT_EQ(simulated,
            "Simulated radar. These results are on simulated radar over the release's real maps "
            "and trajectories. They are not the paper's data: the paper's columns are its "
            "real-radar results, shown for scale only.");
  const std::string mixed = simulated_radar_banner("mixed");
  EXPECT_EQ(mixed.rfind("Partly simulated radar. Some of these results are on simulated radar", 0),
            0u)
      << mixed;
  EXPECT_NE(mixed.find("shown for scale only."), std::string::npos);
  EXPECT_EQ(simulated_radar_banner("real"), "");
  EXPECT_EQ(simulated_radar_banner("none"), "");

  TableDocument doc;
  doc.banner = simulated;
  EXPECT_EQ(render_markdown(doc).rfind("> **Simulated radar.** These results are on", 0), 0u);
}

TEST(TableDocument, NumberText) {
  EXPECT_EQ(fixed_text(1.005, 1), "1.0");
  EXPECT_EQ(fixed_text(2.0), "2.00");
  EXPECT_EQ(fixed_text(std::nan("")), "NaN");
  EXPECT_EQ(number_text(json(3.14159), "–", 3), "3.142");
  EXPECT_EQ(number_text(json(nullptr), "NaN"), "NaN");
  EXPECT_EQ(number_text(json(nullptr)), "–");
  EXPECT_EQ(number_text(json("text"), "NaN"), "–");
  const json j = {{"a", {{"b", 1}}}, {"c", 2}};
  EXPECT_EQ(json_lookup(j, {"a", "b"}), 1);
  EXPECT_TRUE(json_lookup(j, {"a", "x"}).is_null());
  EXPECT_TRUE(json_lookup(j, {"c", "b"}).is_null());
}

TEST(TableDocument, WriteTableFilesWritesAllThree) {
  const fs::path dir = fs::path(::testing::TempDir()) / "table_document_files" / "nested";
  fs::remove_all(dir.parent_path());
  const json data = {{"k", 1}};
  write_table_files(dir, "t", data, small_document());
  EXPECT_EQ(read_text(dir / "t.json"), data.dump(2) + "\n");
  EXPECT_EQ(read_text(dir / "t.md"), render_markdown(small_document()));
  EXPECT_EQ(read_text(dir / "t.tex"), render_booktabs(small_document()));
  fs::remove_all(dir.parent_path());
}
