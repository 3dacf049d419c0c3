// The rig-1dof study against every thesis number (SPEC.md, thesis 000 table) and the physical
// results. The bundled study runs with short scenarios (the 60 s schedule dropped) to stay fast.
//
// Tolerances: SPEC.md prints recomputed values to 6–7 significant digits (Octave and scipy agree
// to ~1e-8); we compare to within one unit of the last printed digit. The thesis itself
// truncates (e.g. 0.2461 for 0.246086), so its printed values are checked with |Δ| < 1e-4 where
// the SPEC column is marked ✔.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "quadlab/core/error.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::studies {
namespace {

using io::Json;

const Json& results() {
  static const Json r = [] {
    const auto root = io::ConfigNode::load_file(std::string(QUADLAB_SOURCE_DIR) +
                                                "/examples/rig-1dof/study.yaml");
    Rig1DofStudy s = load_rig_1dof(root);
    std::vector<RigScenario> short_scenarios;
    for (auto sc : s.scenarios) {
      if (sc.reference_kind == "schedule") continue;
      sc.duration_s = std::min(sc.duration_s, 3.0);
      short_scenarios.push_back(sc);
    }
    s.scenarios = short_scenarios;
    s.comparison_duration_s = 3.0;
    return run_rig_1dof_study(s).results;
  }();
  return r;
}

double num(const Json& j) { return j.get<double>(); }

TEST(RigStudy, IdentificationThesisSlopesInterceptsR2) {
  const auto& m = results()["identification"]["motors"];
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0]["name"], "motor4");
  EXPECT_NEAR(num(m[0]["slope_mN_per_us"]), 4.026559, 1e-6);
  EXPECT_NEAR(num(m[0]["intercept_mN"]), -4791.070, 1e-3);
  EXPECT_NEAR(num(m[0]["r2"]), 0.998395, 1e-6);
  EXPECT_NEAR(num(m[1]["slope_mN_per_us"]), 4.673127, 1e-6);
  EXPECT_NEAR(num(m[1]["intercept_mN"]), -5511.436, 1e-3);
  EXPECT_NEAR(num(m[1]["r2"]), 0.999039, 1e-6);
  // SI at the edge: N/µs
  EXPECT_NEAR(num(m[0]["slope"]), 4.026559e-3, 1e-9);
  EXPECT_NEAR(std::round(num(m[0]["slope_mN_per_us"]) * 1e4) / 1e4, 4.0266, 1e-12);  // thesis k′
}

TEST(RigStudy, InertiaAndModelVariants) {
  const auto& r = results();
  EXPECT_NEAR(num(r["inertia"]["Jx"]), 0.01368508, 1e-8);
  const auto& pub = r["model"]["as_published"];
  EXPECT_NEAR(num(pub["B"][1][0]), 61.78827, 1e-5);
  EXPECT_NEAR(num(pub["B"][1][1]), -71.70997, 1e-5);
  EXPECT_EQ(pub["controllability_rank"], 2);
  EXPECT_EQ(pub["rank_B"], 1);
  const auto& phys = r["model"]["physical"];
  EXPECT_NEAR(num(phys["B"][1][0]), 0.06178827, 1e-8);
  EXPECT_NEAR(num(r["model"]["gain_ratio_as_published_over_physical_deg"]), 17.4533, 1e-4);
  // open-loop poles at the origin
  EXPECT_EQ(num(pub["poles"][0][0]), 0.0);
  EXPECT_NEAR(num(r["model"]["imbalance_torque_at_base_N_m"]), -0.025236, 1e-6);
}

