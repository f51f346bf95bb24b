#pragma once
// The paper's global-trajectory table (ATE RMSE and median per sequence and method) regenerated
// from a folder of `rall track` runs, beside the paper's real-radar values, NEES and timing.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rall/tools/table_document.hpp"

namespace rall::tools {

// The column names; tracking_columns() lists them in the table's order.
inline constexpr char kOurRoColumn[] = "Our RO";
inline constexpr char kMadKfColumn[] = "MAD-KF";
inline constexpr char kMclColumn[] = "MCL(F_L1+L2)";
inline constexpr char kRallColumn[] = "RaLL(F_L1+L2)";
inline constexpr char kRallL3Column[] = "RaLL(F_L1+L2,L3)";

// The table's columns, in order: Our RO, MAD-KF, MCL(F_L1+L2), RaLL(F_L1+L2), RaLL(F_L1+L2,L3).
const std::vector<std::string>& tracking_columns();

// The column of a run from its report's method (never from its label):
//   Our RO           filter ro (measurement none; any other is ignored)
//   MAD-KF           filter kf,  measurement mad (any training)
//   MCL(F_L1+L2)     filter mcl, measurement net, training l12 or null
//   RaLL(F_L1+L2)    filter kf,  measurement net, training l12
//   RaLL(F_L1+L2,L3) filter kf,  measurement net, training l12_l3
// nullopt for any other combination.
std::optional<std::string> tracking_column(const std::string& filter,
                                           const std::string& measurement,
                                           const std::optional<std::string>& training);

// The label `rall track` writes into a report's method: its column, or for a run the table has
// no column for (MAD with the particle filter, a learned run whose training is unknown or not
// the column's) a name of the same form. `training` "" is unknown.
std::string method_label(const std::string& filter, const std::string& measurement,
                         const std::string& training);

// The paper's name of the real sequence a run's sequence stands for: "oxford-sim-02" ->
// "Oxford-02", "dcc-sim-02" -> "DCC-02", "kaist-02" -> "KAIST-02", "riverside-sim-01" ->
// "Riverside-01". nullopt for names of no paper dataset or without a two-digit number.
std::optional<std::string> paper_sequence_name(const std::string& sequence);

// Every subfolder of runs_dir holding a report.json; a folder without one, or a run of a method
// with no column (e.g. MCL on MAD), is skipped with a warning on stderr. The table:
// {"rows": {sequence: {column: {"trans_rmse_m", "trans_median_m", "rot_rmse_deg",
// "rot_median_deg", "ate_align", "nees_mean" (or null), "diverged", "frames", "frame_range",
// "length_m", "timing_ms_per_frame", "radar_source", "run": folder name}}},
// "row_order": [sequences: Oxford, DCC, KAIST, Riverside, then others], "columns": [present
// columns, in tracking_columns() order], "radar_source": "simulated" | "real" | "mixed",
// "inputs": [{"path", "sha256"}]}. The four ATE values and nees_mean may be null (a NaN).
// Throws base::InputError for a malformed report (naming the file and the key; a KF on the
// network with training null is one), for two runs in one (sequence, column) cell (naming both
// folders), and when no run is left.
nlohmann::json build_tracking_table(const std::filesystem::path& runs_dir);

// The document: RMSE and median tables (translation m / rotation °) with the paper's value for
// the corresponding real sequence beside each paper method, a NEES table for the KF columns,
// whether the paper's ordering by translation RMSE holds per sequence, and per-module timing
// (frame-weighted over each column's runs) beside the paper's. The simulated-radar banner when
// any run's radar is simulated. paper_values may be null: then no paper columns.
TableDocument tracking_table_document(const nlohmann::json& table,
                                      const nlohmann::json& paper_values);

// render_markdown(tracking_table_document(table, paper_values)).
std::string render_tracking_markdown(const nlohmann::json& table,
                                     const nlohmann::json& paper_values);

// Whether RaLL(F_L1+L2,L3) <= RaLL(F_L1+L2) <= MCL(F_L1+L2) < Our RO holds by translation RMSE
// over the columns a table row ({column: cell}) has: "holds (...)", "does not hold: ..." naming
// each broken link, or "cannot be checked (...)" with fewer than two of those columns.
std::string ordering_verdict(const nlohmann::json& row);

// Writes out_dir/tracking_table.json (the table with "provenance"), tracking_table.md and
// tracking_table.tex (booktabs) atomically; an empty paper_values_path means no paper columns.
// Returns 0.
int run_table_tracking(const std::filesystem::path& runs_dir, const std::filesystem::path& out_dir,
                       const std::filesystem::path& paper_values_path);

}  // namespace rall::tools
