#pragma once
// A recorded run: samples of (t, z_1..z_r, u, V, active branch), shared by the perturbed-chain
// simulator and the MuJoCo plants, and the measurements every report is built from.
#include <algorithm>
#include <array>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "hosm/law.hpp"

namespace hosm::app {

/// z_1..z_r of one sample, stored inline: recording a sample inside the MuJoCo control
/// callback allocates nothing (a std::vector here cost a malloc and a free per sample).
class SampleState {
 public:
  SampleState() = default;
  SampleState(std::initializer_list<double> v) { assign(v.begin(), v.end()); }
  void assign(const double* first, const double* last) {
    n_ = std::min(static_cast<std::size_t>(last - first), v_.size());
    std::copy(first, first + n_, v_.begin());
  }
  void resize(std::size_t n) { n_ = std::min(n, v_.size()); }
  [[nodiscard]] std::size_t size() const { return n_; }
  [[nodiscard]] bool empty() const { return n_ == 0; }
  [[nodiscard]] double* data() { return v_.data(); }
  [[nodiscard]] const double* data() const { return v_.data(); }
  [[nodiscard]] const double* begin() const { return v_.data(); }
  [[nodiscard]] const double* end() const { return v_.data() + n_; }
  double& operator[](std::size_t i) { return v_[i]; }
  double operator[](std::size_t i) const { return v_[i]; }
  friend bool operator==(const SampleState& a, const SampleState& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  std::array<double, kMaxOrder> v_{};
  std::size_t n_ = 0;
};

struct Sample {
  double t = 0;
  SampleState z;  // z_1..z_r (for a physical plant: s, ṡ, ... relative to the reference)
  double u = 0;           // the control the law produced (held over the control period)
  double V = 0;           // the law's Lyapunov function (NaN where it has none)
  int active = 0;         // switched laws: 0 outer/far law, 1 inner/near law
};

struct Trajectory {
  int r = 0;
  std::vector<Sample> samples;
  bool has_V = false;
  bool switched = false;
};

/// The last time the run enters {|z_i| < threshold for every i} and stays there until the
/// end; nullopt when the final sample is outside the band. Computed from the data only.
[[nodiscard]] std::optional<double> settling_time(const Trajectory& tr, double threshold);

/// max |z_i| over samples with t ≥ t_from, per component.
[[nodiscard]] std::vector<double> max_abs_after(const Trajectory& tr, double t_from);

/// max |u| over the run; |u| of the final sample.
[[nodiscard]] double max_abs_u(const Trajectory& tr);
/// Total variation Σ|u_{k+1} − u_k| divided by the duration (chattering measure).
[[nodiscard]] double control_variation_rate(const Trajectory& tr, double t_from = 0.0);

/// Times at which the active branch changes (switched laws).
[[nodiscard]] std::vector<std::pair<double, int>> branch_switches(const Trajectory& tr);

/// Writes trajectory.csv (header t,z1..zr,u[,V][,active]) atomically, 17 significant digits.
void write_trajectory_csv(const Trajectory& tr, const std::filesystem::path& path);

}  // namespace hosm::app
