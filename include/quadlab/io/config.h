/// \file
/// Study files: YAML documents read with their source positions, and typed, validated getters
/// whose errors name the file, line, column and the dotted key path:
///
/// ~~~
///   study.yaml:12:5: design.settling_time_s must be a positive number of seconds, got -0.3
/// ~~~
///
/// Used by every study (rig-1dof, hover-6dof). The loader (a study's `from_config`) walks the
/// document with these getters, converts every quantity to SI once here, and then calls
/// `check_keys` on each mapping so that a misspelt key is an error that suggests the closest known
/// key ("did you mean 'settling_time_s'?"). Duplicate keys in a mapping are errors too.
///
/// Quantities and units (docs/conventions.md, "Study files"):
///   * A key that holds a physical quantity ends with its unit: `settling_time_s`, `mass_kg`,
///     `base_signal_us`, `reference_deg`. A bare number is in that unit: `settling_time_s: 0.3`.
///   * The value may also carry its own unit, as a string `"300 ms"` or a mapping
///     `{value: 300, unit: ms}`; the unit must have the same dimension as the key's suffix.
///   * `quantity(key, unit)` returns the value expressed in `unit` (normally the SI unit; PWM
///     widths are kept in µs, the unit the firmware and the thrust curves use).
/// ~~~
///   Known units: time s ms us min; length m cm mm; mass kg g; force N mN kN gf kgf;
///   angle rad deg; angular rate rad_s deg_s rpm; frequency Hz; inertia kg_m2 g_cm2;
///   torque N_m mN_m; dimensionless percent fraction. Grams-force use standard gravity
///   9.80665 m/s². In strings, "°" and "deg" are the same, "µs" and "us", "rad/s" and "rad_s",
///   "%" and "percent".
/// ~~~
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "quadlab/core/types.h"

namespace YAML {
class Node;
}

namespace quadlab::io {

/// A unit of measurement understood by the study-file reader.
struct Unit {
  std::string name;       ///< canonical name as written in key suffixes: "s", "mN", "deg_s"
  std::string dimension;  ///< "time", "length", "mass", "force", "angle", "angular_rate", ...
  double to_si = 1.0;     ///< value_si = value · to_si
  std::string words;      ///< for messages: "seconds", "millinewtons"
};

/// Looks a unit up by name ("ms", "µs", "deg", "°", "rad/s", "%", ...); nullopt if unknown.
std::optional<Unit> find_unit(std::string_view name);

/// The unit a key's name ends with (`settling_time_s` → s, `rate_deg_s` → deg_s); the longest
/// matching suffix wins. nullopt if the key has no unit suffix.
std::optional<Unit> unit_of_key(std::string_view key);

/// Levenshtein edit distance (insertions, deletions, substitutions, each cost 1).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` by edit distance if that distance is at most
/// max(2, |word|/3); otherwise nullopt. Ties go to the first candidate.
std::optional<std::string> closest_match(std::string_view word,
                                         const std::vector<std::string>& candidates);

/// One node of a loaded study file. Cheap to copy (shares the parsed document).
/// Every getter throws InputError "FILE:LINE:COL: PATH ..." on a missing, mistyped or
/// out-of-range value.
class ConfigNode {
 public:
  /// Parses a YAML file. Throws InputError "FILE: cannot open" or "FILE:LINE:COL: invalid YAML:
  /// ..." and rejects duplicate keys in any mapping ("FILE:L:C: duplicate key 'x' (first at
  /// line N)"). An empty document is an empty mapping.
  static ConfigNode load_file(const std::string& path);
  /// Parses YAML text; `source_name` is used in messages in place of a file name.
  static ConfigNode load_string(const std::string& text, const std::string& source_name);

  /// Copies refer to the same parsed document and the same node (path and key included).
  ConfigNode(const ConfigNode&);
  /// Makes this node refer to the same node as the right-hand side (document, path and key).
  ConfigNode& operator=(const ConfigNode&);
  ~ConfigNode();

