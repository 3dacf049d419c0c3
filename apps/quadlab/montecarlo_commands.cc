// `quadlab montecarlo STUDY.yaml --runs N --seed S [--threads T] [--shard K/N] --out DIR` and
// `quadlab montecarlo merge SHARDS... --out DIR` (docs/montecarlo.md).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/io/config.h"
#include "quadlab/io/output.h"
#include "quadlab/montecarlo/campaign.h"
#include "quadlab/montecarlo/hover_campaign.h"
#include "quadlab/report/progress.h"

namespace quadlab::cli {
namespace {

namespace fs = std::filesystem;
namespace mc = montecarlo;

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(fmt::format("{}: cannot open", path));
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> shard_files(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  for (const auto& a : args) {
    if (fs::is_directory(a)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(a)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file() && name.rfind("shard-", 0) == 0 && e.path().extension() == ".json")
          found.push_back(e.path().string());
      }
      if (found.empty()) throw InputError(fmt::format("{}: directory holds no shard-K-of-N.json file", a));
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(a)) {
      files.push_back(a);
    } else {
      throw InputError(fmt::format("{}: no such shard file or directory", a));
    }
  }
  return files;
}

void register_montecarlo(CLI::App& app, GlobalOptions&) {
  static std::string study, out_dir, shard_text, merge_out;
  static long long runs = 0, threads = 0;
  static std::uint64_t seed = 0;
  static bool no_figures = false, merge_no_figures = false;
  static std::vector<std::string> merge_inputs;
  static CLI::Option *runs_opt = nullptr, *seed_opt = nullptr, *threads_opt = nullptr;

  auto* mc_cmd = app.add_subcommand(
      "montecarlo",
      "Monte Carlo robustness campaign of a hover-6dof study file with an uncertainty: section: the controller is "
      "designed once on the nominal model (the study's redesign, or the thesis's loops with uncertainty.design: "
      "thesis), every run perturbs the plant and simulates the scenarios. Writes "
      "DIR/results.json (distributions, fraction stable, worst case), DIR/runs.json and DIR/figures/; with --shard "
      "K/N only DIR/shard-K-of-N.json (combine with `quadlab montecarlo merge`). Results are identical for any "
      "--threads and for shards + merge.");
  mc_cmd->add_option("study", study, "Study file (YAML) with an uncertainty: section");
  runs_opt = mc_cmd->add_option("--runs", runs, "Number of runs of the whole campaign (≥ 1)");
  seed_opt = mc_cmd->add_option("--seed", seed, "Campaign seed (non-negative integer); run i uses streams derived from (seed, i)");
  threads_opt = mc_cmd->add_option("--threads", threads, "Worker threads (default: the number of cores)");
  mc_cmd->add_option("--shard", shard_text, "Run only shard K of N (K = 0 … N−1), e.g. $SLURM_ARRAY_TASK_ID/16");
  mc_cmd->add_option("--out", out_dir, "Output directory (created if missing)");
  mc_cmd->add_flag("--no-figures", no_figures, "Do not render the figures (no gnuplot needed)");
  set_action(mc_cmd, [] {
    if (study.empty()) throw InputError("montecarlo: the study file is required (quadlab montecarlo STUDY.yaml --runs N --seed S --out DIR)");
    if (runs_opt->count() == 0) throw InputError("montecarlo: --runs N is required");
    if (seed_opt->count() == 0) throw InputError("montecarlo: --seed S is required (results depend on it)");
    if (out_dir.empty()) throw InputError("montecarlo: --out DIR is required");
    const long hw = std::max(1L, static_cast<long>(std::thread::hardware_concurrency()));
    const long t = threads_opt->count() ? static_cast<long>(std::clamp<long long>(threads, -(1LL << 20), 1LL << 20)) : hw;
    const bool sharded = !shard_text.empty();
    const mc::Shard shard = sharded ? mc::parse_shard(shard_text) : mc::Shard{0, 1};
    const long n = static_cast<long>(std::clamp<long long>(runs, -(1LL << 40), 1LL << 40));
    mc::validate_run_options(n, t, shard);

    const auto root = io::ConfigNode::load_file(study);
    const std::string text = read_text(study);
    const auto t0 = std::chrono::steady_clock::now();
    const mc::HoverCampaign campaign = mc::make_hover_campaign(root);
    const mc::CampaignDefinition def = mc::hover_campaign_definition(campaign, text, seed, n);
    const auto [first, end] = mc::shard_runs(n, shard);
    const auto t1 = std::chrono::steady_clock::now();
    report::Progress progress(sharded ? fmt::format("montecarlo shard {}/{}", shard.index, shard.count) : "montecarlo",
                              static_cast<double>(end - first));
    const std::vector<mc::RunRecord> records = mc::run_campaign(
        first, end, t, [&](long i) { return mc::run_hover_campaign(campaign, seed, i); },
        [&](long done) { progress.update(static_cast<double>(done)); });
    progress.finish();
    const auto t2 = std::chrono::steady_clock::now();
    const double setup_s = std::chrono::duration<double>(t1 - t0).count();
    const double run_s = std::chrono::duration<double>(t2 - t1).count();

    Json files = Json::array();
    Json out{{"study", def.id.study}, {"design", def.controller.value("design", "")}, {"out", out_dir},
             {"runs", n}, {"seed", seed}, {"threads", t}};
    if (sharded) {
      const std::string name = fmt::format("shard-{}-of-{}.json", shard.index, shard.count);
      io::write_file_atomic(fs::path(out_dir) / name, mc::shard_to_json(def, shard, records).dump() + "\n");
      files.push_back(name);
      out["shard"] = {{"index", shard.index}, {"count", shard.count}, {"first_run", first}, {"end_run", end}};
    } else {
      for (const auto& f : mc::write_campaign(out_dir, def, records, !no_figures)) files.push_back(f);
      long stable = 0;
      for (const auto& r : records) stable += r.stable ? 1 : 0;
      out["fraction_stable"] = static_cast<double>(stable) / static_cast<double>(records.size());
    }
    out["runs_simulated"] = end - first;
    out["setup_s"] = setup_s;
    out["simulation_s"] = run_s;
    out["runs_per_second"] = run_s > 0 ? static_cast<double>(end - first) / run_s : 0.0;
    out["files"] = files;
    return out;
  });

  auto* merge = mc_cmd->add_subcommand(
      "merge", "Combine the shard files of one campaign (files, or directories holding shard-K-of-N.json) into "
               "exactly the single-run outputs: DIR/results.json, DIR/runs.json, DIR/figures/. Refuses shards of "
               "different campaigns and missing or duplicate shards (exit 2).");
  merge->add_option("shards", merge_inputs, "Shard files or directories")->required();
  merge->add_option("--out", merge_out, "Output directory (created if missing)")->required();
  merge->add_flag("--no-figures", merge_no_figures, "Do not render the figures");
  set_action(merge, [] {
    std::vector<mc::ShardData> shards;
    for (const auto& f : shard_files(merge_inputs)) shards.push_back(mc::shard_from_json(io::read_json_file(f), f));
    const auto [def, records] = mc::merge_shards(shards);
    Json files = Json::array();
    for (const auto& f : mc::write_campaign(merge_out, def, records, !merge_no_figures)) files.push_back(f);
    long stable = 0;
    for (const auto& r : records) stable += r.stable ? 1 : 0;
    return Json{{"study", def.id.study},
                {"out", merge_out},
                {"runs", def.id.runs},
                {"shards", shards.size()},
                {"fraction_stable", static_cast<double>(stable) / static_cast<double>(records.size())},
                {"files", files}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(75, register_montecarlo);

}  // namespace quadlab::cli
