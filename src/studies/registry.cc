#include "quadlab/studies/registry.h"

#include <fmt/format.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "quadlab/core/error.h"
#include "quadlab/io/output.h"
#include "quadlab/studies/hover_6dof.h"
#include "quadlab/studies/rig_1dof.h"

// git describe of the source tree when the library was built (cmake/git_describe.cmake); a build
// without it (e.g. the fuzzers' separate project) records the release version only.
#if __has_include("quadlab/git_version.h")
#include "quadlab/git_version.h"
#endif
#ifndef QUADLAB_GIT_DESCRIBE
#define QUADLAB_GIT_DESCRIBE ""
#endif
#ifndef QUADLAB_VERSION
#define QUADLAB_VERSION "unknown"
#endif

namespace quadlab::studies {
namespace {

namespace fs = std::filesystem;

StudyCheck check_rig_1dof(const io::ConfigNode& root) {
  const Rig1DofStudy s = load_rig_1dof(root);
  StudyCheck c;
  c.study = "rig-1dof";
  c.data_files = {{"motors.motor4.data", s.motor4.file}, {"motors.motor2.data", s.motor2.file}};
  if (s.log) {
    // The log through the reader and checks of the run (columns, time order, gaps).
    (void)read_rig_validation_log(*s.log);
    c.data_files.emplace_back("validation.log", s.log->file);
  }
  // The IMU noise generator of the simulations (models::Mpu6050, std::mt19937).
  c.seeds["simulation.imu.seed"] = s.imu.seed;
  return c;
}

StudyCheck check_hover_6dof(const io::ConfigNode& root) {
  (void)load_hover_6dof(root);
  StudyCheck c;
  c.study = "hover-6dof";  // deterministic: no data files, no random numbers
  return c;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open for reading", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read failed", path));
  return ss.str();
}

// ---- SHA-256, FIPS 180-4 §6.2 ---------------------------------------------------------------
constexpr std::array<std::uint32_t, 64> kSha256K = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

constexpr std::uint32_t rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

void sha256_block(std::array<std::uint32_t, 8>& h, const unsigned char* p) {
  std::array<std::uint32_t, 64> w{};
  for (int t = 0; t < 16; ++t) {
    w[t] = (std::uint32_t{p[4 * t]} << 24) | (std::uint32_t{p[4 * t + 1]} << 16) |
           (std::uint32_t{p[4 * t + 2]} << 8) | std::uint32_t{p[4 * t + 3]};
  }
  for (int t = 16; t < 64; ++t) {
    const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
    const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
  for (int t = 0; t < 64; ++t) {
    const std::uint32_t S1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
    const std::uint32_t ch = (e & f) ^ (~e & g);
    const std::uint32_t t1 = k + S1 + ch + kSha256K[t] + w[t];
    const std::uint32_t S0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
    const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
    const std::uint32_t t2 = S0 + maj;
    k = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h[0] += a; h[1] += b; h[2] += c; h[3] += d; h[4] += e; h[5] += f; h[6] += g; h[7] += k;
}

// Path for provenance: relative to the study's directory when below it, else as opened.
std::string relative_to_study(const std::string& file, const std::string& study) {
  const fs::path base = fs::path(study).parent_path();
  const fs::path rel = fs::path(file).lexically_normal().lexically_relative(base.lexically_normal());
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return file;
}

std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "GCC " __VERSION__;
#else
  return "unknown";
#endif
}

std::string build_kind() {
  std::string b;
#ifdef NDEBUG
  b = "optimised (NDEBUG)";
#else
  b = "debug (assertions on)";
#endif
#if defined(__SANITIZE_ADDRESS__)
  b += ", AddressSanitizer";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  b += ", AddressSanitizer";
#endif
#endif
  return b;
}

// Canonical form of a path that may not exist yet (weakly_canonical of its absolute form).
fs::path canonical_of(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) return fs::absolute(p).lexically_normal();
  return c;
}

bool same_file(const fs::path& a, const fs::path& b) {
  if (canonical_of(a) == canonical_of(b)) return true;
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

const std::vector<StudyEntry>& registered_studies() {
  // One row per study. Keep the runner's library code in src/studies/<name>*.cc.
  static const std::vector<StudyEntry> table = {
      {"rig-1dof",
       "thesis 000: 1-DOF rig — identification, model, pole placement, discretization, "
       "sampled-data simulation, controller comparison, validation against a log",
       &run_rig_1dof, &check_rig_1dof},
      {"hover-6dof",
       "thesis 001: 6-DOF quadrotor — linearization at hover, three LQR loops with integral "
       "action, step/ramp/sine scenarios, requirements, cascade, trajectories, validity",
       &run_hover_6dof, &check_hover_6dof},
  };
  return table;
}

const StudyEntry& study_entry(const io::ConfigNode& root) {
  std::vector<std::string> names;
  for (const auto& e : registered_studies()) names.emplace_back(e.name);
  if (!root.is_map() || !root.has("study")) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(root.where() + ": the study file needs a top-level 'study:' key (one of " +
                     known + ")");
  }
  return registered_studies()[root.at("study").choice_index(names)];
}