  // ---- where ----
  /// The file name given to load_file / load_string.
  const std::string& source() const;
  /// The directory of the source file ("" for load_string): relative data paths resolve here.
  std::string directory() const;
  /// Dotted path of this node from the root: "design.settling_time_s", "motors[1].data"; "" for
  /// the root.
  const std::string& path() const { return path_; }
  /// 1-based line of this node in the source.
  int line() const;
  /// 1-based column of this node in the source.
  int column() const;
  /// "FILE:LINE:COL".
  std::string where() const;
  /// Throws InputError "FILE:LINE:COL: PATH <message>" (or "FILE:LINE:COL: <message>" at the
  /// root). Use for cross-field checks the typed getters cannot express.
  [[noreturn]] void fail(const std::string& message) const;

  // ---- structure ----
  /// Whether this node is a YAML mapping (`{a: 1}` or a block of `key: value` lines).
  bool is_map() const;
  /// Whether this node is a YAML sequence (`[1, 2]` or a block of `- item` lines).
  bool is_sequence() const;
  /// Whether this node is a scalar (number, string, boolean, as written).
  bool is_scalar() const;
  /// Whether this node is YAML null (`~`, `null`, or a key with no value).
  bool is_null() const;
  /// Keys of a mapping, in file order (empty if not a mapping).
  std::vector<std::string> keys() const;
  /// Whether a mapping has `key` (false for non-mappings).
  bool has(const std::string& key) const;
  /// The child `key` of this mapping; throws "PATH.key is required" at this node's position if
  /// absent, "PATH must be a mapping" if this is not one.
  ConfigNode at(const std::string& key) const;
  /// The child `key` or nullopt if absent (or explicitly null).
  std::optional<ConfigNode> find(const std::string& key) const;
  /// Number of elements of a sequence; throws "PATH must be a list" otherwise.
  std::size_t size() const;
  /// Element `i` of a sequence (path "PATH[i]").
  ConfigNode operator[](std::size_t i) const;
  /// The elements of a sequence; throws "PATH must be a list" if this is not one.
  std::vector<ConfigNode> elements() const;
  /// Throws InputError at the first key of this mapping that is not in `known`:
  /// "FILE:L:C: unknown key 'PATH.setling_time_s'; did you mean 'settling_time_s'?" (the
  /// suggestion is omitted when nothing is close; the known keys are listed instead).
  /// Also throws if this node is not a mapping.
  void check_keys(const std::vector<std::string>& known) const;

  // ---- typed values of this node ----
  /// A finite number (YAML int or float scalar). "PATH must be a number, got 'abc'".
  double as_number() const;
  /// A whole number in [min, max].
  long long as_integer(long long min = std::numeric_limits<long long>::min(),
                       long long max = std::numeric_limits<long long>::max()) const;
  /// A scalar as text (numbers too, as written).
  std::string as_string() const;
  /// true/false (also yes/no, on/off).
  bool as_bool() const;
  /// A list of finite numbers; `expected_size` > 0 enforces the length.
  Vector as_vector(std::size_t expected_size = 0) const;
  /// A list of equal-length lists of finite numbers (rows). `rows`/`cols` > 0 enforce the shape.
  Matrix as_matrix(Eigen::Index rows = 0, Eigen::Index cols = 0) const;
  /// A quantity expressed in `target_unit` (see the header comment). The unit of a bare number is
  /// the suffix of this node's key; throws if neither the key nor the value names a unit, or if
  /// the value's unit has another dimension.
  double as_quantity(std::string_view target_unit) const;

