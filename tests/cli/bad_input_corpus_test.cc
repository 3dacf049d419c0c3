// The bad-input corpus through the real CLI (issue 9): every file of tests/bad_inputs/studies/
// (study YAML: `quadlab check` and `quadlab run`) and tests/bad_inputs/systems/ (JSON systems:
// `quadlab lti` / `quadlab design`) gives its expected exit code and a message containing the
// expected fragment (written, with the files, by tests/bad_inputs/make_studies_systems_corpus.py).
// A run that fails must not create its output directory. The table corpus (tests/bad_inputs/
// tables/) is checked file by file by src/io/table_corpus_test.cc; here only its size counts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "cli/cli_runner.h"

namespace quadlab::testing {
namespace {

namespace fs = std::filesystem;

nlohmann::json expected(const std::string& folder) {
  std::ifstream in(source_path("tests/bad_inputs/" + folder + "/expected.json"));
  return nlohmann::json::parse(in);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
    s.replace(p, from.size(), to);
  }
  return s;
}

std::string quoted(const std::string& path) { return "'" + path + "'"; }

std::set<std::string> files_in(const std::string& folder) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(source_path("tests/bad_inputs/" + folder))) {
    const std::string n = e.path().filename().string();
    if (n != "expected.json") names.insert(n);
  }
  return names;
}

std::set<std::string> listed(const nlohmann::json& exp) {
  std::set<std::string> names;
  for (const auto& item : exp.at("files").items()) names.insert(item.key());
  return names;
}

// Exit code and message as expected; never a crash, a sanitizer report or an internal error.
void expect_outcome(const CliResult& r, const nlohmann::json& c, const std::string& what) {
  const int code = c.at("exit_code").get<int>();
  EXPECT_EQ(r.exit_code, code) << what << "\nstderr: " << r.err;
  // "message": one fragment, or a list of fragments that must all occur.
  const auto& m = c.at("message");
  for (const auto& f : m.is_array() ? m : nlohmann::json::array({m})) {
    EXPECT_NE(r.err.find(f.get<std::string>()), std::string::npos)
        << what << ": expected the message to contain '" << f.get<std::string>() << "'\nstderr: " << r.err;
  }
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << what << "\n" << r.err;
  EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << what << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << what << ": printed a result on failure: " << r.out;
  const std::string prefix = code == 2 ? "quadlab: error: " : "quadlab: numerical failure: ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << what << "\n" << r.err;
}

TEST(BadInputCorpus, EveryFileHasAnExpectationAndThereAreAtLeast40) {
  std::size_t total = 0;
  for (const char* folder : {"studies", "systems", "tables"}) {
    const auto exp = expected(folder);
    EXPECT_EQ(listed(exp), files_in(folder)) << folder;
    total += files_in(folder).size();
  }
  EXPECT_GE(total, 40u);
}

TEST(BadInputCorpus, StudiesFailWithTheirMessageAndWriteNothing) {
  const auto exp = expected("studies");
  for (const auto& [name, c] : exp.at("files").items()) {
    SCOPED_TRACE(name);
    const std::string file = source_path("tests/bad_inputs/studies/" + name);
    if (!c.value("run_only", false)) {
      expect_outcome(run_cli("check " + quoted(file)), c, "check " + name);
    }
    const std::string out = temp_dir() + "/out";
    expect_outcome(run_cli("run " + quoted(file) + " --out " + quoted(out)), c, "run " + name);
    EXPECT_FALSE(fs::exists(out)) << name << ": a failed run created its output directory";
  }
}

TEST(BadInputCorpus, SystemsFailWithTheirMessage) {
  const auto exp = expected("systems");
  for (const auto& [name, c] : exp.at("files").items()) {
    SCOPED_TRACE(name);
    const std::string file = source_path("tests/bad_inputs/systems/" + name);
    const std::string args = replace_all(c.at("args").get<std::string>(), "{file}", quoted(file));
    expect_outcome(run_cli(args), c, args);
  }
}

}  // namespace
}  // namespace quadlab::testing