StudyCheck check_study(const io::ConfigNode& root) { return study_entry(root).check(root); }

StudyCheck check_study_file(const std::string& path) {
  return check_study(io::ConfigNode::load_file(path));
}

std::string sha256_hex(std::string_view bytes) {
  std::array<std::uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                    0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  for (; i + 64 <= n; i += 64) sha256_block(h, p + i);
  // Padding: 0x80, zeros, then the message length in bits as a 64-bit big-endian number.
  std::array<unsigned char, 128> tail{};
  const std::size_t rest = n - i;
  for (std::size_t k = 0; k < rest; ++k) tail[k] = p[i + k];
  tail[rest] = 0x80;
  const std::size_t tail_len = rest + 1 + 8 <= 64 ? 64 : 128;
  const std::uint64_t bits = static_cast<std::uint64_t>(n) * 8u;
  for (int k = 0; k < 8; ++k) tail[tail_len - 1 - k] = static_cast<unsigned char>(bits >> (8 * k));
  sha256_block(h, tail.data());
  if (tail_len == 128) sha256_block(h, tail.data() + 64);
  std::string hex;
  for (const std::uint32_t v : h) hex += fmt::format("{:08x}", v);
  return hex;
}

io::Json study_provenance(const std::string& path, const StudyCheck& check) {
  io::Json p;
  p["quadlab_version"] = QUADLAB_VERSION;
  p["git_describe"] = QUADLAB_GIT_DESCRIBE;
  p["study"] = {{"file", path}, {"sha256", sha256_hex(read_bytes(path))}};
  io::Json data = io::Json::array();
  for (const auto& [field, file] : check.data_files) {
    data.push_back({{"field", field},
                    {"file", relative_to_study(file, path)},
                    {"sha256", sha256_hex(read_bytes(file))}});
  }
  p["data_files"] = data;
  p["seeds"] = check.seeds;
  io::Json platform;
  platform["compiler"] = compiler();
  platform["build"] = build_kind();
  platform["eigen"] = fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                                  EIGEN_MINOR_VERSION);
  struct utsname u {};
  if (::uname(&u) == 0) {
    platform["os"] = fmt::format("{} {}", u.sysname, u.release);
    platform["arch"] = std::string(u.machine);
  }
  p["platform"] = platform;
  return p;
}

StudyOutput run_study_file(const std::string& path) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
  const StudyEntry& entry = study_entry(root);
  // Validation first (fast): a bad file fails before any design or simulation runs, and the
  // check gives the data files and seeds for the provenance.
  const StudyCheck check = entry.check(root);
  StudyOutput out = entry.run(root);
  out.results["provenance"] = study_provenance(path, check);
  out.inputs.clear();
  out.inputs.push_back(path);
  for (const auto& f : check.data_files) out.inputs.push_back(f.second);
  return out;
}

void check_outputs_do_not_overwrite_inputs(const std::vector<std::string>& inputs,
                                           const fs::path& dir,
                                           const std::vector<std::string>& names) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("{}: the output directory is an existing file{}", dir.string(),
                                 std::find(inputs.begin(), inputs.end(), dir.string()) != inputs.end()
                                     ? " (an input of the study)"
                                     : ""));
  }
  for (const auto& name : names) {
    const fs::path target = dir / name;
    for (const auto& in : inputs) {
      if (same_file(target, in)) {
        throw InputError(fmt::format(
            "{}: refusing to write this output: it is the input file {}; choose another --out "
            "directory (nothing was written)",
            target.string(), in));
      }
    }
  }
}

void write_study_output(const StudyOutput& out, const fs::path& dir) {
  std::vector<std::string> names = {"results.json"};
  for (const auto& f : out.files) names.push_back(f.first);
  check_outputs_do_not_overwrite_inputs(out.inputs, dir, names);

  // Stage every file inside `dir` (same file system, so the renames below are atomic), then move
  // them into place, results.json last: a failure while writing leaves the old outputs intact.
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(fmt::format("{}: cannot create the output directory: {}", dir.string(),
                                 ec.message()));
  }
  const fs::path staging = dir / fmt::format(".quadlab-staging.{}", static_cast<long>(::getpid()));
  fs::remove_all(staging, ec);
  std::vector<std::pair<std::string, std::string>> all = out.files;
  all.emplace_back("results.json", out.results.dump(2) + "\n");
  const auto cleanup = [&] {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
  };
  try {
    for (const auto& [name, content] : all) io::write_file_atomic(staging / name, content);
  } catch (const InputError& e) {
    cleanup();
    throw InputError(fmt::format("{} — no output was replaced; the previous outputs in {} are "
                                 "unchanged",
                                 e.what(), dir.string()));
  }
  for (const auto& [name, content] : all) {
    const fs::path target = dir / name;
    fs::create_directories(target.parent_path(), ec);
    if (!ec) fs::rename(staging / name, target, ec);
    if (ec) {
      const std::string why = ec.message();
      cleanup();
      throw InputError(fmt::format("{}: cannot move the new output into place: {} (outputs "
                                   "already moved were replaced; results.json was not written)",
                                   target.string(), why));
    }
  }
  cleanup();
}

}  // namespace quadlab::studies
