// `quadlab firmware` (generate the rig's Arduino sketch from a design) and `quadlab pil` (run the
// built firmware processor-in-the-loop on a simulated ATmega328P; only when simavr was found).
#include <fmt/format.h>

#include <filesystem>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/firmware/generator.h"
#include "quadlab/firmware/inputs.h"
#include "quadlab/io/config.h"
#include "quadlab/io/output.h"
#include "quadlab/studies/rig_1dof.h"
#ifdef QUADLAB_HAVE_PIL
#include "pil_report.h"
#include "simavr_pil.h"
#endif

namespace quadlab::cli {
namespace {

// The design file: a rig study (its design is computed by the study and handed to the firmware
// module as a RigStudyDesign — the firmware does not depend on the studies) or a plain firmware
// design file. `law` and `plant` ("" = default) select the study's law and the PIL/SIL plant.
struct LoadedInputs {
  firmware::FirmwareInputs in;
  std::string law = "design file";
  std::string plant;
};

LoadedInputs load_inputs(const std::string& path, const std::string& law, const std::string& plant) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
  LoadedInputs r;
  if (!root.has("study")) {
    if (!law.empty() || !plant.empty()) {
      throw InputError(path + ": --law and --plant apply to a rig study file only; a design file "
                              "has its own gains and linear plant");
    }
    r.in = firmware::load_inputs(path);
    r.plant = r.in.plant->description();
    return r;
  }
  const std::string kind = root.string("study");
  if (kind != "rig-1dof") {
    root.at("study").fail(fmt::format("the firmware is for the rig-1dof study, not '{}'", kind));
  }
  const firmware::RigStudyLaw law_kind =
      law.empty() || law == "pole_placement" ? firmware::RigStudyLaw::kPolePlacement
      : law == "pole_placement_physical"     ? firmware::RigStudyLaw::kPolePlacementPhysical
                                             : firmware::RigStudyLaw::kLqi;
  const firmware::RigStudyPlant plant_kind = plant == "linear"
                                                 ? firmware::RigStudyPlant::kLinearAsPublished
                                                 : firmware::RigStudyPlant::kNonlinear;
  const studies::Rig1DofStudy study = studies::load_rig_1dof(root);
  const studies::StudyOutput out = studies::run_rig_1dof_study(study);
  firmware::RigStudyDesign d;
  r.law = law.empty() ? "pole_placement" : law;
  d.origin = fmt::format("{} (rig-1dof study, law {})", path, r.law);
  d.sample_time_s = study.controller_sample_time_s;
  d.base_signal_us = study.base_signal_us;
  d.min_signal_us = study.min_signal_us;
  d.max_signal_us = study.max_signal_us;
  d.rig.arm_length_m = study.arm_length_m;
  d.plant_options = study.plant;  // with the study's effect switches, as its simulations use them
  d.plant_options.affine_thrust = study.effects.affine_thrust;
  d.plant_options.motor_lag = study.effects.motor_lag;
  d.plant_options.friction = study.effects.friction;
  firmware::take_from_rig_results(out.results, law_kind, d);
  r.in = firmware::inputs_from_rig_study(d, plant_kind);
  r.plant = r.in.plant->description();
  return r;
}

void add_study_options(CLI::App* cmd, std::string& law, std::string* plant) {
  cmd->add_option("--law", law,
                  "For a rig study: the law to run (pole_placement = the study's design, default; "
                  "pole_placement_physical; lqi)")
      ->check(CLI::IsMember({"pole_placement", "pole_placement_physical", "lqi"}));
  if (!plant) return;  // generating a sketch needs no plant
  cmd->add_option("--plant", *plant,
                  "For a rig study: the plant of the SIL/PIL loop (nonlinear = the study's rig "
                  "model, default; linear = eq. 3.8 as published)")
      ->check(CLI::IsMember({"nonlinear", "linear"}));
}

Json timing_json(const firmware::FirmwareDesign& d) {
  const auto plan = firmware::plan_timing(d);
  return Json{{"sample_time_s", d.sample_time_s},
              {"sample_ticks", plan.sample_ticks},
              {"esc_frame_s", plan.frame_period_s()},
              {"pulse_offset_s", plan.pulse_offset_s()},
              {"arm_time_s", d.arm_time_s}};
}

#ifdef QUADLAB_HAVE_PIL
// One row per logged step; step_cycles is the D8 time of the step that printed the row.
std::string response_table(const firmware::LoopResponse& pil, const firmware::LoopResponse& sil,
                           const std::vector<std::uint64_t>& step_cycles) {
  std::string s = "time_s\treference_deg\tpwm4_us\tpwm2_us\trate_deg_s\tangle_est_deg\tangle_deg\tsil_angle_deg\tstep_cycles\n";
  for (std::size_t i = 0; i < pil.size(); ++i) {
    s += fmt::format("{:.4f}\t{:.4f}\t{:.3f}\t{:.3f}\t{:.4f}\t{:.4f}\t{:.6f}\t{}\t{}\n", pil.time_s[i],
                     pil.reference_deg[i], pil.pwm4_us[i], pil.pwm2_us[i], pil.rate_deg_s[i],
                     pil.angle_est_deg[i], pil.angle_deg[i],
                     i < sil.size() ? fmt::format("{:.6f}", sil.angle_deg[i]) : std::string("nan"),
                     i < step_cycles.size() ? std::to_string(step_cycles[i]) : std::string("nan"));
  }
  return s;
}
#endif

void register_firmware(CLI::App& app, GlobalOptions&) {
  static std::string design_file, out_dir, fw_law, fw_plant;
  auto* fw = app.add_subcommand(
      "firmware", "Generate the rig's Arduino sketch (ATmega328P) from a design: .ino, ESC timer, "
                  "embedded law and a generated gains header");
  fw->add_option("design", design_file, "Firmware design file (YAML: design, plant)")->required();
  fw->add_option("--out", out_dir, "Sketch directory to write")->required();
  add_study_options(fw, fw_law, nullptr);
  set_action(fw, [] {
    const auto loaded = load_inputs(design_file, fw_law, fw_plant);
    const auto& in = loaded.in;
    const auto files = firmware::generate_sketch(in.design);
    firmware::write_sketch(files, out_dir);
    Json names = Json::array();
    for (const auto& f : files) names.push_back(f.path);
    const auto p = firmware::controller_params(in.design);
    return Json{{"out", out_dir},
                {"law", loaded.law},
                {"files", names},
                {"timing", timing_json(in.design)},
                {"gains", {{"k_angle_us_per_deg", {p.k_angle_us_per_deg[0], p.k_angle_us_per_deg[1]}},
                           {"k_rate_us_per_deg_s", {p.k_rate_us_per_deg_s[0], p.k_rate_us_per_deg_s[1]}},
                           {"k_ref_us_per_deg", {p.k_ref_us_per_deg[0], p.k_ref_us_per_deg[1]}},
                           {"k_int_us_per_deg_s", {p.k_int_us_per_deg_s[0], p.k_int_us_per_deg_s[1]}},
                           {"base_us", {p.base_us[0], p.base_us[1]}},
                           {"saturation_us", {p.min_us, p.max_us}}}}};
  });

#ifdef QUADLAB_HAVE_PIL
  static std::string elf, pil_design, pil_out, pil_law, pil_plant;
  static double duration_s = 0.0;
  auto* pil = app.add_subcommand(
      "pil", "Run the firmware ELF processor-in-the-loop on a simulated ATmega328P (simavr) "
             "against the rig plant; compare with the host software-in-the-loop run");
  pil->add_option("design", pil_design, "The design file the firmware was generated from")->required();
  pil->add_option("--elf", elf, "Firmware ELF (make firmware)")->required();
  pil->add_option("--duration", duration_s,
                  "Simulated seconds after arming (default: to the end of the schedule)");
  pil->add_option("--out", pil_out, "Directory for pil.json, pil_serial.log, pil_response.tsv "
                                    "(default: beside the ELF)");
  add_study_options(pil, pil_law, &pil_plant);
  set_action(pil, [] {
    const auto loaded = load_inputs(pil_design, pil_law, pil_plant);
    const auto& in = loaded.in;
    pil::PilOptions o;
    o.duration_s = duration_s > 0.0 ? duration_s : in.design.schedule.back().end_s;
    const auto run = pil::run_pil(elf, in.design, *in.plant, o);
    const auto rep = pil::evaluate(run, in.design, *in.plant);
    Json stepinfo = nullptr;
    if (rep.stepinfo) {
      const auto& m = *rep.stepinfo;
      stepinfo = Json{{"step_time_s", rep.stepinfo_time_s}, {"final_value_deg", m.final_value},
                      {"rise_time_s", m.rise_time_s}, {"overshoot_percent", m.overshoot_percent},
                      {"settling_time_s", m.settling_time_s}, {"peak_deg", m.peak},
                      {"peak_time_s", m.peak_time_s}};
    }
    const std::filesystem::path dir =
        pil_out.empty() ? std::filesystem::path(elf).parent_path() : std::filesystem::path(pil_out);
    std::filesystem::create_directories(dir.empty() ? "." : dir);
    const auto log_path = (dir / "pil_serial.log").string();
    const auto resp_path = (dir / "pil_response.tsv").string();
    io::write_file_atomic(log_path, run.serial_log);
    io::write_file_atomic(resp_path, response_table(run.response, rep.sil, run.step_cycles));
    Json j{{"cycles_per_step_mean", rep.cycles_per_step_mean},
           {"cycles_per_step_max", rep.cycles_per_step_max},
           {"busy_cycles_max", rep.busy_cycles_max},
           {"loop_period_s", rep.loop_period_s},
           {"loop_jitter_s", rep.loop_jitter_s},
           {"loop_period_std_s", rep.loop_period_std_s},
           {"flash_bytes", rep.flash_bytes},
           {"ram_bytes", rep.ram_bytes},
           {"rms_vs_sil_deg", rep.rms_vs_sil_deg},
           {"max_abs_vs_sil_deg", rep.max_abs_vs_sil_deg},
           {"rms_sil_vs_double_deg", rep.rms_sil_vs_double_deg},
           {"pwm_max_abs_vs_sil_us", rep.pwm_max_abs_vs_sil_us},
           {"sensor_delay_s", run.sensor_delay_s},
           {"steps", rep.steps},
           {"simulated_s", static_cast<double>(run.cycles_run) / firmware::TimingPlan::kCpuHz},
           {"wall_time_s", run.wall_time_s},
           {"stepinfo", stepinfo},
           {"law", loaded.law},
           {"plant", loaded.plant},
           {"timing", timing_json(in.design)},
           {"serial_log", log_path},
           {"response", resp_path}};
    io::write_file_atomic(dir / "pil.json", j.dump(2) + "\n");
    return j;
  });
#endif
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(80, register_firmware);

}  // namespace quadlab::cli
