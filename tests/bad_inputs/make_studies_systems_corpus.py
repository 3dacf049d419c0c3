#!/usr/bin/env python3
"""Writes tests/bad_inputs/studies/ (study YAML files) and tests/bad_inputs/systems/ (JSON systems
for `quadlab lti` and `quadlab design`): one small file per failure class, and expected.json in
each folder, read by tests/cli/bad_input_corpus_test.cc, which runs the real CLI on every file.

Each case gives the command ("args", with {file} for the file and {out} for a fresh output
directory), the expected exit code (2: the input is wrong; 1: well-formed but the computation
cannot be trusted) and a fragment of the message on standard error (or a list of fragments, all of which must occur:
data file paths in messages are resolved against the study's directory, which differs between
machines). Study cases are run both with
`quadlab check` (validation only) and `quadlab run` (which must also leave {out} uncreated), unless
"run_only" (the problem shows only when the design runs).

The study files are edits of examples/rig-1dof/study.yaml and examples/hover-6dof/study.yaml
(shortened so that a run that gets past validation stays fast). Run from anywhere:
    python3 tests/bad_inputs/make_studies_systems_corpus.py
"""
import json
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
STUDIES = os.path.join(HERE, "studies")
SYSTEMS = os.path.join(HERE, "systems")


def read(rel):
    """The committed version of a file (the shared tree may hold other engineers' uncommitted
    edits of the examples, with keys the committed loaders do not know yet)."""
    try:
        return subprocess.run(["git", "-C", ROOT, "show", "HEAD:" + rel], check=True,
                              capture_output=True).stdout.decode("utf-8")
    except (OSError, subprocess.CalledProcessError):
        with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
            return f.read()


def sub(text, old, new):
    assert text.count(old) == 1, f"'{old}' must occur exactly once"
    return text.replace(old, new)


# ---- the two base studies --------------------------------------------------------------------
RIG = read("examples/rig-1dof/study.yaml")
RIG = sub(RIG, "data: thrust_motor4.csv", "data: ../../../examples/rig-1dof/thrust_motor4.csv")
RIG = sub(RIG, "data: thrust_motor2.csv", "data: ../../../examples/rig-1dof/thrust_motor2.csv")
RIG = sub(RIG, "      duration_s: 60", "      duration_s: 2")
RIG = sub(RIG, "      duration_s: 12", "      duration_s: 2")
RIG = sub(RIG, "  duration_s: 5             # simulated after the step", "  duration_s: 1")
# no validation log (the cases that test it name their own)
RIG = RIG[: RIG.index("validation:")]
HOVER = read("examples/hover-6dof/study.yaml")

studies = {}


def study(name, base, edits, message, exit_code=2, run_only=False):
    text = base
    for old, new in edits:
        text = sub(text, old, new)
    studies[name] = (text, {"exit_code": exit_code, "message": message, "run_only": run_only})


def raw_study(name, data, message, exit_code=2):
    studies[name] = (data, {"exit_code": exit_code, "message": message, "run_only": False})


# rig-1dof: schema (types, units, ranges, required and unknown keys)
study("rig_unknown_key.yaml", RIG, [("  settling_time_s: 0.3", "  setling_time_s: 0.3")],
      "rig_unknown_key.yaml:30:3: unknown key 'design.setling_time_s'; did you mean 'settling_time_s'?")
study("rig_negative_settling_time.yaml", RIG, [("settling_time_s: 0.3", "settling_time_s: -0.3")],
      "rig_negative_settling_time.yaml:30:20: design.settling_time_s must be a positive number of seconds")
study("rig_wrong_unit_dimension.yaml", RIG, [("settling_time_s: 0.3", "settling_time_s: 300 mN")],
      "rig_wrong_unit_dimension.yaml:30:20: design.settling_time_s must be a time (like s), but 'mN' is a force")
study("rig_unknown_unit.yaml", RIG, [("settling_time_s: 0.3", "settling_time_s: 300 fortnights")],
      "rig_unknown_unit.yaml:30:20: design.settling_time_s 'fortnights' is not a known unit")
