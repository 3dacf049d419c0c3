/// \file
/// JSON at the edges: reading files and inline arguments, matrices as arrays of rows, complex
/// numbers as [re, im], systems as {"A", "B", "C", "D", "Ts"}.
///
/// Every reader throws InputError whose message names the field (and the file where one is known),
/// e.g. "sys.json: B has 3 rows but A has 2" or "sys.json:4:7: parse error: ...".
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "quadlab/core/types.h"
#include "quadlab/lti/state_space.h"

namespace quadlab::io {

/// The JSON value type of every reader and writer here (nlohmann::json).
using Json = nlohmann::json;

/// Reads and parses a JSON file; `path` "-" reads standard input.
/// Throws InputError naming the file (and line:column for a syntax error).
Json read_json_file(const std::string& path);

/// Parses the JSON document `text` held in memory; `name` stands for the file name in messages.
/// Same checks and messages as read_json_file (which is built on it): InputError
/// "NAME: the file is empty ..." for blank text, "NAME:LINE:COL: invalid JSON: ..." on a syntax
/// error, "NAME: invalid JSON: ... (numbers must be finite)" on a number overflow.
Json parse_json_text(const std::string& text, const std::string& name);

/// Parses `text` as inline JSON if it starts like JSON ('[', '{', a digit, '-', '.'),
/// otherwise reads it as a file name. `what` names the option in error messages.
Json parse_json_or_file(const std::string& text, const std::string& what);

/// A matrix given as an array of rows ([[1, 2], [3, 4]]). A bare number is a 1×1 matrix and a flat
/// array of numbers is one row. Throws InputError naming `field` on ragged rows, non-numbers,
/// NaN/Inf, or an empty matrix (unless `allow_empty`).
Matrix matrix_from_json(const Json& j, const std::string& field, bool allow_empty = false);

/// A vector given as a flat array of numbers (a single row or column matrix is also accepted).
Vector vector_from_json(const Json& j, const std::string& field, bool allow_empty = false);

/// A list of complex numbers, each a number or [re, im].
ComplexVector complex_vector_from_json(const Json& j, const std::string& field);

/// Required member `key` of object `j` (InputError "missing field 'key'" otherwise).
const Json& require_member(const Json& j, const std::string& key, const std::string& where = "");

/// A system object: A and B required; C defaults to the identity, D to zeros, Ts to 0
/// (continuous). Throws InputError naming the field.
lti::StateSpace state_space_from_json(const Json& j);

/// `m` as an array of rows ([[m00, m01], [m10, m11]]); a 0×n matrix gives []. Non-finite
/// entries become null (number_or_null). The inverse of matrix_from_json.
Json matrix_to_json(const Eigen::Ref<const Matrix>& m);
/// `v` as a flat array of numbers, non-finite entries as null.
Json vector_to_json(const Eigen::Ref<const Vector>& v);
/// `v` as an array of [re, im] pairs (also for real values), non-finite parts as null.
Json complex_to_json(const ComplexVector& v);
/// `sys` as {"A", "B", "C", "D", "Ts"} (matrices by matrix_to_json, Ts in seconds, 0 for a
/// continuous system); state_space_from_json reads it back.
Json system_to_json(const lti::StateSpace& sys);

/// A finite double, or JSON null for NaN/Inf (JSON has no NaN).
Json number_or_null(double x);

}  // namespace quadlab::io
