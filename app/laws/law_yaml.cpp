#include "laws/law_yaml.hpp"

#include <stdexcept>

namespace hosm::app {
namespace {

// κ may be written as a fraction ("-1/3") so that −1/r is exact.
double parse_kappa(const YamlRef& node) {
  const std::string text = node.as_string();
  const auto slash = text.find('/');
  if (slash == std::string::npos) return node.as_double();
  try {
    std::size_t a = 0, b = 0;
    const std::string num = text.substr(0, slash), den = text.substr(slash + 1);
    const double n = std::stod(num, &a), d = std::stod(den, &b);
    if (a != num.size() || b != den.size() || d == 0.0) throw std::invalid_argument(text);
    return n / d;
  } catch (const std::exception&) {
    node.fail("expected a number or a fraction such as -1/3, got '" + text + "'");
  }
}

}  // namespace

LawSpec parse_law(const YamlRef& node, int r) {
  node.check_keys({"type", "kappa", "kappa_far", "gains", "c", "inner", "level", "robust", "P", "Q", "tau", "label"});
  LawSpec s;
  s.r = r;
  s.type = node.get_string("type");
  if (auto k = node.maybe("kappa")) s.kappa = parse_kappa(*k);
  if (auto k = node.maybe("kappa_far")) s.kappa_far = parse_kappa(*k);
  s.gains = node.get_doubles("gains");
  s.c = node.get_double("c", 1.0);
  s.inner = node.get_string("inner", std::string("hm"));
  if (auto lv = node.maybe("level")) s.level = lv->as_double();
  s.robust = node.get_bool("robust", true);
  s.P = node.get_double("P", 1.0);
  s.Q = node.get_double("Q", 1.0);
  s.tau = node.get_double("tau", 1.0);
  s.label = node.get_string("label", s.type);
  if (static_cast<int>(s.gains.size()) != r)
    node.child("gains").fail("expected " + std::to_string(r) + " gains for a chain of order " + std::to_string(r) +
                             ", got " + std::to_string(s.gains.size()));
  return s;
}

}  // namespace hosm::app