study("rig_nan_value.yaml", RIG, [("settling_time_s: 0.3", "settling_time_s: .nan")],
      "rig_nan_value.yaml:30:20: design.settling_time_s must be a number of seconds, got '.nan'")
study("rig_text_for_number.yaml", RIG, [("base_signal_us: 1300", "base_signal_us: thirteen hundred")],
      "rig_text_for_number.yaml:25:19: actuation.base_signal_us must be a number of microseconds, got 'thirteen hundred'")
study("rig_missing_section.yaml", RIG, [("design:\n  settling_time_s: 0.3\n  overshoot_percent: 1\n", "")],
      "rig_missing_section.yaml:3:1: design is required")
study("rig_overshoot_above_100.yaml", RIG, [("  overshoot_percent: 1\n", "  overshoot_percent: 150\n")],
      "rig_overshoot_above_100.yaml:31:22: design.overshoot_percent must be below 100 %")
study("rig_signal_limits_out_of_order.yaml", RIG, [("min_signal_us: 1200", "min_signal_us: 1350")],
      "rig_signal_limits_out_of_order.yaml:25:3: actuation must satisfy min_signal_us < base_signal_us < max_signal_us, got 1350 < 1300 < 1400")
study("rig_zero_sample_time.yaml", RIG, [("sample_time_s: 0.01       # the firmware's 10 ms loop",
                                          "sample_time_s: 0")],
      "rig_zero_sample_time.yaml:40:18: controller.sample_time_s must be a positive number of seconds")
study("rig_sample_time_not_multiple.yaml", RIG, [("plant_step_s: 0.001 ", "plant_step_s: 0.003 ")],
      "rig_sample_time_not_multiple.yaml:52:17: simulation.plant_step_s must divide controller.sample_time_s = 0.01 s")
study("rig_discretization_negative_ts.yaml", RIG, [("sample_times_s: [0.005, 0.01, 0.1]",
                                                    "sample_times_s: [0.005, -0.01, 0.1]")],
      "rig_discretization_negative_ts.yaml:34:27: discretization.sample_times_s[1] must be a positive number of seconds, got -0.01")
study("rig_unknown_method.yaml", RIG, [("methods: [tustin, zoh]", "methods: [tustin, zho]")],
      "rig_unknown_method.yaml:35:21: discretization.methods[1] must be one of tustin, zoh, foh, got 'zho'; did you mean 'zoh'?")
study("rig_inertia_and_masses.yaml", RIG, [("  arm_length_m: 0.21 ", "  inertia_kg_m2: 0.0137\n  arm_length_m: 0.21 ")],
      "rig_inertia_and_masses.yaml:9:17: rig.body_mass_kg cannot be given together with rig.inertia_kg_m2")
study("rig_lqr_Q_wrong_shape.yaml", RIG, [("Q: [0.25, 0.0004]       #", "Q: [0.25, 0.0004, 1]    #")],
      "rig_lqr_Q_wrong_shape.yaml:93:8: comparison.lqr.Q must have 2 entries, got 3")
study("rig_scenario_unknown_reference.yaml", RIG, [("reference: {type: impulse,", "reference: {type: ramp,")],
      "rig_scenario_unknown_reference.yaml:76:25: simulation.scenarios[1].reference.type must be one of step, impulse, schedule, got 'ramp'")
study("rig_missing_data_file.yaml", RIG, [("data: ../../../examples/rig-1dof/thrust_motor4.csv",
                                           "data: no_such_thrust_data.csv")],
      ["rig_missing_data_file.yaml:14:11: motors.motor4.data: ",
       "no_such_thrust_data.csv: cannot open file for reading: No such file or directory"])
study("rig_data_file_garbage.yaml", RIG, [("data: ../../../examples/rig-1dof/thrust_motor4.csv",
                                           "data: ../tables/non_numeric_cell.csv")],
      ["rig_data_file_garbage.yaml:14:11: motors.motor4.data: ",
       "tables/non_numeric_cell.csv:3: column 'x' (field 3): 'abc' is not a number"])
study("rig_duplicate_key.yaml", RIG, [("  overshoot_percent: 1\n", "  overshoot_percent: 1\n  settling_time_s: 0.5\n")],
      "rig_duplicate_key.yaml:32:3: duplicate key 'settling_time_s' (first at line 30)")