TEST(RigStudy, DesignPolesGainClosedLoopStepinfo) {
  const auto& d = results()["design"];
  EXPECT_NEAR(num(d["zeta"]), 0.8260851, 1e-7);
  EXPECT_NEAR(num(d["wn"]), 16.140388, 1e-6);
  EXPECT_NEAR(num(d["poles"][0][0]), -13.333333, 1e-6);
  EXPECT_NEAR(std::abs(num(d["poles"][0][1])), 9.095842, 1e-6);
  const double K[2][2] = {{1.796473, 0.183891}, {-2.084943, -0.213420}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(num(d["K"][i][j]), K[i][j], 1e-6) << i << j;
  const auto& A = d["closed_loop"]["A"];
  EXPECT_NEAR(num(A[1][0]), -260.51213, 1e-5);
  EXPECT_NEAR(num(A[1][1]), -26.66667, 1e-5);
  EXPECT_NEAR(num(d["closed_loop"]["B"][1][0]), 260.51213, 1e-5);
  const auto& si = d["stepinfo"];
  EXPECT_NEAR(num(si["rise_time_s"]), 0.159160, 1e-6);
  EXPECT_NEAR(num(si["settling_time_s"]), 0.246086, 1e-6);
  EXPECT_NEAR(num(si["overshoot_percent"]), 1.0000, 1e-4);
  EXPECT_NEAR(num(si["peak"]), 1.010000, 1e-6);
  // The exact peak time is π/ω_d = 0.3453878 s; SPEC.md's 0.345390 is MATLAB's stepinfo on its
  // simulation grid (thesis: 0.3454), hence 5e-6 against it and 1e-9 against the analytic value.
  EXPECT_NEAR(num(si["peak_time_s"]), M_PI / 9.095842358945605, 1e-9);
  EXPECT_NEAR(num(si["peak_time_s"]), 0.345390, 5e-6);
  EXPECT_NEAR(num(si["delay_time_s"]), 0.094525, 1e-6);
}

const Json& disc(const std::string& method, double Ts) {
  for (const auto& d : results()["discretization"]) {
    if (d["method"] == method && std::abs(num(d["Ts"]) - Ts) < 1e-12) return d;
  }
  static const Json none;
  ADD_FAILURE() << "no discretization " << method << " " << Ts;
  return none;
}

TEST(RigStudy, DiscretizationTableAndThesisErrorMetric) {
  const auto& t = disc("tustin", 0.01);
  const double Ad[2][2] = {{0.988572, 0.008773}, {-2.285503, 0.754623}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(num(t["A"][i][j]), Ad[i][j], 1e-6);
  EXPECT_NEAR(num(t["B"][0][0]), 0.011428, 1e-6);
  EXPECT_NEAR(num(t["B"][1][0]), 2.285503, 1e-6);
  EXPECT_NEAR(num(t["C"][0][0]), 0.994286, 1e-6);
  EXPECT_NEAR(num(t["C"][0][1]), 0.004387, 1e-6);
  EXPECT_NEAR(num(t["D"][0][0]), 0.0057138, 1e-7);
  EXPECT_NEAR(num(t["mae"]), 0.0632930, 1e-7);
  EXPECT_NEAR(num(t["percent_error"]), 0.267458, 1e-6);
  EXPECT_NEAR(num(disc("tustin", 0.005)["mae"]), 0.0317587, 1e-7);
  EXPECT_NEAR(num(disc("tustin", 0.005)["percent_error"]), 0.134045, 1e-6);
  EXPECT_NEAR(num(disc("tustin", 0.1)["mae"]), 0.621918, 1e-6);
  EXPECT_NEAR(num(disc("tustin", 0.1)["percent_error"]), 2.683549, 1e-6);
  EXPECT_NEAR(num(disc("tustin", 0.005)["A"][1][0]), -1.219289, 1e-6);
  EXPECT_NEAR(num(disc("tustin", 0.1)["A"][0][0]), 0.563575, 1e-6);
  EXPECT_NEAR(num(disc("tustin", 0.1)["A"][1][1]), -0.329897, 1e-6);
  // ZOH is exact on the sample instants: only rounding remains
  EXPECT_LT(num(disc("zoh", 0.01)["mae"]), 1e-10);
}

TEST(RigStudy, EmbeddedLawsGeneratedAndPrinted) {
  const auto& laws = results()["embedded_laws"];
  ASSERT_GE(laws.size(), 2u);
  EXPECT_EQ(laws[0]["name"], "generated");
  EXPECT_NEAR(num(laws[0]["dc_gain"]), 1.0, 1e-12);
  EXPECT_NE(laws[0]["firmware"][0].get<std::string>().find("-1.796473 * Total_angle[1]"),
            std::string::npos);
  const auto& printed = laws[1];
  EXPECT_EQ(printed["name"], "appendix_b_printed");
  EXPECT_NEAR(num(printed["dc_gain"]), 1.547, 5e-4);
  EXPECT_NEAR(num(printed["steady_angle_for_25deg"]), 38.67, 5e-3);
  // the typos against the design they were meant to be (SPEC.md: 0.12805 and −0.75058)
  EXPECT_NEAR(num(printed["intended"]["K"][1][1]), -0.12805, 1e-5);
  EXPECT_NEAR(num(printed["intended"]["k_r"][1]), -0.75058, 1e-5);
  EXPECT_NEAR(num(printed["intended"]["dc_gain"]), 1.0, 1e-12);
}

TEST(RigStudy, ExplainingTheExperiment) {
  const auto& e = results()["explaining_experiment"];
  const auto& lin = e["thesis_gain_on_physical_plant_linear"]["stepinfo"];
  // SPEC.md: about 55 % overshoot with the peak at 0.83 s (exactly: 53.06 %, 0.8295 s)
  EXPECT_NEAR(num(lin["overshoot_percent"]), 53.06, 0.05);
  EXPECT_NEAR(num(lin["peak_time_s"]), 0.8295, 5e-4);
  const auto& rig = e["thesis_gain_on_simulated_rig"];
  // the intercept imbalance: a steady offset of several degrees (linear prediction −7.08°)
  EXPECT_NEAR(num(rig["offset_predicted_linear_deg"]), -7.08, 0.01);
  EXPECT_LT(num(rig["offset_at_zero_reference_deg"]), -4.0);
  EXPECT_GT(num(rig["offset_at_zero_reference_deg"]), -10.0);
  EXPECT_GT(num(rig["stepinfo"]["overshoot_percent"]), 40.0);
}

TEST(RigStudy, ComparisonTableAndIntegralActionRemovesOffset) {
  const auto& c = results()["comparison"];
  std::map<std::string, Json> rows;
  for (const auto& r : c) rows[r["name"]] = r;
  for (const char* n : {"pole_placement_thesis", "pole_placement_physical", "lqr", "lqi",
                        "integral_pole_placement", "pid_firmware"}) {
    ASSERT_TRUE(rows.count(n)) << n;
    EXPECT_TRUE(rows[n]["peak_command"].is_number());
  }
  EXPECT_LT(std::abs(num(rows["lqi"]["offset_at_zero_reference_deg"])), 0.5);
  EXPECT_GT(std::abs(num(rows["pole_placement_thesis"]["offset_at_zero_reference_deg"])), 4.0);
  // The physical pole placement meets the specs on the linear loop; the thesis gain does not.
  EXPECT_TRUE(rows["pole_placement_physical"]["meets_specs_linear"].get<bool>());
  EXPECT_FALSE(rows["pole_placement_thesis"]["meets_specs_linear"].get<bool>());
  EXPECT_TRUE(rows["integral_pole_placement"]["meets_specs_linear"].get<bool>());
}

TEST(RigStudy, ValidationAgainstTheSyntheticLog) {
  const auto& v = results()["validation"];
  EXPECT_TRUE(v["synthetic"].get<bool>());
  EXPECT_NE(v["label"].get<std::string>().find("SYNTHETIC"), std::string::npos);
  EXPECT_EQ(v["rows"], 6001);
  // The log was made by the rig model with +10 % inertia, more friction and noise: the rig model
  // fits it far better than the thesis's linear model (which ignores the offset and the lag).
  EXPECT_GT(num(v["fit_percent_rig_model"]), 70.0);
  EXPECT_LT(num(v["fit_percent"]), num(v["fit_percent_rig_model"]));
  ASSERT_EQ(v["stepinfo_measured"].size(), 7u);  // the 7 reference changes of the schedule
  EXPECT_NEAR(num(v["stepinfo_measured"][0]["step_time_s"]), 7.01, 1e-9);
}

TEST(RigStudy, SimulationsPresent) {
  const auto& s = results()["simulations"];
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0]["name"], "step_25deg");
  EXPECT_TRUE(s[0]["stepinfo"].is_object());
  EXPECT_TRUE(s[0]["final_value"].is_number());
  EXPECT_LE(num(s[0]["peak_command"]), 1e4);
}

}  // namespace
}  // namespace quadlab::studies
