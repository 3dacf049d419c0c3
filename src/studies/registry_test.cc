// The study registry's own functions: SHA-256 of the provenance, validation without running, the
// output/input clash check. (The CLI behaviour is tested in tests/cli/robust_outputs_test.cc.)
#include "quadlab/studies/registry.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "quadlab/core/error.h"

namespace quadlab::studies {
namespace {

namespace fs = std::filesystem;

// FIPS 180-4 examples (NIST CSRC "SHA256.pdf", "SHA2_Additional.pdf") and, for the padding
// boundaries (55/56 bytes: length fits / does not fit the last block; 63/64, 119/120), digests of
// runs of 'x' made with coreutils `sha256sum` 9.1.
TEST(Registry, Sha256MatchesReferenceDigests) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256_hex(std::string(55, 'x')), "d5e285683cd4efc02d021a5c62014694958901005d6f71e89e0989fac77e4072");
  EXPECT_EQ(sha256_hex(std::string(56, 'x')), "04c26261370ee7541549d16dee320c723e3fd14671e66a099afe0a377c16888e");
  EXPECT_EQ(sha256_hex(std::string(63, 'x')), "75220b47218278e656f2013bb8f0c455a25eaf01e86c64924e9d48d89776d6f2");
  EXPECT_EQ(sha256_hex(std::string(64, 'x')), "7ce100971f64e7001e8fe5a51973ecdfe1ced42befe7ee8d5fd6219506b5393c");
  EXPECT_EQ(sha256_hex(std::string(119, 'x')), "000b48d4edf0fa7bee3c6236ecd2785baa5db4eeb8bb54341b029e0d9fa5fb0c");
  EXPECT_EQ(sha256_hex(std::string(120, 'x')), "13f05a0b594787f5ecd315edc96141bd3243203d1b7d4f0836f37308b276ba98");
}

TEST(Registry, CheckStudyValidatesBothBundledStudies) {
  const std::string src = QUADLAB_SOURCE_DIR;
  const StudyCheck rig = check_study_file(src + "/examples/rig-1dof/study.yaml");
  EXPECT_EQ(rig.study, "rig-1dof");
  ASSERT_EQ(rig.data_files.size(), 3u);
  EXPECT_EQ(rig.data_files[2].first, "validation.log");
  EXPECT_EQ(rig.seeds.at("simulation.imu.seed"), 1);
  const StudyCheck hover = check_study_file(src + "/examples/hover-6dof/study.yaml");
  EXPECT_EQ(hover.study, "hover-6dof");
  EXPECT_TRUE(hover.data_files.empty());
  EXPECT_TRUE(hover.seeds.empty());
}

TEST(Registry, CheckWithDesignsAddsTheDesignTimeGuardRails) {
  const std::string src = QUADLAB_SOURCE_DIR;
  for (const char* f : {"/examples/rig-1dof/study.yaml", "/examples/hover-6dof/study.yaml"}) {
    SCOPED_TRACE(f);
    const StudyCheck plain = check_study_file(src + f);
    const StudyCheck full = check_study_file_with_designs(src + f);
    // check_study_file stops before the designs (what `run` validates first, and the fuzzer).
    EXPECT_TRUE(plain.warnings.empty());
    EXPECT_TRUE(plain.guard_rails_checked.empty());
    EXPECT_EQ(full.study, plain.study);
    EXPECT_EQ(full.data_files, plain.data_files);
    EXPECT_EQ(full.seeds, plain.seeds);
    EXPECT_GE(full.guard_rails_checked.size(), 10u);
    EXPECT_FALSE(full.warnings.empty());  // both bundled studies have known design warnings
    for (const auto& w : full.warnings) EXPECT_TRUE(w.at("scenario").is_null()) << w;  // design-time only
  }
}

TEST(Registry, CheckStudyRejectsAMissingOrUnknownStudyKey) {
  const auto no_key = io::ConfigNode::load_string("title: x\n", "s.yaml");
  EXPECT_THROW(check_study(no_key), InputError);
  const auto list = io::ConfigNode::load_string("- 1\n- 2\n", "s.yaml");
  EXPECT_THROW(check_study(list), InputError);
  try {
    check_study(io::ConfigNode::load_string("study: hover-6dfo\n", "s.yaml"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:1:8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hover-6dof"), std::string::npos) << e.what();
  }
}

TEST(Registry, OutputsMayNotOverwriteInputs) {
  const fs::path dir = fs::temp_directory_path() / ("quadlab_registry_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "data.csv") << "1,2\n";
  const std::vector<std::string> inputs = {(dir / "data.csv").string()};
  EXPECT_NO_THROW(check_outputs_do_not_overwrite_inputs(inputs, dir, {"results.json", "x/data.csv"}));
  EXPECT_THROW(check_outputs_do_not_overwrite_inputs(inputs, dir, {"results.json", "data.csv"}), InputError);
  EXPECT_THROW(check_outputs_do_not_overwrite_inputs(inputs, dir / "sub" / "..", {"data.csv"}), InputError);
  EXPECT_THROW(check_outputs_do_not_overwrite_inputs(inputs, dir / "sub", {"../data.csv"}), InputError);
  // a symbolic link to the input is the same file
  fs::create_symlink(dir / "data.csv", dir / "sub" / "link.csv");
  EXPECT_THROW(check_outputs_do_not_overwrite_inputs(inputs, dir / "sub", {"link.csv"}), InputError);
  // an existing file as the output directory
  EXPECT_THROW(check_outputs_do_not_overwrite_inputs({}, dir / "data.csv", {"results.json"}), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace quadlab::studies
