#include "quadlab/io/config.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::io {
namespace {

// Runs `f` and returns the InputError message (fails the test if nothing is thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected InputError";
  return "";
}

const char* kStudy =
    "study: rig-1dof\n"             // line 1
    "design:\n"                     // line 2
    "  settling_time_s: 0.3\n"      // line 3
    "  overshoot_percent: 1\n"      // line 4
    "  bad_time_s: -0.3\n"          // line 5
    "  in_ms: 300 ms\n"             // line 6
    "  as_map_s: {value: 250, unit: ms}\n"
    "  angle_deg: 25\n"
    "  method: tustn\n"
    "  matrix: [[1, 2], [3, 4]]\n"  // line 10
    "  ragged: [[1, 2], [3]]\n"
    "  word: abc\n"
    "  count: 3\n"
    "  ratio: 2.5\n"
    "  weird_s: 3 kg\n";            // line 15

TEST(Config, PositiveQuantityErrorNamesFileLineColumnPathAndUnit) {
  const auto c = ConfigNode::load_string(kStudy, "study.yaml");
  const auto d = c.at("design");
  EXPECT_EQ(error_of([&] { d.positive_quantity("bad_time_s", "s"); }),
            "study.yaml:5:15: design.bad_time_s must be a positive number of seconds, got -0.3");
  EXPECT_EQ(error_of([&] { d.positive_number("bad_time_s"); }),
            "study.yaml:5:15: design.bad_time_s must be a positive number of seconds, got -0.3");
}