study("rig_bad_yaml_syntax.yaml", RIG, [("methods: [tustin, zoh]", "methods: [tustin, zoh")],
      "rig_bad_yaml_syntax.yaml:36:11: invalid YAML: end of sequence flow not found")
study("rig_unknown_study_name.yaml", RIG, [("study: rig-1dof", "study: rig-1dog")],
      "rig_unknown_study_name.yaml:3:8: study must be one of rig-1dof, hover-6dof, got 'rig-1dog'; did you mean 'rig-1dof'?")
# weights: checked by the loader at their position, before anything runs
study("rig_lqr_Q_asymmetric.yaml", RIG, [("Q: [0.25, 0.0004]       #", "Q: [[0.25, 1], [0, 0.0004]] #")],
      "rig_lqr_Q_asymmetric.yaml:93:8: comparison.lqr.Q must be symmetric, but Q[0][1] = 1 and Q[1][0] = 0; "
      "expected a symmetric 2×2 positive semi-definite matrix or a list of 2 diagonal entries")
study("rig_lqr_R_indefinite.yaml", RIG, [("R: [0.0001, 0.0001]     #", "R: [0.0001, -0.0001]    #")],
      "rig_lqr_R_indefinite.yaml:94:17: comparison.lqr.R[1] must be positive (R must be positive definite: "
      "its diagonal entries are the weights), got -0.0001")
study("rig_lqr_Q_indefinite_matrix.yaml", RIG, [("Q: [0.25, 0.0004]       #", "Q: [[0.25, 1], [1, 0.0004]] #")],
      "rig_lqr_Q_indefinite_matrix.yaml:93:8: comparison.lqr.Q must be positive semi-definite, but its smallest "
      "eigenvalue is -0.882557; expected a symmetric 2×2 matrix with zero or positive eigenvalues")
study("rig_lqr_Q_negative_diagonal.yaml", RIG, [("Q: [0.25, 0.0004]       #", "Q: [-0.25, 0.0004]      #")],
      "rig_lqr_Q_negative_diagonal.yaml:93:9: comparison.lqr.Q[0] must be zero or positive (Q must be positive "
      "semi-definite: its diagonal entries are the weights), got -0.25")
study("rig_lqi_R_singular.yaml", RIG, [("    R: [0.0001, 0.0001]\n", "    R: [[0.0001, 0.0001], [0.0001, 0.0001]]\n")],
      "rig_lqi_R_singular.yaml:97:8: comparison.lqi.R must be positive definite, but its smallest eigenvalue is 0; "
      "expected a symmetric 2×2 matrix with positive eigenvalues")
study("rig_lqi_Q_wrong_size_matrix.yaml", RIG, [("Q: [0.04, 0.0004, 0.25] #", "Q: [[0.04, 0], [0, 0.0004]] #")],
      "rig_lqi_Q_wrong_size_matrix.yaml:96:8: comparison.lqi.Q must have 3 rows, got 2")
# the validation log through the run's reader, also by `quadlab check`
study("rig_log_time_backwards.yaml", RIG + "validation:\n  log: ../tables/time_backwards.tsv\n  format: firmware\n",
      [], ["rig_log_time_backwards.yaml:112:8: validation.log: ",
           "tables/time_backwards.tsv:4: time (column 1) goes backwards: 0.02 after 0.03 at line 3"])
study("rig_log_missing_column.yaml", RIG + "validation:\n  log: ../../../examples/rig-1dof/synthetic_log.tsv\n"
      "  format: firmware\n  columns: {angle: 9}\n",
      [], ["rig_log_missing_column.yaml:112:8: validation.log: ",
           "synthetic_log.tsv: no column 9 (the file has no header; columns are numbered 1 to 6)"])
study("rig_missing_log_file.yaml", RIG + "validation:\n  log: no_such_log.tsv\n  format: firmware\n",
      [], ["rig_missing_log_file.yaml:112:8: validation.log: ",
           "no_such_log.tsv: cannot open file for reading: No such file or directory"])
raw_study("no_study_key.yaml", "title: a file without its study key\nrig: {arm_length_m: 0.21}\n",
          "the study file needs a top-level 'study:' key (one of rig-1dof, hover-6dof)")
