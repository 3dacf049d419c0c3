#include "quadlab/io/json.h"

#include <fmt/format.h>

#include <cctype>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "quadlab/core/error.h"

namespace quadlab::io {
namespace {

// Line and column (1-based) of byte offset `pos` in `text`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t pos) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

Json parse_text(const std::string& text, const std::string& name) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // byte is 1-based position of the offending character.
    const auto pos = e.byte == 0 ? 0 : e.byte - 1;
    const auto [line, col] = line_column(text, pos);
    std::string what = e.what();
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at ...";
    // keep only the human part after the last ": ".
    const auto cut = what.find("syntax error");
    if (cut != std::string::npos) what = what.substr(cut);
    throw InputError(fmt::format("{}:{}:{}: invalid JSON: {}", name, line, col, what));
  } catch (const Json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e999'"
    std::string what = e.what();
    const auto cut = what.find("] ");
    if (cut != std::string::npos) what = what.substr(cut + 2);
    throw InputError(fmt::format("{}: invalid JSON: {} (numbers must be finite)", name, what));
  }
}

double number_at(const Json& j, const std::string& field) {
  if (!j.is_number()) {
    throw InputError(fmt::format("{} must be a number but is {}", field, j.dump()));
  }
  const double x = j.get<double>();
  if (!std::isfinite(x)) {
    throw InputError(fmt::format("{} is {} (entries must be finite numbers)", field, x));
  }
  return x;
}

}  // namespace

Json read_json_file(const std::string& path) {
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open file for reading", path));
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  return parse_json_text(text, path == "-" ? "<stdin>" : path);
}

Json parse_json_text(const std::string& text, const std::string& name) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(fmt::format("{}: the file is empty (expected a JSON object)", name));
  }
  return parse_text(text, name);
}

Json parse_json_or_file(const std::string& text, const std::string& what) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw InputError(fmt::format("{} is empty", what));
  const char c = text[first];
  if (c == '[' || c == '{' || c == '-' || c == '.' || std::isdigit(static_cast<unsigned char>(c))) {
    return parse_text(text, what);
  }
  return read_json_file(text);
}

Matrix matrix_from_json(const Json& j, const std::string& field, bool allow_empty) {
  if (j.is_number()) {
    Matrix m(1, 1);
    m(0, 0) = number_at(j, field);
    return m;
  }
  if (!j.is_array()) {
    throw InputError(fmt::format("{} must be a matrix (an array of rows) but is {}", field,
                                 j.is_null() ? "null" : j.type_name()));
  }
  if (j.empty()) {
    if (allow_empty) return Matrix(0, 0);
    throw InputError(fmt::format("{} is empty", field));
  }
  // A flat array of numbers is a single row.
  if (!j.front().is_array()) {
    Matrix m(1, static_cast<Eigen::Index>(j.size()));
    for (std::size_t c = 0; c < j.size(); ++c) {
      m(0, static_cast<Eigen::Index>(c)) = number_at(j[c], fmt::format("{}[{}]", field, c));
    }
    return m;
  }
  const auto rows = static_cast<Eigen::Index>(j.size());
  const auto cols = static_cast<Eigen::Index>(j.front().size());
  if (cols == 0 && !allow_empty) throw InputError(fmt::format("{}[0] is an empty row", field));
  Matrix m(rows, cols);
  for (std::size_t r = 0; r < j.size(); ++r) {
    const Json& row = j[r];
    if (!row.is_array()) {
      throw InputError(fmt::format("{}[{}] must be an array (a row) but is {}", field, r,
                                   row.type_name()));
    }
    if (static_cast<Eigen::Index>(row.size()) != cols) {
      throw InputError(fmt::format("{} has rows of different lengths: row 0 has {} entries, row {} has {}",
                                   field, cols, r, row.size()));
    }
    for (std::size_t c = 0; c < row.size(); ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          number_at(row[c], fmt::format("{}[{}][{}]", field, r, c));
    }
  }
  return m;
}

Vector vector_from_json(const Json& j, const std::string& field, bool allow_empty) {
  Matrix m = matrix_from_json(j, field, allow_empty);
  if (m.size() == 0) return Vector(0);
  if (m.rows() != 1 && m.cols() != 1) {
    throw InputError(
        fmt::format("{} must be a vector but is a {}x{} matrix", field, m.rows(), m.cols()));
  }
  return Eigen::Map<Vector>(m.data(), m.size());
}

ComplexVector complex_vector_from_json(const Json& j, const std::string& field) {
  if (!j.is_array()) {
    throw InputError(fmt::format("{} must be an array of numbers or [re, im] pairs", field));
  }
  if (j.empty()) throw InputError(fmt::format("{} is empty", field));
  ComplexVector v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string name = fmt::format("{}[{}]", field, i);
    const Json& e = j[i];
    if (e.is_number()) {
      v(static_cast<Eigen::Index>(i)) = Complex(number_at(e, name), 0.0);
    } else if (e.is_array() && e.size() == 2) {
      v(static_cast<Eigen::Index>(i)) =
          Complex(number_at(e[0], name + "[0]"), number_at(e[1], name + "[1]"));
    } else {
      throw InputError(fmt::format("{} must be a number or a pair [re, im] but is {}", name, e.dump()));
    }
  }
  return v;
}

const Json& require_member(const Json& j, const std::string& key, const std::string& where) {
  if (!j.is_object()) {
    throw InputError(fmt::format("{}expected a JSON object but found {}",
                                 where.empty() ? "" : where + ": ", j.type_name()));
  }
  const auto it = j.find(key);
  if (it == j.end()) {
    throw InputError(fmt::format("{}missing field '{}'", where.empty() ? "" : where + ": ", key));
  }
  return *it;
}

lti::StateSpace state_space_from_json(const Json& j) {
  const Matrix A = matrix_from_json(require_member(j, "A"), "A", /*allow_empty=*/true);
  const Matrix B = matrix_from_json(require_member(j, "B"), "B");
  const auto nx = A.rows();
  const auto nu = B.cols();
  const Matrix C = j.contains("C") ? matrix_from_json(j["C"], "C") : Matrix::Identity(nx, nx);
  const Matrix D = j.contains("D") ? matrix_from_json(j["D"], "D")
                                   : Matrix::Zero(C.rows(), nu);
  double Ts = 0.0;
  if (j.contains("Ts") && !j["Ts"].is_null()) {
    if (!j["Ts"].is_number()) throw InputError("Ts must be a number of seconds");
    Ts = j["Ts"].get<double>();
  }
  return lti::StateSpace(A, B, C, D, Ts);
}

Json matrix_to_json(const Eigen::Ref<const Matrix>& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(number_or_null(m(i, k)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json vector_to_json(const Eigen::Ref<const Vector>& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(number_or_null(v(i)));
  return out;
}

Json complex_to_json(const ComplexVector& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out.push_back(Json::array({number_or_null(v(i).real()), number_or_null(v(i).imag())}));
  }
  return out;
}

Json system_to_json(const lti::StateSpace& sys) {
  return Json{{"A", matrix_to_json(sys.A())}, {"B", matrix_to_json(sys.B())}, {"C", matrix_to_json(sys.C())},
              {"D", matrix_to_json(sys.D())}, {"Ts", sys.Ts()}};
}

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

}  // namespace quadlab::io
