#include "sim/trajectory.hpp"

#include <cmath>
#include <cstdio>

#include "report/atomic_file.hpp"

namespace hosm::app {

std::optional<double> settling_time(const Trajectory& tr, double threshold) {
  if (tr.samples.empty()) return std::nullopt;
  auto inside = [&](const Sample& s) {
    for (double zi : s.z)
      if (!(std::fabs(zi) < threshold)) return false;
    return true;
  };
  std::size_t k = tr.samples.size();
  if (!inside(tr.samples[k - 1])) return std::nullopt;
  while (k > 0 && inside(tr.samples[k - 1])) --k;
  return tr.samples[k].t;  // first sample of the final stretch inside the band
}

std::vector<double> max_abs_after(const Trajectory& tr, double t_from) {
  std::vector<double> m(static_cast<std::size_t>(tr.r), 0.0);
  for (const auto& s : tr.samples)
    if (s.t >= t_from)
      for (std::size_t i = 0; i < s.z.size() && i < m.size(); ++i) m[i] = std::max(m[i], std::fabs(s.z[i]));
  return m;
}

double max_abs_u(const Trajectory& tr) {
  double m = 0;
  for (const auto& s : tr.samples) m = std::max(m, std::fabs(s.u));
  return m;
}

double control_variation_rate(const Trajectory& tr, double t_from) {
  double tv = 0, t0 = NAN, t1 = NAN;
  const Sample* prev = nullptr;
  for (const auto& s : tr.samples) {
    if (s.t < t_from) continue;
    if (prev) tv += std::fabs(s.u - prev->u);
    if (std::isnan(t0)) t0 = s.t;
    t1 = s.t;
    prev = &s;
  }
  return (t1 > t0) ? tv / (t1 - t0) : 0.0;
}

std::vector<std::pair<double, int>> branch_switches(const Trajectory& tr) {
  std::vector<std::pair<double, int>> out;
  for (std::size_t k = 1; k < tr.samples.size(); ++k)
    if (tr.samples[k].active != tr.samples[k - 1].active) out.emplace_back(tr.samples[k].t, tr.samples[k].active);
  return out;
}

void write_trajectory_csv(const Trajectory& tr, const std::filesystem::path& path) {
  write_atomically(path, [&](std::ostream& out) {
    out << "t";
    for (int i = 1; i <= tr.r; ++i) out << ",z" << i;
    out << ",u";
    if (tr.has_V) out << ",V";
    if (tr.switched) out << ",active";
    out << '\n';
    char buf[32];
    auto num = [&](double v) {
      std::snprintf(buf, sizeof buf, "%.17g", v);
      out << buf;
    };
    for (const auto& s : tr.samples) {
      num(s.t);
      for (double zi : s.z) out << ',', num(zi);
      out << ',';
      num(s.u);
      if (tr.has_V) out << ',', num(s.V);
      if (tr.switched) out << ',' << s.active;
      out << '\n';
    }
  });
}

}  // namespace hosm::app
