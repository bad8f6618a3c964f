#include "report/plot.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "report/atomic_file.hpp"

namespace hosm::app {

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

// A string literal for gnuplot (double quotes; enhanced-text specials escaped).
std::string gp_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '@' || c == '&' || c == '~') q += "\\\\";
    q += c;
  }
  return q + "\"";
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
constexpr int kNColors = 8;

std::string header(const std::string& stem, const std::string& what, const std::string& data, int w, int h) {
  std::ostringstream s;
  s << "# " << what << "\n"
    << "# Re-render from this folder: gnuplot " << stem << ".gp   (reads " << data << ")\n"
    << "if (!exists(\"outfile\")) outfile = '" << stem << ".png'\n"
    << "set terminal pngcairo size " << w << "," << h << " enhanced font 'Sans,10'\n"
    << "set output outfile\n"
    << "set datafile separator ','\n"
    << "set datafile missing ''\n"
    << "set grid\n";
  return s.str();
}

}  // namespace

std::optional<std::string> gnuplot_unavailable() {
  static const std::optional<std::string> cached = []() -> std::optional<std::string> {
    FILE* p = ::popen("gnuplot -e \"set terminal pngcairo\" 2>&1", "r");
    if (!p) return std::string("cannot start gnuplot");
    std::string out;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int rc = ::pclose(p);
    if (rc != 0) return std::string("gnuplot is not installed or failed (install gnuplot-nox)") +
                        (out.empty() ? "" : ": " + out);
    if (out.find("unknown") != std::string::npos) return "gnuplot has no pngcairo terminal: " + out;
    return std::nullopt;
  }();
  return cached;
}

void render_gnuplot(const std::filesystem::path& dir, const std::string& stem, const std::string& script) {
  std::filesystem::create_directories(dir);
  write_atomically(dir / (stem + ".gp"), [&](std::ostream& o) { o << script; });
  if (auto why = gnuplot_unavailable()) throw std::runtime_error(*why);
  const std::filesystem::path png = dir / (stem + ".png");
  const std::filesystem::path tmp = temporary_beside(png);
  const std::filesystem::path err = dir / (stem + ".gp.err-" + std::to_string(::getpid()));
  const std::string cmd = "cd " + shell_quote(dir.string()) + " && gnuplot -e " +
                          shell_quote("outfile='" + tmp.filename().string() + "'") + " " + shell_quote(stem + ".gp") +
                          " 2>" + shell_quote(err.filename().string());
  const int rc = std::system(cmd.c_str());
  std::string msg;
  {
    std::ifstream in(err);
    std::ostringstream s;
    s << in.rdbuf();
    msg = s.str();
  }
  std::error_code ec;
  std::filesystem::remove(err, ec);
  if (rc != 0 || !std::filesystem::exists(tmp) || std::filesystem::file_size(tmp) == 0) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("gnuplot failed on " + (dir / (stem + ".gp")).string() + (msg.empty() ? "" : ": " + msg));
  }
  std::filesystem::rename(tmp, png);
}