raw_study("empty_study.yaml", "", "the study file needs a top-level 'study:' key")
raw_study("study_is_a_list.yaml", "- study: rig-1dof\n- study: hover-6dof\n",
          "the study file needs a top-level 'study:' key")
raw_study("binary_garbage.yaml", bytes(range(0, 256)).decode("latin-1"), "binary_garbage.yaml:1:1: the study file needs a top-level 'study:' key")

# hover-6dof
study("hover_negative_mass.yaml", HOVER, [("mass_kg: 1.03", "mass_kg: -1.03")],
      "hover_negative_mass.yaml:8:12: vehicle.mass_kg must be a positive number of kilograms, got -1.03")
study("hover_unknown_channel.yaml", HOVER, [("channels: [phi, theta, psi, x, y, z]", "channels: [phi, tehta, psi, x, y, z]")],
      "hover_unknown_channel.yaml:65:19: scenarios.channels[1] unknown channel 'tehta' (expected one of phi, theta, psi, x, y, z); did you mean 'theta'?")
study("hover_rotor_cannot_hover.yaml", HOVER, [("max_speed_rad_s: 750 ", "max_speed_rad_s: 400 ")],
      "hover_rotor_cannot_hover.yaml:23:20: rotors.max_speed_rad_s (400 rad/s) must be above the hover rotor speed")
study("hover_step_too_slow.yaml", HOVER, [("dt_s: 0.001 ", "dt_s: 0.1   ")],
      "hover_step_too_slow.yaml:62:9: simulation.dt_s must be at most 0.01 s")
study("hover_bryson_wrong_length.yaml", HOVER, [("max_inputs: [2, 10, 1]", "max_inputs: [2, 10]")],
      "hover_bryson_wrong_length.yaml:41:17: loops.attitude.max_inputs must have 3 entries, got 2")
study("hover_bryson_zero_maximum.yaml", HOVER, [("max_states: [1000, 2.7777777777777777, 0.1]",
                                                 "max_states: [1000, 0, 0.1]")],
      "hover_bryson_zero_maximum.yaml:43:24: loops.altitude.max_states[1] must be a positive number, got 0")
study("hover_unknown_frame.yaml", HOVER, [("frame: z-down ", "frame: z-up   ")], "hover_unknown_frame.yaml:14:10: vehicle.frame must be one of z-down, got 'z-up'")

# ---- JSON systems ----------------------------------------------------------------------------
systems = {}


def system(name, content, args, message, exit_code=2):
    if not isinstance(content, str):
        content = json.dumps(content, indent=1) + "\n"
    systems[name] = (content, {"args": args, "exit_code": exit_code, "message": message})


DI = {"A": [[0, 1], [0, 0]], "B": [[0], [1]], "C": [[1, 0]], "D": [[0]]}
LQR = dict(DI, Q=[[1, 0], [0, 1]], R=[[1]])
POLES = "lti poles --in {file}"
system("A_not_square.json", {"A": [[0, 1, 0], [0, 0, 1]], "B": [[0], [1]]}, POLES, "A_not_square.json: A must be square but is 2x3")
system("B_wrong_rows.json", {"A": [[0, 1], [0, 0]], "B": [[0], [1], [2]]}, POLES, "B_wrong_rows.json: B has 3 rows but A has 2")
system("C_wrong_columns.json", dict(DI, C=[[1, 0, 0]]), POLES, "C_wrong_columns.json: C has 3 columns but A has 2 rows")
system("D_wrong_shape.json", dict(DI, D=[[0, 0]]), POLES, "D_wrong_shape.json: D has 2 columns but B has 1")
system("ragged_rows.json", {"A": [[0, 1], [0]], "B": [[0], [1]]}, POLES,
       "ragged_rows.json: A has rows of different lengths: row 0 has 2 entries, row 1 has 1")
system("empty_A.json", {"A": [], "B": []}, POLES, "empty_A.json: B is empty")
system("missing_A.json", {"B": [[0], [1]]}, POLES, "missing_A.json: missing field 'A'")
system("not_an_object.json", "[1, 2, 3]\n", POLES, "not_an_object.json: expected a JSON object but found array")
system("string_in_matrix.json", {"A": [[0, "one"], [0, 0]], "B": [[0], [1]]}, POLES,
       "string_in_matrix.json: A[0][1] must be a number but is \"one\"")
