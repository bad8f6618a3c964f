#pragma once
// Figures through gnuplot (terminal pngcairo). Every picture X.png comes with the script X.gp
// that drew it and the data file it reads (trajectory.csv, sweep*.csv), all in the same
// folder, so a user can restyle it:   cd renders/<name> && gnuplot u.gp
// The scripts write to `outfile` if defined (gnuplot -e "outfile='...'"), else to X.png; we
// render to a temporary name and rename, so a failed render leaves no half-written picture.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/trajectory.hpp"

namespace hosm::app {

/// Empty when gnuplot with the pngcairo terminal is usable, else why not.
[[nodiscard]] std::optional<std::string> gnuplot_unavailable();

/// Writes dir/<stem>.gp (atomically) and renders dir/<stem>.png. Throws std::runtime_error
/// with gnuplot's message on failure (the .gp stays, the .png is not created).
void render_gnuplot(const std::filesystem::path& dir, const std::string& stem, const std::string& script);

struct TrajectoryPlotInfo {
  std::string title;          // scenario name and law
  std::string csv = "trajectory.csv";
  double threshold = 1e-4;    // drawn on the log plot
  std::vector<double> switch_times;  // vertical marks (switched laws)
};

/// u(t) (u.png), z(t) (z.png), log10|z_i|(t) (logz.png) like the paper's figures. Returns the
/// pictures written; gnuplot failures are returned as warnings instead of thrown.
std::vector<std::filesystem::path> plot_trajectory(const Trajectory& tr, const std::filesystem::path& dir,
                                                   const TrajectoryPlotInfo& info, std::vector<std::string>& warnings);

struct SweepSeries {
  std::string csv;    // file name in the output folder
  std::string title;  // legend
  int r = 3;          // columns: z0_1..z0_r, norm, settling_time, converged
  double duration = 20;
};

/// Settling time against |z0| (log x), one series per scenario; not-settled runs are drawn at
/// the top (y = duration) with open triangles. Horizontal marks: hlines (value, label).
std::vector<std::filesystem::path> plot_sweep(const std::vector<SweepSeries>& series, const std::filesystem::path& dir,
                                              const std::string& title,
                                              const std::vector<std::pair<double, std::string>>& hlines,
                                              std::vector<std::string>& warnings);

}  // namespace hosm::app
