#include "quadlab/io/config.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "quadlab/core/error.h"

namespace quadlab::io {

// ---------------------------------------------------------------------------------------------
// Units
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s², for grams-force
constexpr double kPi = 3.14159265358979323846;

const std::vector<Unit>& unit_table() {
  static const std::vector<Unit> table = {
      {"s", "time", 1.0, "seconds"},
      {"ms", "time", 1e-3, "milliseconds"},
      {"us", "time", 1e-6, "microseconds"},
      {"min", "time", 60.0, "minutes"},
      {"m", "length", 1.0, "metres"},
      {"cm", "length", 1e-2, "centimetres"},
      {"mm", "length", 1e-3, "millimetres"},
      {"kg", "mass", 1.0, "kilograms"},
      {"g", "mass", 1e-3, "grams"},
      {"N", "force", 1.0, "newtons"},
      {"mN", "force", 1e-3, "millinewtons"},
      {"kN", "force", 1e3, "kilonewtons"},
      {"gf", "force", 1e-3 * kStandardGravity, "grams-force"},
      {"kgf", "force", kStandardGravity, "kilograms-force"},
      {"rad", "angle", 1.0, "radians"},
      {"deg", "angle", kPi / 180.0, "degrees"},
      {"rad_s", "angular_rate", 1.0, "rad/s"},
      {"deg_s", "angular_rate", kPi / 180.0, "deg/s"},
      {"rpm", "angular_rate", 2.0 * kPi / 60.0, "revolutions per minute"},
      {"Hz", "frequency", 1.0, "hertz"},
      {"kg_m2", "inertia", 1.0, "kg·m²"},
      {"g_cm2", "inertia", 1e-7, "g·cm²"},
      {"N_m", "torque", 1.0, "N·m"},
      {"mN_m", "torque", 1e-3, "mN·m"},
      {"percent", "ratio", 1e-2, "percent"},
      {"fraction", "ratio", 1.0, "(fraction)"},
  };
  return table;
}

std::string normalise_unit_name(std::string_view raw) {
  std::string s(raw);
  auto replace = [&s](std::string_view from, std::string_view to) {
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
      s.replace(p, from.size(), to);
    }
  };
  replace("\xC2\xB5", "u");  // µ (micro sign)
  replace("\xCE\xBC", "u");  // μ (Greek mu)
  replace("\xC2\xB0", "deg");  // °
  replace("/", "_");
  replace("·", "_");
  replace("*", "_");
  replace("^", "");
  replace("²", "2");
  replace(" ", "");
  if (s == "%") s = "percent";
  if (s == "sec") s = "s";
  if (s == "Nm") s = "N_m";
  return s;
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

// Parses the whole of `text` as a finite number.
std::optional<double> parse_number(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  // strtod accepts hex floats and "infinity"; a study file should not need them.
  if (t.find_first_of("xXpP") != std::string::npos) return std::nullopt;
  return v;
}

}  // namespace

std::optional<Unit> find_unit(std::string_view name) {
  const std::string n = normalise_unit_name(name);
  for (const auto& u : unit_table()) {
    if (u.name == n) return u;
  }
  return std::nullopt;
}

std::optional<Unit> unit_of_key(std::string_view key) {
  std::optional<Unit> best;
  for (const auto& u : unit_table()) {
    const std::string suffix = "_" + u.name;
    if (key.size() > suffix.size() && key.substr(key.size() - suffix.size()) == suffix) {
      if (!best || u.name.size() > best->name.size()) best = u;
    }
  }
  return best;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::optional<std::string> best;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Document and nodes

struct ConfigNode::Document {
  std::string source;
  std::string directory;
  YAML::Node root;
};

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// Duplicate keys: yaml-cpp keeps every pair of a mapping, so iterating finds repeats.
void reject_duplicates(const YAML::Node& n, const std::string& source) {
  if (n.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : n) {
      if (kv.first.IsScalar()) {
        const std::string k = kv.first.Scalar();
        const int line = kv.first.Mark().line + 1;
        const auto [it, inserted] = first_line.emplace(k, line);
        if (!inserted) {
          throw InputError(fmt::format("{}:{}:{}: duplicate key '{}' (first at line {})", source,
                                       line, kv.first.Mark().column + 1, k, it->second));
        }
      }
      reject_duplicates(kv.second, source);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) reject_duplicates(e, source);
  }
}

