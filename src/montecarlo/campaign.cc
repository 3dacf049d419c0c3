// Campaign engine: threads, shards, shard files, merge, summary and figures (montecarlo/campaign.h).
#include "quadlab/montecarlo/campaign.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <thread>

#include "quadlab/core/error.h"
#include "quadlab/io/output.h"

namespace quadlab::montecarlo {
namespace {

using io::Json;

constexpr const char* kShardFormat = "quadlab-montecarlo-shard";
constexpr int kShardVersion = 1;

Json optional_json(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? Json(*v) : Json(nullptr);
}

Json definition_json(const CampaignDefinition& d) {
  Json params = Json::array();
  for (std::size_t i = 0; i < d.parameter_names.size(); ++i)
    params.push_back({{"name", d.parameter_names[i]}, {"nominal", d.nominal_parameters[i]}});
  Json metrics = Json::array();
  for (const auto& m : d.metrics) metrics.push_back({{"scenario", m.scenario}, {"name", m.name}, {"unit", m.unit}});
  Json nominal = Json::array();
  for (const auto& v : d.nominal.metrics) nominal.push_back(optional_json(v));
  return Json{{"study", d.id.study},
              {"study_hash", d.id.study_hash},
              {"uncertainty_hash", d.id.uncertainty_hash},
              {"seed", d.id.seed},
              {"runs", d.id.runs},
              {"uncertainty", d.uncertainty},
              {"controller", d.controller},
              {"parameters", params},
              {"metrics", metrics},
              {"nominal_metrics", nominal},
              {"nominal_stable", d.nominal.stable},
              {"worst_case_metric", d.metrics.at(d.worst_metric).key()}};
}

[[noreturn]] void bad_shard(const std::string& source, const std::string& what) {
  throw InputError(fmt::format("{}: not a valid Monte Carlo shard file: {}", source, what));
}

const Json& member(const Json& j, const char* key, const std::string& source, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) bad_shard(source, fmt::format("{} has no '{}'", where, key));
  return j.at(key);
}

std::optional<double> optional_from(const Json& v, const std::string& source, const std::string& where) {
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) bad_shard(source, where + " must be a number or null");
  return v.get<double>();
}

CampaignDefinition definition_from_json(const Json& c, const std::string& src) {
  CampaignDefinition d;
  try {
    d.id.study = member(c, "study", src, "campaign").get<std::string>();
    d.id.study_hash = member(c, "study_hash", src, "campaign").get<std::string>();
    d.id.uncertainty_hash = member(c, "uncertainty_hash", src, "campaign").get<std::string>();
    d.id.seed = member(c, "seed", src, "campaign").get<std::uint64_t>();
    d.id.runs = member(c, "runs", src, "campaign").get<long>();
    d.uncertainty = member(c, "uncertainty", src, "campaign");
    d.controller = member(c, "controller", src, "campaign");
    for (const auto& p : member(c, "parameters", src, "campaign")) {
      d.parameter_names.push_back(member(p, "name", src, "campaign.parameters[]").get<std::string>());
      d.nominal_parameters.push_back(member(p, "nominal", src, "campaign.parameters[]").get<double>());
    }
    for (const auto& m : member(c, "metrics", src, "campaign")) {
      d.metrics.push_back({member(m, "scenario", src, "campaign.metrics[]").get<std::string>(),
                           member(m, "name", src, "campaign.metrics[]").get<std::string>(),
                           member(m, "unit", src, "campaign.metrics[]").get<std::string>()});
    }
    d.nominal.index = -1;
    d.nominal.parameters = d.nominal_parameters;
    for (const auto& v : member(c, "nominal_metrics", src, "campaign"))
      d.nominal.metrics.push_back(optional_from(v, src, "campaign.nominal_metrics[]"));
    d.nominal.stable = member(c, "nominal_stable", src, "campaign").get<bool>();
    const std::string worst = member(c, "worst_case_metric", src, "campaign").get<std::string>();
    bool found = false;
    for (std::size_t i = 0; i < d.metrics.size(); ++i) {
      if (d.metrics[i].key() == worst) {
        d.worst_metric = i;
        found = true;
      }
    }
    if (!found) bad_shard(src, "campaign.worst_case_metric is not one of campaign.metrics");
  } catch (const Json::exception& e) {
    bad_shard(src, std::string("campaign: ") + e.what());
  }
  if (d.nominal.metrics.size() != d.metrics.size()) bad_shard(src, "campaign.nominal_metrics has the wrong size");
  if (d.id.runs < 1) bad_shard(src, "campaign.runs must be positive");
  return d;
}

