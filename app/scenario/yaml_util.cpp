#include "scenario/yaml_util.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace hosm::app {

std::string YamlRef::where() const {
  std::ostringstream s;
  s << file;
  if (line() > 0) s << ':' << line();
  s << ": key '" << (path.empty() ? "<root>" : path) << "'";
  return s.str();
}

void YamlRef::fail(const std::string& what) const { throw InputError(where() + ": " + what); }

bool YamlRef::has(const std::string& key) const { return node.IsMap() && node[key]; }

std::optional<YamlRef> YamlRef::maybe(const std::string& key) const {
  if (!node.IsMap()) fail("expected a map");
  YAML::Node n = node[key];
  if (!n || n.IsNull()) return std::nullopt;
  return YamlRef{n, file, path.empty() ? key : path + "." + key};
}

YamlRef YamlRef::child(const std::string& key) const {
  auto c = maybe(key);
  if (!c) fail("missing required key '" + key + "'");
  return *c;
}

double YamlRef::as_double() const {
  if (!node.IsScalar()) fail("expected a number");
  const std::string text = node.Scalar();
  double v = 0;
  try {
    std::size_t used = 0;
    v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    fail("expected a number, got '" + text + "'");
  }
  if (!std::isfinite(v)) fail("expected a finite number, got '" + text + "'");
  return v;
}

int YamlRef::as_int() const {
  const double v = as_double();
  if (v != std::floor(v) || std::fabs(v) > 1e9) fail("expected an integer, got '" + node.Scalar() + "'");
  return static_cast<int>(v);
}

bool YamlRef::as_bool() const {
  if (!node.IsScalar()) fail("expected true or false");
  const std::string t = node.Scalar();
  if (t == "true" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "no" || t == "off") return false;
  fail("expected true or false, got '" + t + "'");
}

std::string YamlRef::as_string() const {
  if (!node.IsScalar()) fail("expected a string");
  return node.Scalar();
}

std::vector<double> YamlRef::as_doubles() const {
  std::vector<double> out;
  if (node.IsScalar()) return {as_double()};
  if (!node.IsSequence()) fail("expected a list of numbers");
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(YamlRef{node[i], file, path + "[" + std::to_string(i) + "]"}.as_double());
  return out;
}

double YamlRef::get_double(const std::string& key, std::optional<double> dflt) const {
  if (auto c = maybe(key)) return c->as_double();
  if (!dflt) fail("missing required key '" + key + "'");
  return *dflt;
}
int YamlRef::get_int(const std::string& key, std::optional<int> dflt) const {
  if (auto c = maybe(key)) return c->as_int();
  if (!dflt) fail("missing required key '" + key + "'");
  return *dflt;
}
bool YamlRef::get_bool(const std::string& key, std::optional<bool> dflt) const {
  if (auto c = maybe(key)) return c->as_bool();
  if (!dflt) fail("missing required key '" + key + "'");
  return *dflt;
}
std::string YamlRef::get_string(const std::string& key, std::optional<std::string> dflt) const {
  if (auto c = maybe(key)) return c->as_string();
  if (!dflt) fail("missing required key '" + key + "'");
  return *dflt;
}
std::vector<double> YamlRef::get_doubles(const std::string& key, std::optional<std::vector<double>> dflt) const {
  if (auto c = maybe(key)) return c->as_doubles();
  if (!dflt) fail("missing required key '" + key + "'");
  return *dflt;
}

void YamlRef::check_keys(const std::vector<std::string>& known) const {
  if (!node.IsMap()) fail("expected a map");
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& n : known) ok = ok || n == k;
    if (!ok) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      YamlRef{kv.first, file, path.empty() ? k : path + "." + k}.fail("unknown key (known: " + list + ")");
    }
  }
}

namespace {
std::string short_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

double get_positive(const YamlRef& node, const std::string& key, std::optional<double> dflt) {
  const double v = node.get_double(key, dflt);
  if (!(v > 0)) node.child(key).fail("must be > 0, got " + short_number(v));
  return v;
}

double get_non_negative(const YamlRef& node, const std::string& key, std::optional<double> dflt) {
  const double v = node.get_double(key, dflt);
  if (v < 0) node.child(key).fail("must be >= 0, got " + short_number(v));
  return v;
}

YamlRef load_yaml_file(const std::string& file) {
  if (!std::filesystem::exists(file)) throw InputError(file + ": no such file");
  try {
    return YamlRef{YAML::LoadFile(file), file, ""};
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << file << ':' << e.mark.line + 1 << ':' << e.mark.column + 1 << ": YAML syntax error: " << e.msg;
    throw InputError(s.str());
  }
}

}  // namespace hosm::app