ConfigNode::Document make_document(const std::string& text, const std::string& source,
                                   const std::string& directory) {
  ConfigNode::Document d;
  d.source = source;
  d.directory = directory;
  try {
    d.root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: invalid YAML: {}", source, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
  if (!d.root.IsDefined() || d.root.IsNull()) d.root = YAML::Node(YAML::NodeType::Map);
  reject_duplicates(d.root, source);
  return d;
}

}  // namespace

ConfigNode::ConfigNode(std::shared_ptr<const Document> doc, std::unique_ptr<YAML::Node> node,
                       std::string path, std::string key)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)), key_(std::move(key)) {}

ConfigNode::ConfigNode(const ConfigNode& o)
    : doc_(o.doc_), node_(std::make_unique<YAML::Node>(*o.node_)), path_(o.path_), key_(o.key_) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& o) {
  if (this != &o) {
    doc_ = o.doc_;
    node_ = std::make_unique<YAML::Node>(*o.node_);
    path_ = o.path_;
    key_ = o.key_;
  }
  return *this;
}

ConfigNode::~ConfigNode() = default;

ConfigNode ConfigNode::load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  auto doc = std::make_shared<Document>(make_document(ss.str(), path, dir));
  auto root = std::make_unique<YAML::Node>(doc->root);
  return ConfigNode(doc, std::move(root), "", "");
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& source_name) {
  auto doc = std::make_shared<Document>(make_document(text, source_name, ""));
  auto root = std::make_unique<YAML::Node>(doc->root);
  return ConfigNode(doc, std::move(root), "", "");
}

const std::string& ConfigNode::source() const { return doc_->source; }
std::string ConfigNode::directory() const { return doc_->directory; }
int ConfigNode::line() const { return std::max(0, node_->Mark().line) + 1; }
int ConfigNode::column() const { return std::max(0, node_->Mark().column) + 1; }
std::string ConfigNode::where() const {
  return fmt::format("{}:{}:{}", doc_->source, line(), column());
}
std::string ConfigNode::describe() const { return path_.empty() ? "the document" : path_; }

void ConfigNode::fail(const std::string& message) const {
  if (path_.empty()) throw InputError(fmt::format("{}: {}", where(), message));
  throw InputError(fmt::format("{}: {} {}", where(), path_, message));
}

bool ConfigNode::is_map() const { return node_->IsMap(); }
bool ConfigNode::is_sequence() const { return node_->IsSequence(); }
bool ConfigNode::is_scalar() const { return node_->IsScalar(); }
bool ConfigNode::is_null() const { return node_->IsNull(); }

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> k;
  if (!node_->IsMap()) return k;
  for (const auto& kv : *node_) k.push_back(kv.first.as<std::string>());
  return k;
}

bool ConfigNode::has(const std::string& key) const {
  if (!node_->IsMap()) return false;
  for (const auto& kv : *node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return true;
  }
  return false;
}

std::optional<ConfigNode> ConfigNode::find(const std::string& key) const {
  if (!node_->IsMap()) {
    if (node_->IsNull()) return std::nullopt;
    fail("must be a mapping of keys to values");
  }
  for (const auto& kv : *node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) {
      if (kv.second.IsNull()) return std::nullopt;
      return ConfigNode(doc_, std::make_unique<YAML::Node>(kv.second),
                        path_.empty() ? key : path_ + "." + key, key);
    }
  }
  return std::nullopt;
}

ConfigNode ConfigNode::at(const std::string& key) const {
  auto n = find(key);
  if (!n) {
    const std::string full = path_.empty() ? key : path_ + "." + key;
    throw InputError(fmt::format("{}: {} is required", where(), full));
  }
  return *n;
}

std::size_t ConfigNode::size() const {
  if (!node_->IsSequence()) fail("must be a list");
  return node_->size();
}

ConfigNode ConfigNode::operator[](std::size_t i) const {
  if (!node_->IsSequence()) fail("must be a list");
  if (i >= node_->size()) fail(fmt::format("has no element {}", i));
  return ConfigNode(doc_, std::make_unique<YAML::Node>((*node_)[i]),
                    fmt::format("{}[{}]", path_, i), "");
}

std::vector<ConfigNode> ConfigNode::elements() const {
  std::vector<ConfigNode> v;
  const std::size_t n = size();
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) v.push_back((*this)[i]);
  return v;
}

