/// \file
/// Error tiers of quadlab (see docs/conventions.md, "Errors").
///
///  * InputError     — the user's data is wrong: malformed file, wrong shape, NaN, unknown option,
///                     a sample time that makes no sense. The CLI exits with code 2.
///  * NumericalError — the input is well formed but the computation cannot be done or would not be
///                     trustworthy (uncontrollable plant, Riccati residual too large, ...).
///                     The CLI exits with code 1.
///
/// Messages are complete sentences that name the offending field (and the file, once the I/O layer
/// has added it with `with_context`).
#pragma once

#include <stdexcept>
#include <string>

namespace quadlab {

/// The user's data is wrong (malformed file, wrong shape, NaN, unknown option, a sample time that
/// makes no sense). what() names the field, and the file once with_context has added it; the CLI
/// exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Well-formed input on which the computation cannot be done or would not be trustworthy
/// (uncontrollable plant, Riccati residual too large, ...); the CLI exits with code 1.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Returns a copy of `e` whose message is prefixed with `context + ": "` (for example a file name).
template <class E>
E with_context(const E& e, const std::string& context) {
  return E(context + ": " + e.what());
}

}  // namespace quadlab