// Histogram of the finite values: `bins` equal bins over [min, max].
report::Subplot histogram(const std::vector<double>& v, const std::string& xlabel, const std::string& title) {
  report::Subplot sp;
  sp.title = title;
  sp.xlabel = xlabel;
  sp.ylabel = "runs";
  sp.legend = report::LegendPosition::kNone;
  double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
  if (!(hi > lo)) {
    const double pad = std::max(std::abs(lo) * 1e-3, 1e-12);
    lo -= pad;
    hi += pad;
  }
  const int bins = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(v.size())))), 5, 30);
  const double w = (hi - lo) / bins;
  std::vector<double> x(bins), y(bins, 0.0);
  for (int b = 0; b < bins; ++b) x[b] = lo + (b + 0.5) * w;
  for (double a : v) y[std::min(bins - 1, static_cast<int>((a - lo) / w))] += 1.0;
  report::Series s("", x, y, report::SeriesStyle::kBars);
  s.bar_width = 0.9 * w;
  sp.series.push_back(s);
  sp.xrange = report::Range{lo, hi};
  sp.yrange = report::Range{0.0, *std::max_element(y.begin(), y.end()) * 1.1};
  return sp;
}

std::string label_of(const MetricInfo& m) { return fmt::format("{} [{}]", m.key(), m.unit); }

}  // namespace