  // ---- typed children of a mapping (required, or with a default when absent) ----
  /// The required child `key` as_number(); "PATH.key is required" if absent.
  double number(const std::string& key) const;
  /// The child `key` as_number(), or `default_value` if it is absent or null.
  double number(const std::string& key, double default_value) const;
  /// A number > 0; the message reads "must be a positive number of <unit words>" when the key has
  /// a unit suffix.
  double positive_number(const std::string& key) const;
  /// As positive_number(key), or `default_value` (not checked) if `key` is absent or null.
  double positive_number(const std::string& key, double default_value) const;
  /// The required child `key` as_integer(min, max): a whole number in [min, max].
  long long integer(const std::string& key, long long min, long long max) const;
  /// As integer(key, min, max), or `default_value` (not checked) if `key` is absent or null.
  long long integer(const std::string& key, long long min, long long max,
                    long long default_value) const;
  /// The required child `key` as_string().
  std::string string(const std::string& key) const;
  /// The child `key` as_string(), or `default_value` if it is absent or null.
  std::string string(const std::string& key, const std::string& default_value) const;
  /// The required child `key` as_bool().
  bool boolean(const std::string& key) const;
  /// The child `key` as_bool(), or `default_value` if it is absent or null.
  bool boolean(const std::string& key, bool default_value) const;
  /// The required child `key` as_vector(expected_size).
  Vector vector(const std::string& key, std::size_t expected_size = 0) const;
  /// The required child `key` as_matrix(rows, cols).
  Matrix matrix(const std::string& key, Eigen::Index rows = 0, Eigen::Index cols = 0) const;
  /// Child `key` as a quantity in `target_unit` (see as_quantity).
  double quantity(const std::string& key, std::string_view target_unit) const;
  /// As quantity(key, target_unit), or `default_value` (already in `target_unit`) if `key` is
  /// absent or null.
  double quantity(const std::string& key, std::string_view target_unit,
                  double default_value) const;
  /// Like quantity but must be > 0: "PATH.key must be a positive number of seconds, got -0.3".
  double positive_quantity(const std::string& key, std::string_view target_unit) const;
  /// As positive_quantity(key, target_unit), or `default_value` (in `target_unit`, not checked)
  /// if `key` is absent or null.
  double positive_quantity(const std::string& key, std::string_view target_unit,
                           double default_value) const;
  /// Like quantity but must be ≥ 0.
  double nonnegative_quantity(const std::string& key, std::string_view target_unit,
                              double default_value) const;

  /// One of a fixed set of names mapped to values of an enum class:
  ///   choice("method", {{"tustin", Discretization::kTustin}, {"zoh", Discretization::kZoh}})
  /// Throws "PATH.method must be one of tustin, zoh, got 'tustn'; did you mean 'tustin'?".
  template <class E>
  E choice(const std::string& key, const std::vector<std::pair<std::string, E>>& options) const {
    const ConfigNode n = at(key);
    return options[n.choice_index(names_of(options))].second;
  }
  /// As choice(key, options), or `default_value` if `key` is absent or null.
  template <class E>
  E choice(const std::string& key, const std::vector<std::pair<std::string, E>>& options,
           E default_value) const {
    const auto n = find(key);
    if (!n) return default_value;
    return options[n->choice_index(names_of(options))].second;
  }
  /// Index in `names` of this scalar node's text (the error as for choice()).
  std::size_t choice_index(const std::vector<std::string>& names) const;

 public:
  struct Document;  ///< implementation detail: the parsed file (shared by its nodes)

 private:
  ConfigNode(std::shared_ptr<const Document> doc, std::unique_ptr<YAML::Node> node,
             std::string path, std::string key);
  template <class E>
  static std::vector<std::string> names_of(const std::vector<std::pair<std::string, E>>& o) {
    std::vector<std::string> names;
    for (const auto& p : o) names.push_back(p.first);
    return names;
  }
  std::string describe() const;  // "PATH" or "the document"

  std::shared_ptr<const Document> doc_;
  std::unique_ptr<YAML::Node> node_;
  std::string path_;
  std::string key_;  // the mapping key this node was found under ("" for elements and root)
};

}  // namespace quadlab::io
