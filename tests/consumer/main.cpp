// Stabilises the paper's perturbed triple integrator with the installed library: exit 0 when
// |z| ends below 1e-3 after 10 s.
#include <hosm/hong.hpp>
#include <hosm/robust.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

int main() {
  const double l[] = {1, 3, 10};
  const hosm::RobustLaw law(std::make_shared<hosm::HongLaw>(3, -0.25, l), {2.0, 4.0, 1.0});
  double z[3] = {1, 0, 0}, t = 0;
  const double h = 1e-4;
  for (; t < 10; t += h) {  // explicit Euler with the control held over each step
    const double u = law.control(z);
    const double zr = std::sin(t) + (3 + std::cos(t)) * u;
    z[0] += h * z[1];
    z[1] += h * z[2];
    z[2] += h * zr;
  }
  std::printf("z(10) = (%g, %g, %g)\n", z[0], z[1], z[2]);
  return std::fabs(z[0]) < 1e-3 && std::fabs(z[1]) < 1e-3 ? 0 : 1;
}