void ConfigNode::check_keys(const std::vector<std::string>& known) const {
  if (!node_->IsMap()) {
    if (node_->IsNull()) return;
    fail("must be a mapping of keys to values");
  }
  for (const auto& kv : *node_) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), k) != known.end()) continue;
    const std::string full = path_.empty() ? k : path_ + "." + k;
    const auto mark = kv.first.Mark();
    const std::string pos = fmt::format("{}:{}:{}", doc_->source, mark.line + 1, mark.column + 1);
    if (const auto s = closest_match(k, known)) {
      throw InputError(fmt::format("{}: unknown key '{}'; did you mean '{}'?", pos, full, *s));
    }
    throw InputError(fmt::format("{}: unknown key '{}' (known keys here: {})", pos, full,
                                 join(known)));
  }
}

// ---- typed values ----

namespace {
std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}
}  // namespace

double ConfigNode::as_number() const {
  if (node_->IsScalar() && node_->Tag() != "!") {
    if (const auto v = parse_number(node_->Scalar())) return *v;
  }
  fail("must be a finite number, got " + shown(*node_));
}

long long ConfigNode::as_integer(long long min, long long max) const {
  const double v = as_number();
  if (v != std::floor(v) || std::abs(v) > 9.0e15) fail(fmt::format("must be a whole number, got {}", node_->Scalar()));
  const auto i = static_cast<long long>(v);
  if (i < min || i > max) {
    fail(fmt::format("must be a whole number between {} and {}, got {}", min, max, i));
  }
  return i;
}

std::string ConfigNode::as_string() const {
  if (!node_->IsScalar()) fail("must be a text value, got " + shown(*node_));
  return node_->Scalar();
}

bool ConfigNode::as_bool() const {
  if (node_->IsScalar()) {
    std::string s = node_->Scalar();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  fail("must be true or false, got " + shown(*node_));
}

Vector ConfigNode::as_vector(std::size_t expected_size) const {
  if (!node_->IsSequence()) fail("must be a list of numbers, got " + shown(*node_));
  const std::size_t n = node_->size();
  if (expected_size > 0 && n != expected_size) {
    fail(fmt::format("must have {} entries, got {}", expected_size, n));
  }
  Vector v(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) v(static_cast<Eigen::Index>(i)) = (*this)[i].as_number();
  return v;
}

Matrix ConfigNode::as_matrix(Eigen::Index rows, Eigen::Index cols) const {
  if (!node_->IsSequence()) fail("must be a list of rows, got " + shown(*node_));
  const auto r = static_cast<Eigen::Index>(node_->size());
  if (rows > 0 && r != rows) fail(fmt::format("must have {} rows, got {}", rows, r));
  if (r == 0) return Matrix(0, 0);
  const ConfigNode first = (*this)[0];
  const auto c = static_cast<Eigen::Index>(first.size());
  if (cols > 0 && c != cols) fail(fmt::format("must have {} columns, got {}", cols, c));
  Matrix m(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    const ConfigNode row = (*this)[static_cast<std::size_t>(i)];
    if (!row.is_sequence()) row.fail("must be a list of numbers (a matrix row)");
    if (static_cast<Eigen::Index>(row.size()) != c) {
      row.fail(fmt::format("has {} entries but row 0 has {}", row.size(), c));
    }
    m.row(i) = row.as_vector().transpose();
  }
  return m;
}

double ConfigNode::as_quantity(std::string_view target_unit) const {
  const auto target = find_unit(target_unit);
  if (!target) throw std::logic_error("as_quantity: unknown target unit " + std::string(target_unit));
  const auto key_unit = unit_of_key(key_);
  const std::string words = key_unit ? key_unit->words : target->words;

  double value = 0.0;
  std::optional<Unit> unit;
  if (node_->IsMap()) {
    check_keys({"value", "unit"});
    value = at("value").as_number();
    const ConfigNode u = at("unit");
    unit = find_unit(u.as_string());
    if (!unit) u.fail(fmt::format("'{}' is not a known unit", u.as_string()));
  } else if (node_->IsScalar() && node_->Tag() != "!" && parse_number(node_->Scalar())) {
    value = *parse_number(node_->Scalar());
    unit = key_unit;
    if (!unit) {
      fail(fmt::format("needs a unit: write it as \"{} {}\" or {{value: {}, unit: {}}}",
                       node_->Scalar(), target->name, node_->Scalar(), target->name));
    }
  } else if (node_->IsScalar()) {
    // "300 ms", "25°", "1.5e-3 s"
    const std::string text = trim(node_->Scalar());
    char* end = nullptr;
    value = std::strtod(text.c_str(), &end);
    const std::string rest = trim(std::string_view(end));
    if (end == text.c_str() || !std::isfinite(value) || rest.empty()) {
      fail(fmt::format("must be a number of {}, got {}", words, shown(*node_)));
    }
    unit = find_unit(rest);
    if (!unit) fail(fmt::format("'{}' is not a known unit (in {})", rest, shown(*node_)));
  } else {
    fail(fmt::format("must be a number of {}, got {}", words, shown(*node_)));
  }
  if (unit->dimension != target->dimension) {
    fail(fmt::format("must be a {} (like {}), but '{}' is a {}", target->dimension, target->name,
                     unit->name, unit->dimension));
  }
  return value * unit->to_si / target->to_si;
}

std::size_t ConfigNode::choice_index(const std::vector<std::string>& names) const {
  const std::string s = as_string();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == s) return i;
  }
  std::string msg = fmt::format("must be one of {}, got '{}'", join(names), s);
  if (const auto m = closest_match(s, names)) msg += fmt::format("; did you mean '{}'?", *m);
  fail(msg);
}

