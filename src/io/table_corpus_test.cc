// The bad-input corpus of the table reader: tests/bad_inputs/tables/*, with the expected outcome
// of each file in tests/bad_inputs/tables/expected.json (written, with the files, by
// tests/bad_inputs/make_tables_corpus.py). Every case is also run on the file's bytes streamed in
// small pieces, which must not change the outcome or the message (a fuzzer finding).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/io/json.h"
#include "quadlab/io/table.h"

namespace quadlab::io {
namespace {

namespace fs = std::filesystem;
const fs::path kDir = fs::path(QUADLAB_SOURCE_DIR) / "tests/bad_inputs/tables";

Json expected() { return read_json_file((kDir / "expected.json").string()); }

struct Outcome {
  bool rejected = false;
  std::string text;  // the error message, or the warnings joined by '\n'
  Eigen::Index rows = 0;
};

// Runs one case on a table loader `load` (file or in-memory stream).
template <class Load>
Outcome run_case(const Json& c, Load&& load) {
  TableReadOptions opt;
  opt.skip_bad_lines = c.value("skip_bad_lines", false);
  if (c.contains("max_line_bytes")) opt.max_line_bytes = c["max_line_bytes"].get<std::size_t>();
  Outcome o;
  try {
    const Table t = load(opt);
    std::vector<std::string> warnings = t.warnings;
    if (c.contains("column")) (void)t.column(c["column"].get<std::string>());
    if (c.contains("time_column")) {
      const Eigen::Index tc = t.column_index(c["time_column"].get<std::string>());
      require_increasing_time(t, tc);
      if (c.value("gaps", false)) {
        const GapReport g = detect_gaps(t, tc);
        warnings.insert(warnings.end(), g.warnings.begin(), g.warnings.end());
      }
    }
    o.rows = t.rows();
    for (const auto& w : warnings) o.text += w + "\n";
  } catch (const InputError& e) {
    o.rejected = true;
    o.text = e.what();
  }
  return o;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(TableCorpus, EveryFileHasAnExpectationAndViceVersa) {
  const Json files = expected().at("files");
  std::set<std::string> listed;
  for (const auto& item : files.items()) listed.insert(item.key());
  std::set<std::string> present;
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string name = e.path().filename().string();
    if (name != "expected.json") present.insert(name);
  }
  EXPECT_EQ(listed, present);
  EXPECT_GE(present.size(), 20u);
}

TEST(TableCorpus, EachCaseGivesItsOutcome) {
  const Json files = expected().at("files");
  std::size_t cases = 0;
  for (const auto& item : files.items()) {
    const fs::path path = kDir / item.key();
    const std::string bytes = bytes_of(path);
    for (const Json& c : item.value()) {
      ++cases;
      SCOPED_TRACE(item.key() + " " + c.dump());
      const Outcome o = run_case(c, [&](const TableReadOptions& opt) {
        return read_table(path.string(), opt);
      });
      const std::string fragment = c.at("message").get<std::string>();
      if (c.at("expect") == "reject") {
        EXPECT_EQ(c.at("exit_code"), 2);
        EXPECT_TRUE(o.rejected) << "loaded " << o.rows << " rows";
      } else {
        ASSERT_EQ(c.at("expect"), "warn");
        EXPECT_EQ(c.at("exit_code"), 0);
        EXPECT_FALSE(o.rejected) << o.text;
        EXPECT_EQ(o.rows, c.at("rows").get<Eigen::Index>());
      }
      EXPECT_NE(o.text.find(fragment), std::string::npos)
          << "expected '" << fragment << "' in:\n" << o.text;

      for (std::size_t chunk : {1, 7, 4096}) {
        const Outcome s = run_case(c, [&](const TableReadOptions& opt) {
          TableStream st = TableStream::from_text(bytes, path.string(), opt, chunk);
          Table t;
          t.source = st.source();
          t.names = st.names();
          std::vector<double> v;
          while (st.next()) {
            v.insert(v.end(), st.row().begin(), st.row().end());
            t.line_of_row.push_back(st.line());
          }
          t.data = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                                  Eigen::RowMajor>>(
              v.data(), static_cast<Eigen::Index>(t.line_of_row.size()),
              static_cast<Eigen::Index>(st.columns()));
          t.warnings = st.warnings();
          t.skipped_lines = st.skipped_lines();
          return t;
        });
        EXPECT_EQ(s.rejected, o.rejected) << "chunk " << chunk;
        EXPECT_EQ(s.text, o.text) << "chunk " << chunk;
        EXPECT_EQ(s.rows, o.rows) << "chunk " << chunk;
      }
    }
  }
  EXPECT_GE(cases, 40u);
}

}  // namespace
}  // namespace quadlab::io