std::vector<std::filesystem::path> plot_trajectory(const Trajectory& tr, const std::filesystem::path& dir,
                                                   const TrajectoryPlotInfo& info, std::vector<std::string>& warnings) {
  std::vector<std::filesystem::path> out;
  const int r = tr.r;
  const int ucol = r + 2;
  std::ostringstream marks;
  std::size_t nm = 0;
  for (double t : info.switch_times) {
    if (++nm > 20) break;
    marks << "set arrow from " << num(t) << ", graph 0 to " << num(t)
          << ", graph 1 nohead dt 2 lw 1 lc rgb '#888888'\n";
  }
  const std::string title = gp_string(info.title);
  const std::string data = "'" + info.csv + "'";

  auto run = [&](const std::string& stem, const std::string& script) {
    try {
      render_gnuplot(dir, stem, script);
      out.push_back(dir / (stem + ".png"));
    } catch (const std::exception& e) {
      warnings.push_back(std::string("plot ") + stem + ".png not drawn: " + e.what());
    }
  };

  {  // u(t)
    std::ostringstream s;
    s << header("u", "control u(t) of " + info.title, info.csv, 1100, 420) << marks.str() << "set title " << title
      << "\nset xlabel 't (s)'\nset ylabel 'u'\n"
      << "plot " << data << " using 1:" << ucol << " skip 1 with lines lw 1 lc rgb '" << kColors[0]
      << "' title 'u'\n";
    run("u", s.str());
  }
  {  // z(t)
    std::ostringstream s;
    s << header("z", "states z_i(t) of " + info.title, info.csv, 1100, 420) << marks.str() << "set title " << title
      << "\nset xlabel 't (s)'\nset ylabel 'z_i'\nplot ";
    for (int i = 1; i <= r; ++i)
      s << (i > 1 ? ", \\\n     " : "") << data << " using 1:" << i + 1 << " skip 1 with lines lw 1.5 lc rgb '"
        << kColors[(i - 1) % kNColors] << "' title 'z_" << i << "'";
    s << "\n";
    run("z", s.str());
  }
  {  // log10 |z_i|(t)
    std::ostringstream s;
    s << header("logz", "log10|z_i|(t) of " + info.title, info.csv, 1100, 420) << marks.str() << "set title " << title
      << "\nset xlabel 't (s)'\nset ylabel 'log_{10}|z_i|'\n"
      << "lg(x) = (abs(x) > 0) ? log10(abs(x)) : NaN\n"
      << "threshold = " << num(info.threshold) << "\nplot ";
    for (int i = 1; i <= r; ++i)
      s << (i > 1 ? ", \\\n     " : "") << data << " using 1:(lg($" << i + 1 << ")) skip 1 with lines lw 1 lc rgb '"
        << kColors[(i - 1) % kNColors] << "' title 'z_" << i << "'";
    s << ", \\\n     log10(threshold) with lines dt 2 lw 1.5 lc rgb '#000000' title sprintf('threshold %g', threshold)\n";
    run("logz", s.str());
  }
  return out;
}

std::vector<std::filesystem::path> plot_sweep(const std::vector<SweepSeries>& series, const std::filesystem::path& dir,
                                              const std::string& title,
                                              const std::vector<std::pair<double, std::string>>& hlines,
                                              std::vector<std::string>& warnings) {
  std::vector<std::filesystem::path> out;
  double top = 0;
  for (const auto& s : series) top = std::max(top, s.duration);
  std::ostringstream s;
  std::string files;
  for (const auto& sr : series) files += (files.empty() ? "" : ", ") + sr.csv;
  s << header("sweep", "settling time against |z0| (Figure 6 of the paper)", files, 1000, 600)
    << "set title " << gp_string(title) << "\n"
    << "set logscale x\nset format x '10^{%L}'\n"
    << "set xlabel '|z_0| (Euclidean norm of the initial condition)'\nset ylabel 'settling time (s)'\n"
    << "set yrange [0:" << num(top * 1.1) << "]\n"
    << "set key outside below horizontal maxcols 2\n";
  s << "plot ";
  bool first = true;
  int k = 0;
  for (const auto& sr : series) {
    const int nc = sr.r + 1, tc = sr.r + 2, cc = sr.r + 3;
    const std::string col = kColors[k % kNColors];
    const std::string d = "'" + sr.csv + "'";
    if (!first) s << ", \\\n     ";
    first = false;
    s << d << " using " << nc << ":($" << cc << " == 1 ? $" << tc << " : NaN) skip 1 with points pt 7 ps 0.9 lc rgb '"
      << col << "' title " << gp_string(sr.title);
    s << ", \\\n     " << d << " using ($" << cc << " == 0 ? $" << nc << " : NaN):(" << num(sr.duration)
      << ") skip 1 with points pt 8 ps 1.1 lc rgb '" << col << "' title "
      << gp_string(sr.title + ": not settled within " + num(sr.duration) + " s");
    ++k;
  }
  for (const auto& [v, label] : hlines)
    s << ", \\\n     " << num(v) << " with lines dt 2 lw 1.5 lc rgb '#555555' title " << gp_string(label);
  s << "\n";
  try {
    render_gnuplot(dir, "sweep", s.str());
    out.push_back(dir / "sweep.png");
  } catch (const std::exception& e) {
    warnings.push_back(std::string("plot sweep.png not drawn: ") + e.what());
  }
  return out;
}

}  // namespace hosm::app