// ---- children ----

double ConfigNode::number(const std::string& key) const { return at(key).as_number(); }
double ConfigNode::number(const std::string& key, double d) const {
  const auto n = find(key);
  return n ? n->as_number() : d;
}

namespace {
std::string positive_words(const std::string& key) {
  const auto u = unit_of_key(key);
  return u ? "must be a positive number of " + u->words : "must be a positive number";
}
}  // namespace

double ConfigNode::positive_number(const std::string& key) const {
  const ConfigNode n = at(key);
  const double v = n.as_number();
  if (!(v > 0.0)) n.fail(fmt::format("{}, got {}", positive_words(key), n.node_->Scalar()));
  return v;
}
double ConfigNode::positive_number(const std::string& key, double d) const {
  return has(key) && find(key) ? positive_number(key) : d;
}

long long ConfigNode::integer(const std::string& key, long long min, long long max) const {
  return at(key).as_integer(min, max);
}
long long ConfigNode::integer(const std::string& key, long long min, long long max,
                              long long d) const {
  const auto n = find(key);
  return n ? n->as_integer(min, max) : d;
}

std::string ConfigNode::string(const std::string& key) const { return at(key).as_string(); }
std::string ConfigNode::string(const std::string& key, const std::string& d) const {
  const auto n = find(key);
  return n ? n->as_string() : d;
}
bool ConfigNode::boolean(const std::string& key) const { return at(key).as_bool(); }
bool ConfigNode::boolean(const std::string& key, bool d) const {
  const auto n = find(key);
  return n ? n->as_bool() : d;
}
Vector ConfigNode::vector(const std::string& key, std::size_t expected_size) const {
  return at(key).as_vector(expected_size);
}
Matrix ConfigNode::matrix(const std::string& key, Eigen::Index rows, Eigen::Index cols) const {
  return at(key).as_matrix(rows, cols);
}

double ConfigNode::quantity(const std::string& key, std::string_view unit) const {
  return at(key).as_quantity(unit);
}
double ConfigNode::quantity(const std::string& key, std::string_view unit, double d) const {
  const auto n = find(key);
  return n ? n->as_quantity(unit) : d;
}

namespace {
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsMap() && n["value"] && n["value"].IsScalar()) {
    return n["value"].Scalar() + (n["unit"] && n["unit"].IsScalar() ? " " + n["unit"].Scalar() : "");
  }
  return "?";
}
}  // namespace

double ConfigNode::positive_quantity(const std::string& key, std::string_view unit) const {
  const ConfigNode n = at(key);
  const double v = n.as_quantity(unit);
  if (!(v > 0.0)) n.fail(fmt::format("{}, got {}", positive_words(key), value_text(*n.node_)));
  return v;
}
double ConfigNode::positive_quantity(const std::string& key, std::string_view unit,
                                     double d) const {
  return find(key) ? positive_quantity(key, unit) : d;
}
double ConfigNode::nonnegative_quantity(const std::string& key, std::string_view unit,
                                        double d) const {
  const auto n = find(key);
  if (!n) return d;
  const double v = n->as_quantity(unit);
  if (v < 0.0) {
    const auto u = unit_of_key(key);
    n->fail(fmt::format("must be zero or a positive number{}, got {}",
                        u ? " of " + u->words : std::string(), value_text(*n->node_)));
  }
  return v;
}

}  // namespace quadlab::io