TEST(Config, QuantitiesConvertToTheRequestedUnitOnce) {
  const auto d = ConfigNode::load_string(kStudy, "study.yaml").at("design");
  EXPECT_DOUBLE_EQ(d.quantity("settling_time_s", "s"), 0.3);
  EXPECT_DOUBLE_EQ(d.quantity("in_ms", "s"), 0.3);
  EXPECT_DOUBLE_EQ(d.quantity("as_map_s", "s"), 0.25);
  EXPECT_DOUBLE_EQ(d.quantity("as_map_s", "ms"), 250.0);
  EXPECT_NEAR(d.quantity("angle_deg", "rad"), 25.0 * M_PI / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(d.quantity("overshoot_percent", "fraction"), 0.01);
  EXPECT_DOUBLE_EQ(d.quantity("missing_s", "s", 7.0), 7.0);
  // a bare number needs the key's unit suffix
  EXPECT_NE(error_of([&] { d.quantity("ratio", "s"); }).find("needs a unit"), std::string::npos);
  // dimension mismatch
  EXPECT_NE(error_of([&] { d.quantity("weird_s", "s"); })
                .find("design.weird_s must be a time (like s), but 'kg' is a mass"),
            std::string::npos);
}

TEST(Config, UnitTableAndKeySuffixes) {
  EXPECT_EQ(unit_of_key("settling_time_s")->name, "s");
  EXPECT_EQ(unit_of_key("rate_deg_s")->name, "deg_s");  // longest suffix wins over "_s"
  EXPECT_EQ(unit_of_key("inertia_kg_m2")->name, "kg_m2");
  EXPECT_EQ(unit_of_key("base_signal_us")->name, "us");
  EXPECT_FALSE(unit_of_key("method").has_value());
  EXPECT_DOUBLE_EQ(find_unit("µs")->to_si, 1e-6);
  EXPECT_DOUBLE_EQ(find_unit("°")->to_si, M_PI / 180.0);
  EXPECT_DOUBLE_EQ(find_unit("rad/s")->to_si, 1.0);
  EXPECT_DOUBLE_EQ(find_unit("gf")->to_si, 9.80665e-3);
  EXPECT_FALSE(find_unit("furlong").has_value());
}

TEST(Config, UnknownKeySuggestsClosest) {
  const auto c = ConfigNode::load_string("design:\n  setling_time_s: 0.3\n", "study.yaml");
  EXPECT_EQ(error_of([&] { c.at("design").check_keys({"settling_time_s", "overshoot_percent"}); }),
            "study.yaml:2:3: unknown key 'design.setling_time_s'; did you mean 'settling_time_s'?");
  const auto far = ConfigNode::load_string("zzz: 1\n", "s.yaml");
  EXPECT_EQ(error_of([&] { far.check_keys({"design", "study"}); }),
            "s.yaml:1:1: unknown key 'zzz' (known keys here: design, study)");
}

TEST(Config, DuplicateKeysAreErrors) {
  EXPECT_EQ(error_of([] {
              ConfigNode::load_string("a:\n  x: 1\n  y: 2\n  x: 3\n", "dup.yaml");
            }),
            "dup.yaml:4:3: duplicate key 'x' (first at line 2)");
}

TEST(Config, SyntaxErrorHasLineAndColumn) {
  const auto msg = error_of([] { ConfigNode::load_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("invalid YAML"), std::string::npos) << msg;
}

TEST(Config, MissingRequiredKeyAndMissingFile) {
  const auto c = ConfigNode::load_string("design:\n  x: 1\n", "s.yaml");
  EXPECT_EQ(error_of([&] { c.at("design").number("settling_time_s"); }),
            "s.yaml:2:3: design.settling_time_s is required");
  EXPECT_EQ(error_of([] { ConfigNode::load_file("/nonexistent/study.yaml"); }),
            "/nonexistent/study.yaml: cannot open file");
}

TEST(Config, NumbersIntegersStringsBooleans) {
  const auto c = ConfigNode::load_string(
      "n: 1.5e-3\ni: 3\nf: 2.5\ns: hello\nq: \"4\"\nb: yes\nnan: .nan\n", "t.yaml");
  EXPECT_DOUBLE_EQ(c.number("n"), 1.5e-3);
  EXPECT_EQ(c.integer("i", 0, 10), 3);
  EXPECT_EQ(error_of([&] { c.integer("f", 0, 10); }), "t.yaml:3:4: f must be a whole number, got 2.5");
  EXPECT_EQ(error_of([&] { c.integer("i", 5, 10); }),
            "t.yaml:2:4: i must be a whole number between 5 and 10, got 3");
  EXPECT_EQ(error_of([&] { c.number("s"); }), "t.yaml:4:4: s must be a finite number, got 'hello'");
  EXPECT_NE(error_of([&] { c.number("q"); }).find("must be a finite number"), std::string::npos);
  EXPECT_NE(error_of([&] { c.number("nan"); }).find("must be a finite number"), std::string::npos);
  EXPECT_EQ(c.string("s"), "hello");
  EXPECT_TRUE(c.boolean("b"));
  EXPECT_FALSE(c.boolean("absent", false));
  EXPECT_DOUBLE_EQ(c.number("absent", 9.0), 9.0);
}

enum class Method { kTustin, kZoh };

TEST(Config, ChoiceWithSuggestion) {
  const auto d = ConfigNode::load_string(kStudy, "study.yaml").at("design");
  const std::vector<std::pair<std::string, Method>> opts = {{"tustin", Method::kTustin},
                                                            {"zoh", Method::kZoh}};
  EXPECT_EQ(error_of([&] { d.choice("method", opts); }),
            "study.yaml:9:11: design.method must be one of tustin, zoh, got 'tustn'; did you "
            "mean 'tustin'?");
  EXPECT_EQ(d.choice("absent", opts, Method::kZoh), Method::kZoh);
  const auto ok = ConfigNode::load_string("method: zoh\n", "m.yaml");
  EXPECT_EQ(ok.choice("method", opts), Method::kZoh);
}

TEST(Config, VectorsAndMatrices) {
  const auto d = ConfigNode::load_string(kStudy, "study.yaml").at("design");
  const Matrix m = d.matrix("matrix", 2, 2);
  EXPECT_EQ(m(1, 0), 3.0);
  EXPECT_EQ(error_of([&] { d.matrix("ragged"); }),
            "study.yaml:11:20: design.ragged[1] has 1 entries but row 0 has 2");
  EXPECT_EQ(error_of([&] { d.matrix("matrix", 3, 2); }),
            "study.yaml:10:11: design.matrix must have 3 rows, got 2");
  const auto v = ConfigNode::load_string("v: [1, 2, x]\n", "v.yaml");
  EXPECT_EQ(error_of([&] { v.vector("v"); }), "v.yaml:1:11: v[2] must be a finite number, got 'x'");
  EXPECT_EQ(error_of([&] { v.vector("v", 2); }), "v.yaml:1:4: v must have 2 entries, got 3");
}

TEST(Config, SequencesOfMappingsCarryIndexedPaths) {
  const auto c = ConfigNode::load_string("motors:\n  - name: m4\n    mass_kg: -1\n", "s.yaml");
  const auto motors = c.at("motors").elements();
  ASSERT_EQ(motors.size(), 1u);
  EXPECT_EQ(motors[0].string("name"), "m4");
  EXPECT_EQ(error_of([&] { motors[0].positive_quantity("mass_kg", "kg"); }),
            "s.yaml:3:14: motors[0].mass_kg must be a positive number of kilograms, got -1");
}

TEST(Config, EditDistance) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  EXPECT_EQ(closest_match("tustn", {"zoh", "tustin"}).value(), "tustin");
  EXPECT_FALSE(closest_match("qqqqqqq", {"zoh", "tustin"}).has_value());
}

}  // namespace
}  // namespace quadlab::io
