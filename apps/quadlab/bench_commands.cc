// `quadlab bench ...`: built-in timing runs of fixed workloads (issue 8).
#include <fmt/format.h>

#include <chrono>
#include <vector>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/sim/hover_lqi_batch.h"
#include "quadlab/sim/hover_lqi_loop.h"

namespace quadlab::cli {
namespace {

void register_bench(CLI::App& app, GlobalOptions&) {
  auto* bench = app.add_subcommand("bench", "Timing runs of fixed workloads");
  bench->require_subcommand(1);
  static long steps = 20000;
  static double min_time_s = 0.25;
  static long batch = 0;

  auto* s6 = bench->add_subcommand(
      "sim6dof",
      "Issue-8 workload: 6-DOF nonlinear quadrotor (eq. 2.33, small-angle, z down) under LQR with "
      "integral action following a helix, RK4 at 1 kHz from rest; prints steps_per_second and the "
      "16 loop states after the last step");
  s6->add_option("--steps", steps, "RK4 steps of 1 ms (default 20000 = 20 s)");
  s6->add_option("--min-time", min_time_s,
                 "Repeat the identical run until this much wall time has passed, for a stable rate [s]");
  static CLI::Option* batch_option = nullptr;
  batch_option = s6->add_option("--batch", batch,
                 "Run N copies of the trajectory at once through the batch engine (SIMD lanes across "
                 "trajectories); steps_per_second then counts trajectory-steps");
  set_action(s6, [] {
    if (steps <= 0) throw InputError(fmt::format("--steps must be a positive integer, got {}", steps));
    if (!(min_time_s >= 0.0)) throw InputError("--min-time must be ≥ 0");
    if (batch_option->count() > 0 && batch <= 0) {
      throw InputError(fmt::format("--batch must be a positive integer, got {}", batch));
    }
    sim::HoverLqiWorkload w = sim::issue8_workload();
    w.steps = steps;
    const sim::HoverLqiSimulator simulator(w);
    using Clock = std::chrono::steady_clock;
    if (batch > 0) {
      // Every trajectory is the issue-8 one: each must end exactly where the single engine does.
      const sim::HoverLqiBatchSimulator engine(sim::HoverLqiController::from_workload(w));
      const std::vector<sim::HoverLqiTrajectory> trajectories(static_cast<size_t>(batch),
                                                              sim::issue8_trajectory(w));
      sim::HoverLqiBatchOptions opt;
      opt.steps = steps;
      sim::HoverLqiBatchResult out;
      engine.run(trajectories, opt, out);  // warm-up, and the answer
      // Each lane must equal the batch kernel run alone, bit for bit, and the single engine to rounding.
      const sim::LoopState alone = sim::detail::hover_lqi_run_single(
          engine.controller(), engine.uses_block_gain(), w.params, sim::LoopState::Zero(), 0, steps);
      for (const sim::LoopState& s : out.final_state) {
        if (s != alone) throw NumericalError("a batch trajectory differs from the same trajectory run alone");
      }
      const double vs_single = (out.final_state.front() - simulator.run()).cwiseAbs().maxCoeff();
      long repeats = 0;
      const auto t0 = Clock::now();
      double elapsed = 0.0;
      do {
        engine.run(trajectories, opt, out);
        ++repeats;
        elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      } while (elapsed < min_time_s);
      const double tsps = static_cast<double>(steps) * static_cast<double>(batch) *
                          static_cast<double>(repeats) / elapsed;
      return Json{{"steps_per_second", tsps},
                  {"final_state", io::vector_to_json(out.final_state.front())},
                  {"steps", steps},
                  {"dt_s", w.dt_s},
                  {"batch", batch},
                  {"repeats", repeats},
                  {"lanes", sim::HoverLqiBatchSimulator::lanes()},
                  {"isa", sim::HoverLqiBatchSimulator::isa()},
                  {"block_gain", engine.uses_block_gain()},
                  {"max_abs_diff_vs_single_engine", vs_single}};
    }
    sim::LoopState final_state = simulator.run();  // first run: the answer (and a warm-up)
    long repeats = 0;
    const auto t0 = Clock::now();
    double elapsed = 0.0;
    do {
      const sim::LoopState s = simulator.run();
      if (s != final_state) throw NumericalError("repeated runs of the workload differ");
      ++repeats;
      elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    } while (elapsed < min_time_s);
    const double sps = static_cast<double>(steps) * static_cast<double>(repeats) / elapsed;
    return Json{{"steps_per_second", sps},
                {"final_state", io::vector_to_json(final_state)},
                {"steps", steps},
                {"dt_s", w.dt_s},
                {"repeats", repeats},
                {"real_time_factor", sps * w.dt_s},
                {"block_gain", simulator.uses_block_gain()}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(90, register_bench);

}  // namespace quadlab::cli