std::string fnv1a64_hex(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

Shard parse_shard(const std::string& text) {
  const auto fail = [&]() -> Shard {
    throw InputError(fmt::format("--shard must be K/N with whole numbers 0 ≤ K < N (K counts from 0), got '{}'", text));
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return fail();
  const auto whole = [](const std::string& s) {
    return !s.empty() && s.size() <= 12 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
  if (!whole(k) || !whole(n)) return fail();
  Shard s{std::stol(k), std::stol(n)};
  if (s.count < 1 || s.index >= s.count) return fail();
  return s;
}

std::pair<long, long> shard_runs(long runs, const Shard& s) {
  if (runs < 1) throw InputError(fmt::format("--runs must be a positive whole number, got {}", runs));
  if (s.count > runs)
    throw InputError(fmt::format("--shard {}/{}: more shards ({}) than runs ({}); some shards would be empty",
                                 s.index, s.count, s.count, runs));
  __extension__ using Wide = __int128;  // k·runs may exceed 64 bits for a hand-edited shard file
  const auto at = [&](long k) { return static_cast<long>((static_cast<Wide>(k) * runs) / s.count); };
  return {at(s.index), at(s.index + 1)};
}

void validate_run_options(long runs, long threads, const Shard& shard) {
  if (runs < 1) throw InputError(fmt::format("--runs must be a positive whole number, got {}", runs));
  if (runs > 100000000) throw InputError(fmt::format("--runs must be at most 100000000, got {}", runs));
  if (threads < 1) throw InputError(fmt::format("--threads must be at least 1, got {}", threads));
  if (threads > 1024) throw InputError(fmt::format("--threads must be at most 1024, got {}", threads));
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw InputError(fmt::format("--shard {}/{} is out of range (need 0 ≤ K < N)", shard.index, shard.count));
  shard_runs(runs, shard);
}

std::vector<RunRecord> run_campaign(long begin, long end, long threads, const std::function<RunRecord(long)>& run,
                                    const std::function<void(long)>& progress) {
  const long n = std::max(0L, end - begin);
  std::vector<RunRecord> out(static_cast<std::size_t>(n));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  std::atomic<long> next{0}, done{0};
  std::atomic<bool> failed{false};
  const auto worker = [&] {
    for (;;) {
      const long i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        out[static_cast<std::size_t>(i)] = run(begin + i);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        failed.store(true);
      }
      done.fetch_add(1);
    }
  };
  const long t = std::clamp(threads, 1L, std::max(1L, n));
  if (t == 1) {
    for (;;) {
      const long i = next.load();
      if (i >= n || failed.load()) break;
      next.store(i + 1);
      try {
        out[static_cast<std::size_t>(i)] = run(begin + i);
      } catch (...) {
        errors[static_cast<std::size_t>(i)] = std::current_exception();
        failed.store(true);
      }
      done.store(i + 1);
      if (progress) progress(i + 1);
    }
  } else {
    std::vector<std::thread> pool;
    for (long k = 0; k < t; ++k) pool.emplace_back(worker);
    while (done.load() < n && !failed.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (progress) progress(done.load());
    }
    for (auto& th : pool) th.join();
    if (progress) progress(done.load());
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

Json shard_to_json(const CampaignDefinition& def, const Shard& shard, const std::vector<RunRecord>& records) {
  Json runs = Json::array();
  for (const auto& r : records) {
    Json m = Json::array();
    for (const auto& v : r.metrics) m.push_back(optional_json(v));
    runs.push_back({{"run", r.index}, {"stable", r.stable}, {"parameters", r.parameters}, {"metrics", m}});
  }
  const auto range = shard_runs(def.id.runs, shard);
  return Json{{"format", kShardFormat},
              {"version", kShardVersion},
              {"campaign", definition_json(def)},
              {"shard", {{"index", shard.index}, {"count", shard.count}, {"first_run", range.first}, {"end_run", range.second}}},
              {"runs", runs}};
}

ShardData shard_from_json(const Json& j, const std::string& src) {
  if (!j.is_object() || j.value("format", std::string()) != kShardFormat)
    bad_shard(src, fmt::format("\"format\" is not \"{}\" (give the shard-K-of-N.json files or runs.json that quadlab montecarlo wrote)", kShardFormat));
  if (j.value("version", 0) != kShardVersion) bad_shard(src, fmt::format("unsupported version (expected {})", kShardVersion));
  ShardData s;
  s.source = src;
  s.def = definition_from_json(member(j, "campaign", src, "the file"), src);
  try {
    const Json& sh = member(j, "shard", src, "the file");
    s.shard.index = member(sh, "index", src, "shard").get<long>();
    s.shard.count = member(sh, "count", src, "shard").get<long>();
  } catch (const Json::exception& e) {
    bad_shard(src, std::string("shard: ") + e.what());
  }
  if (s.shard.count < 1 || s.shard.index < 0 || s.shard.index >= s.shard.count || s.shard.count > s.def.id.runs)
    bad_shard(src, fmt::format("shard {}/{} is out of range for {} runs", s.shard.index, s.shard.count, s.def.id.runs));
  const auto range = shard_runs(s.def.id.runs, s.shard);
  const Json& runs = member(j, "runs", src, "the file");
  if (!runs.is_array()) bad_shard(src, "\"runs\" must be a list");
  long expect = range.first;
  for (const auto& r : runs) {
    RunRecord rec;
    try {
      rec.index = member(r, "run", src, "runs[]").get<long>();
      rec.stable = member(r, "stable", src, "runs[]").get<bool>();
      rec.parameters = member(r, "parameters", src, "runs[]").get<std::vector<double>>();
      for (const auto& v : member(r, "metrics", src, "runs[]")) rec.metrics.push_back(optional_from(v, src, "runs[].metrics[]"));
    } catch (const Json::exception& e) {
      bad_shard(src, std::string("runs: ") + e.what());
    }
    if (rec.index != expect)
      bad_shard(src, fmt::format("run {} found where run {} was expected (shard {}/{} holds runs {}–{})", rec.index, expect,
                                 s.shard.index, s.shard.count, range.first, range.second - 1));
    if (rec.parameters.size() != s.def.parameter_names.size() || rec.metrics.size() != s.def.metrics.size())
      bad_shard(src, fmt::format("run {} has {} parameters and {} metrics, the campaign {} and {}", rec.index,
                                 rec.parameters.size(), rec.metrics.size(), s.def.parameter_names.size(), s.def.metrics.size()));
    ++expect;
    s.records.push_back(std::move(rec));
  }
  if (expect != range.second)
    bad_shard(src, fmt::format("shard {}/{} must hold runs {}–{} but ends at run {}", s.shard.index, s.shard.count, range.first,
                               range.second - 1, expect - 1));
  return s;
}

std::pair<CampaignDefinition, std::vector<RunRecord>> merge_shards(const std::vector<ShardData>& shards) {
  if (shards.empty()) throw InputError("merge: no shard files given");
  const ShardData& a = shards.front();
  for (const ShardData& b : shards) {
    std::vector<std::string> diff;
    const CampaignId &x = a.def.id, &y = b.def.id;
    if (x.study != y.study) diff.push_back(fmt::format("study {} vs {}", x.study, y.study));
    if (x.study_hash != y.study_hash) diff.push_back(fmt::format("study file {} vs {}", x.study_hash, y.study_hash));
    if (x.uncertainty_hash != y.uncertainty_hash)
      diff.push_back(fmt::format("uncertainty {} vs {}", x.uncertainty_hash, y.uncertainty_hash));
    if (x.seed != y.seed) diff.push_back(fmt::format("seed {} vs {}", x.seed, y.seed));
    if (x.runs != y.runs) diff.push_back(fmt::format("runs {} vs {}", x.runs, y.runs));
    if (a.shard.count != b.shard.count) diff.push_back(fmt::format("shard count {} vs {}", a.shard.count, b.shard.count));
    if (diff.empty() && definition_json(a.def) != definition_json(b.def)) diff.push_back("campaign definitions differ");
    if (!diff.empty()) {
      std::string d;
      for (const auto& s : diff) d += (d.empty() ? "" : "; ") + s;
      throw InputError(fmt::format("cannot merge: {} and {} are shards of different campaigns ({})", a.source, b.source, d));
    }
  }
  std::map<long, const ShardData*> by_index;
  for (const ShardData& s : shards) {
    const auto [it, inserted] = by_index.emplace(s.shard.index, &s);
    if (!inserted)
      throw InputError(fmt::format("cannot merge: shard {}/{} appears twice ({}, {})", s.shard.index, s.shard.count,
                                   it->second->source, s.source));
  }
  std::vector<long> missing;
  for (long k = 0; k < a.shard.count; ++k)
    if (!by_index.count(k)) missing.push_back(k);
  if (!missing.empty()) {
    std::string m;
    for (std::size_t i = 0; i < missing.size() && i < 20; ++i) m += (m.empty() ? "" : ", ") + std::to_string(missing[i]);
    if (missing.size() > 20) m += ", …";
    throw InputError(fmt::format("cannot merge: {} of {} shards missing (shard{} {} of {})", missing.size(), a.shard.count,
                                 missing.size() > 1 ? "s" : "", m, a.shard.count));
  }
  std::vector<RunRecord> all;
  all.reserve(static_cast<std::size_t>(a.def.id.runs));
  for (const auto& [k, s] : by_index) all.insert(all.end(), s->records.begin(), s->records.end());
  return {a.def, std::move(all)};
}

Json campaign_results(const CampaignDefinition& def, const std::vector<RunRecord>& records) {
  std::vector<long> idx;
  for (const auto& r : records) idx.push_back(r.index);
  Json metrics = Json::object();
  for (std::size_t m = 0; m < def.metrics.size(); ++m) {
    std::vector<std::optional<double>> v;
    for (const auto& r : records) v.push_back(r.metrics[m]);
    const MetricSummary s = summarize(v, idx);
    Json j{{"unit", def.metrics[m].unit}, {"count", s.count}, {"missing", records.size() - s.count},
           {"nominal", optional_json(def.nominal.metrics[m])}};
    if (s.count > 0) {
      j.update(Json{{"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"p5", s.p5}, {"p50", s.p50}, {"p95", s.p95},
                    {"max", s.max}, {"min_run", s.min_run}, {"max_run", s.max_run}});
    }
    metrics[def.metrics[m].scenario][def.metrics[m].name] = j;
  }
  Json params = Json::object();
  for (std::size_t p = 0; p < def.parameter_names.size(); ++p) {
    std::vector<std::optional<double>> v;
    for (const auto& r : records) v.emplace_back(r.parameters[p]);
    const MetricSummary s = summarize(v, idx);
    params[def.parameter_names[p]] = {{"nominal", def.nominal_parameters[p]}, {"mean", s.mean}, {"std", s.std},
                                      {"min", s.min}, {"max", s.max}};
  }
  long stable = 0;
  Json unstable = Json::array();
  for (const auto& r : records) {
    if (r.stable) ++stable;
    else if (unstable.size() < 1000) unstable.push_back(r.index);
  }
  // Worst case: unstable, then missing the worst-case metric, then the largest value.
  const std::size_t wm = def.worst_metric;
  const RunRecord* worst = nullptr;
  const auto rank = [&](const RunRecord& r) { return !r.stable ? 2 : !r.metrics[wm] ? 1 : 0; };
  for (const auto& r : records) {
    if (!worst) {
      worst = &r;
      continue;
    }
    const int a = rank(r), b = rank(*worst);
    if (a > b || (a == b && a == 0 && *r.metrics[wm] > *worst->metrics[wm])) worst = &r;
  }
  Json worst_json = nullptr;
  if (worst) {
    Json wp = Json::object(), wmx = Json::object();
    for (std::size_t p = 0; p < def.parameter_names.size(); ++p) wp[def.parameter_names[p]] = worst->parameters[p];
    for (std::size_t m = 0; m < def.metrics.size(); ++m) wmx[def.metrics[m].key()] = optional_json(worst->metrics[m]);
    worst_json = {{"run", worst->index},
                  {"metric", def.metrics[wm].key()},
                  {"value", optional_json(worst->metrics[wm])},
                  {"stable", worst->stable},
                  {"ranking", "unstable runs first, then runs missing the metric, then the largest value"},
                  {"parameters", wp},
                  {"metrics", wmx}};
  }
  Json corr = Json::object();
  std::string most;
  double best = -1.0;
  std::vector<std::optional<double>> wv;
  for (const auto& r : records) wv.push_back(r.metrics[wm]);
  for (std::size_t p = 0; p < def.parameter_names.size(); ++p) {
    std::vector<double> x;
    for (const auto& r : records) x.push_back(r.parameters[p]);
    const auto c = correlation(x, wv);
    corr[def.parameter_names[p]] = optional_json(c);
    if (c && std::abs(*c) > best) {
      best = std::abs(*c);
      most = def.parameter_names[p];
    }
  }
  return Json{{"study", def.id.study},
              {"campaign",
               {{"study_hash", def.id.study_hash},
                {"uncertainty_hash", def.id.uncertainty_hash},
                {"seed", def.id.seed},
                {"runs", def.id.runs}}},
              {"units", "SI: m, s, rad, N, kg, kg·m²; overshoot in %"},
              {"uncertainty", def.uncertainty},
              {"controller", def.controller},
              {"metrics", metrics},
              {"parameters", params},
              {"nominal_stable", def.nominal.stable},
              {"fraction_stable", static_cast<double>(stable) / static_cast<double>(records.size())},
              {"unstable_runs", unstable},
              {"unstable_count", static_cast<long>(records.size()) - stable},
              {"worst_case", worst_json},
              {"influence",
               {{"metric", def.metrics[wm].key()},
                {"method", "Pearson correlation over the runs where the metric exists"},
                {"correlation", corr},
                {"most_influential", most.empty() ? Json(nullptr) : Json(most)}}}};
}

std::vector<std::pair<std::string, report::Figure>> campaign_figures(const CampaignDefinition& def,
                                                                     const std::vector<RunRecord>& records) {
  std::vector<std::pair<std::string, report::Figure>> figs;
  const auto values = [&](std::size_t m) {
    std::vector<double> v;
    for (const auto& r : records)
      if (r.metrics[m] && std::isfinite(*r.metrics[m])) v.push_back(*r.metrics[m]);
    return v;
  };
  report::Figure over;
  over.title = fmt::format("Overshoot over {} Monte Carlo runs", records.size());
  over.columns = 2;
  for (std::size_t m = 0; m < def.metrics.size(); ++m) {
    if (def.metrics[m].name != "overshoot_percent") continue;
    const auto v = values(m);
    if (!v.empty()) over.subplots.push_back(histogram(v, "overshoot [%]", def.metrics[m].scenario));
  }
  if (!over.subplots.empty()) {
    if (over.subplots.size() == 1) over.columns = 1;
    figs.emplace_back("overshoot_histograms", over);
  }
  const std::size_t wm = def.worst_metric;
  const auto wv = values(wm);
  if (!wv.empty()) {
    report::Figure h;
    h.title = fmt::format("{} over {} runs", def.metrics[wm].key(), records.size());
    h.subplots.push_back(histogram(wv, label_of(def.metrics[wm]), ""));
    figs.emplace_back("worst_metric_histogram", h);
  }
  // Scatter of the worst-case metric against the most correlated parameter.
  std::vector<std::optional<double>> wopt;
  for (const auto& r : records) wopt.push_back(r.metrics[wm]);
  std::optional<std::size_t> best;
  double best_c = -1.0;
  for (std::size_t p = 0; p < def.parameter_names.size(); ++p) {
    std::vector<double> x;
    for (const auto& r : records) x.push_back(r.parameters[p]);
    const auto c = correlation(x, wopt);
    if (c && std::abs(*c) > best_c) {
      best_c = std::abs(*c);
      best = p;
    }
  }
  if (best) {
    std::vector<double> x, y, xu, yu;
    for (const auto& r : records) {
      if (!r.metrics[wm] || !std::isfinite(*r.metrics[wm])) continue;
      (r.stable ? x : xu).push_back(r.parameters[*best]);
      (r.stable ? y : yu).push_back(*r.metrics[wm]);
    }
    report::Figure sc;
    sc.title = fmt::format("{} against {} (correlation {:.3f})", def.metrics[wm].key(), def.parameter_names[*best], best_c);
    report::Subplot sp;
    sp.xlabel = def.parameter_names[*best];
    sp.ylabel = label_of(def.metrics[wm]);
    if (!x.empty()) sp.series.emplace_back("stable runs", x, y, report::SeriesStyle::kPoints);
    if (!xu.empty()) sp.series.emplace_back("unstable runs", xu, yu, report::SeriesStyle::kPoints);
    if (def.nominal.metrics[wm]) {
      sp.series.emplace_back("nominal", std::vector<double>{def.nominal_parameters[*best]},
                             std::vector<double>{*def.nominal.metrics[wm]}, report::SeriesStyle::kPoints);
      sp.series.back().marker = report::Marker::kDiamond;
      sp.series.back().marker_size = 2.0;
    }
    if (!sp.series.empty()) {
      sc.subplots.push_back(sp);
      figs.emplace_back("worst_metric_vs_parameter", sc);
    }
  }
  return figs;
}

std::vector<std::string> write_campaign(const std::filesystem::path& dir, const CampaignDefinition& def,
                                        const std::vector<RunRecord>& records, bool figures) {
  const Json results = campaign_results(def, records);
  const Json runs = shard_to_json(def, Shard{0, 1}, records);
  std::vector<std::string> files;
  if (figures) {
    for (const auto& [stem, fig] : campaign_figures(def, records)) {
      report::render_figure(fig, dir / "figures" / stem);
      for (const char* ext : {".svg", ".png", ".csv"}) files.push_back("figures/" + stem + ext);
    }
  }
  io::write_file_atomic(dir / "runs.json", runs.dump() + "\n");
  files.push_back("runs.json");
  io::write_file_atomic(dir / "results.json", results.dump(2) + "\n");
  files.push_back("results.json");
  return files;
}

}  // namespace quadlab::montecarlo
