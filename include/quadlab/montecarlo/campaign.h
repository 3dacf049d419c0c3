// The study-independent part of a Monte Carlo campaign (docs/montecarlo.md): running runs on
// threads, shards, the shard file format, merging, the summary (results.json) and the figures.
//
// A campaign is identified by its study (name and FNV-1a hash of the study file's text), the hash
// of its uncertainty section (canonical JSON), the seed and the number of runs. Run i's result
// depends only on (campaign, i) (core/random.h), so any split of the runs over threads,
// processes or machines gives the same records; summaries are computed from the records in
// run-index order, so they are bit-identical too.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "quadlab/io/json.h"
#include "quadlab/montecarlo/statistics.h"
#include "quadlab/report/figure.h"

namespace quadlab::montecarlo {

/// The result of one run.
struct RunRecord {
  long index = 0;                               ///< run index in [0, runs); −1 for the nominal run
  std::vector<double> parameters;               ///< sampled values, CampaignDefinition::parameter_names order
  std::vector<std::optional<double>> metrics;   ///< CampaignDefinition::metrics order; nullopt = missing
  bool stable = true;                           ///< every scenario met the stability criteria
};

/// What makes two shards parts of the same campaign.
struct CampaignId {
  std::string study;             ///< the study's name ("hover-6dof")
  std::string study_hash;        ///< "fnv1a64:<16 hex digits>" of the study file's bytes
  std::string uncertainty_hash;  ///< same, of the canonical JSON of the uncertainty section
  std::uint64_t seed = 0;        ///< --seed
  long runs = 0;                 ///< --runs (of the whole campaign, not of a shard)
};

/// Everything the summary needs besides the run records (stored in every shard file).
struct CampaignDefinition {
  CampaignId id;  ///< identifies the campaign: study, study and uncertainty hashes, seed, runs
  io::Json uncertainty;                    ///< canonical JSON of the uncertainty section
  /// The controller the runs used (study-specific: for hover-6dof which design, its gains and
  /// maxima); echoed in results.json `controller`. Determined by the study file and uncertainty,
  /// so covered by their hashes.
  io::Json controller;
  std::vector<std::string> parameter_names;  ///< uncertain parameters, in study-file order
  std::vector<double> nominal_parameters;  ///< same order
  std::vector<MetricInfo> metrics;         ///< the scenario metrics recorded per run
  RunRecord nominal;                       ///< the nominal plant without noise (index −1)
  std::size_t worst_metric = 0;            ///< index in `metrics` that ranks the worst case
};

/// FNV-1a 64-bit hash of `bytes` as "fnv1a64:" followed by 16 lower-case hex digits.
std::string fnv1a64_hex(std::string_view bytes);

/// One shard of a campaign: shard `index` of `count` (0 ≤ index < count).
struct Shard {
  long index = 0;  ///< K
  long count = 1;  ///< N
};

/// Parses "K/N" (whole numbers, 0 ≤ K < N). Throws InputError "--shard must be K/N with
/// 0 ≤ K < N, got '…'" otherwise.
Shard parse_shard(const std::string& text);

/// The runs of shard `s`: [⌊K·runs/N⌋, ⌊(K+1)·runs/N⌋) — contiguous blocks whose sizes differ by
/// at most one. Throws InputError if N > runs (a shard would be empty) or runs < 1.
std::pair<long, long> shard_runs(long runs, const Shard& s);

/// Checks the run options: runs ≥ 1, threads ≥ 1, and the shard against runs. Throws InputError
/// "--runs must be a positive whole number, got -5" etc.
void validate_run_options(long runs, long threads, const Shard& shard);

/// Runs runs [begin, end) on `threads` std::threads (each takes the next unclaimed index) and
/// returns their records in index order. `run(i)` must be thread-safe and depend only on i.
/// `progress(done)` is called from the calling thread only, with the number of finished runs. If
/// runs throw, the remaining runs are skipped and the exception of the lowest failed run index is
/// rethrown after all threads have joined.
std::vector<RunRecord> run_campaign(long begin, long end, long threads, const std::function<RunRecord(long)>& run,
                                    const std::function<void(long)>& progress = {});

/// The shard file: {"format": "quadlab-montecarlo-shard", "version": 1, "campaign": {...},
/// "shard": {"index", "count", "first_run", "end_run"}, "runs": [{"run", "stable", "parameters",
/// "metrics"}, ...]}. Doubles round-trip exactly through this JSON.
io::Json shard_to_json(const CampaignDefinition& def, const Shard& shard, const std::vector<RunRecord>& records);

/// A shard file read back.
struct ShardData {
  CampaignDefinition def;          ///< the campaign the shard belongs to
  Shard shard;                     ///< which shard (K of N)
  std::vector<RunRecord> records;  ///< its runs, in run-index order
  std::string source;  ///< the file it came from (for messages)
};

/// Reads a shard file's JSON. Throws InputError naming `source` and the field if it is not a
/// shard file or is malformed (wrong sizes, run indices outside the shard's range or out of order).
ShardData shard_from_json(const io::Json& j, const std::string& source);

/// Checks that `shards` are all the shards of one campaign — same study, study hash,
/// uncertainty, seed, runs and shard count, each shard index exactly once — and returns the
/// definition and every run record in index order. Throws InputError: "cannot merge: A and B are
/// shards of different campaigns (seed 1 vs 2)", "shard 3/8 appears twice (A, B)",
/// "shards 2, 5 of 8 are missing", or no shards at all.
std::pair<CampaignDefinition, std::vector<RunRecord>> merge_shards(const std::vector<ShardData>& shards);

/// results.json: campaign identity and uncertainty, per-metric distribution (count, mean, std,
/// min, p5, p50, p95, max, their run indices), nominal values, fraction stable and the unstable
/// runs, the worst case (unstable runs rank worst, then runs missing the worst-case metric, then
/// the largest value; lowest index on ties) with its parameters, and the correlation of each
/// parameter with the worst-case metric. Depends only on `def` and `records` (index order).
io::Json campaign_results(const CampaignDefinition& def, const std::vector<RunRecord>& records);

/// The figures: histograms of the overshoot of each step scenario, a histogram of the worst-case
/// metric, and a scatter plot of the worst-case metric against the most correlated parameter.
/// Pairs of (file stem under figures/, figure).
std::vector<std::pair<std::string, report::Figure>> campaign_figures(const CampaignDefinition& def,
                                                                     const std::vector<RunRecord>& records);

/// Writes results.json, runs.json (the records, in the shard format with shard 0/1) and — when
/// `figures` — the figures under figures/ (SVG, PNG, CSV via report::render_figure) into `dir`,
/// each file atomically. Returns the written paths relative to `dir`. Throws InputError if a file
/// cannot be written, NumericalError if gnuplot fails.
std::vector<std::string> write_campaign(const std::filesystem::path& dir, const CampaignDefinition& def,
                                        const std::vector<RunRecord>& records, bool figures);

}  // namespace quadlab::montecarlo