system("nan_literal.json", '{"A": [[0, NaN], [0, 0]], "B": [[0], [1]]}\n', POLES, "nan_literal.json:1:")
system("nan_string.json", {"A": [[0, "NaN"], [0, 0]], "B": [[0], [1]]}, POLES,
       "nan_string.json: A[0][1] must be a number but is \"NaN\"")
system("overflow_to_inf.json", '{"A": [[0, 1e999], [0, 0]], "B": [[0], [1]]}\n', POLES,
       "overflow_to_inf.json: invalid JSON: number overflow parsing '1e999' (numbers must be finite)")
system("syntax_trailing_comma.json", '{\n  "A": [[0, 1], [0, 0]],\n  "B": [[0], [1]],\n}\n', POLES,
       "syntax_trailing_comma.json:4:")
system("truncated.json", '{\n  "A": [[0, 1], [0, 0]],\n  "B": [[0], [1\n', POLES, "truncated.json:")
system("sample_time_negative.json", dict(DI, Ts=-0.01), POLES, "sample_time_negative.json: Ts is -0.01 (the sample time must be a positive number of seconds")
system("sample_time_text.json", dict(DI, Ts="fast"), POLES, "sample_time_text.json: Ts must be a number of seconds")
system("sample_time_infinite.json", '{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Ts": 1e400}\n', POLES,
       "sample_time_infinite.json: invalid JSON: number overflow parsing '1e400' (numbers must be finite)")
system("dlqr_continuous_system.json", LQR, "design dlqr --in {file}",
       "dlqr needs a discrete system: give Ts > 0 [s]")
system("lqr_Q_asymmetric.json", dict(LQR, Q=[[1, 2], [0, 1]]), "design lqr --in {file}", "Q must be symmetric")
system("lqr_Q_indefinite.json", dict(LQR, Q=[[1, 0], [0, -1]]), "design lqr --in {file}",
       "Q must be positive semi-definite but its smallest eigenvalue is -1")
system("lqr_R_singular.json", dict(LQR, R=[[0]]), "design lqr --in {file}", "R must be positive definite but its smallest eigenvalue is 0")
system("lqr_R_wrong_shape.json", dict(LQR, R=[[1, 0], [0, 1]]), "design lqr --in {file}", "R must be 1x1 but is 2x2")
system("lqr_Q_nan.json", '{"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, "nan"]], "R": [[1]]}\n',
       "design lqr --in {file}", "lqr_Q_nan.json: Q[1][1] must be a number but is \"nan\"")
system("lqr_uncontrollable_unstable.json",
       {"A": [[1, 0], [0, 2]], "B": [[1], [0]], "Q": [[1, 0], [0, 1]], "R": [[1]]},
       "design lqr --in {file}", "(A, B) is not stabilizable: controllability rank 1 of 2, unstable uncontrollable eigenvalue(s) 2",
       exit_code=1)
system("place_uncontrollable.json", {"A": [[1, 0], [0, 2]], "B": [[1], [0]]},
       "design place --in {file} --poles '[-1, -2]'", "(A, B) is not controllable (rank 1 of 2)", exit_code=1)


def write(folder, cases, text_mode):
    os.makedirs(folder, exist_ok=True)
    expected = {}
    for name, (content, exp) in sorted(cases.items()):
        with open(os.path.join(folder, name), "wb") as f:
            f.write(content.encode("latin-1" if name == "binary_garbage.yaml" else "utf-8"))
        expected[name] = exp
    with open(os.path.join(folder, "expected.json"), "w", encoding="utf-8") as f:
        json.dump({"comment": "written by tests/bad_inputs/make_studies_systems_corpus.py; "
                   "checked by tests/cli/bad_input_corpus_test.cc", "files": expected},
                  f, indent=1, ensure_ascii=False)
        f.write("\n")


write(STUDIES, studies, True)
write(SYSTEMS, systems, False)
print(f"{len(studies)} study files, {len(systems)} system files")
