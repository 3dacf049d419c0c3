// libFuzzer target for the JSON readers (include/quadlab/io/json.h): parse_json_text (the code
// path of read_json_file) and the typed readers on whatever parses — state_space_from_json,
// matrix_from_json, vector_from_json, complex_vector_from_json, on the document and on each of
// its members. Only quadlab::InputError may escape any of them; messages must not be empty, and
// a matrix that is read is finite.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/io/json.h"

using quadlab::InputError;
namespace io = quadlab::io;

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_json: invariant violated: %s\n", what);
    std::abort();
  }
}

template <class F>
void expect_input_error_only(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    check(e.what()[0] != '\0', "empty message");
  }
}

void typed_readers(const io::Json& j, const std::string& field) {
  expect_input_error_only([&] {
    const quadlab::Matrix m = io::matrix_from_json(j, field, (field.size() & 1) != 0);
    check(m.allFinite(), "non-finite matrix");
    (void)io::matrix_to_json(m);
  });
  expect_input_error_only([&] { (void)io::vector_from_json(j, field); });
  expect_input_error_only([&] { (void)io::complex_vector_from_json(j, field); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  io::Json j;
  try {
    j = io::parse_json_text(text, "fuzz.json");
  } catch (const InputError& e) {
    check(e.what()[0] != '\0', "empty message");
    return 0;
  }
  expect_input_error_only([&] {
    const auto sys = io::state_space_from_json(j);
    (void)io::system_to_json(sys).dump();
  });
  typed_readers(j, "M");
  if (j.is_object() || j.is_array()) {
    for (const auto& item : j.items()) {
      const std::string key = item.key();
      typed_readers(item.value(), key);
      expect_input_error_only([&] { (void)io::require_member(j, key, "fuzz.json"); });
    }
  }
  return 0;
}
