// Example: fly the helix of thesis 001 (eq. 4.2: x = sin 0.1t, y = sin(0.1t + π/2), z = −0.3t)
// on the nonlinear 6-DOF model and write the trajectory as CSV.
//
//   Usage: helix_nonlinear STUDY.yaml OUT.csv [DURATION_S]
//   e.g.   helix_nonlinear examples/hover-6dof/study.yaml helix.csv 60
// The vehicle and the Bryson maxima come from the study file; the three LQI loops are designed as
// the thesis does, the XY loop is redesigned for time-scale separation (the thesis's cascade is
// unstable, SPEC.md), and the loop runs on the nonlinear plant with rotor saturation, RK4 at dt.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <fmt/format.h>

#include "quadlab/core/error.h"
#include "quadlab/io/config.h"
#include "quadlab/io/output.h"
#include "quadlab/sim/references.h"
#include "quadlab/studies/hover_6dof.h"

int main(int argc, char** argv) {
  using namespace quadlab;
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: %s STUDY.yaml OUT.csv [DURATION_S]\n", argv[0]);
    return 2;
  }
  try {
    const studies::Hover6dofStudy s = studies::load_hover_6dof(io::ConfigNode::load_file(argv[1]));
    const double duration_s = argc == 4 ? std::stod(argv[3]) : 60.0;
    const studies::ThesisLoops loops = studies::design_thesis_loops(s.vehicle, s.attitude, s.altitude, s.xy);
    const studies::CascadeDesign cascade = studies::design_cascade(s.vehicle, loops, s.xy, s.cascade_bandwidth_ratio);
    if (!cascade.stable) throw NumericalError("the redesigned cascade is not stable");

    studies::HoverLoopConfig cfg;
    cfg.params = s.vehicle;
    cfg.gains = loops.gains();
    cfg.gains.K_xy = cascade.K_xy;
    cfg.plant = studies::PlantKind::kNonlinear;
    cfg.xy_loop = true;
    cfg.saturate = true;
    cfg.rotor_limits = s.rotor_limits;
    cfg.motor_lag = s.motor_lag;
    cfg.dt_s = s.dt_s;
    const auto helix = [](double t) {
      const sim::PositionReference p = sim::trajectory_reference(sim::Trajectory::kHelix, t);
      studies::HoverReferences r;
      r.x = p.position_m.x();
      r.y = p.position_m.y();
      r.z = p.position_m.z();
      return r;
    };
    const long steps = std::lround(duration_s / s.dt_s);
    const studies::HoverRun run = studies::simulate_hover_loop(cfg, helix, steps, /*record_every=*/100);

    std::string csv = "t_s,x_m,y_m,z_m,x_ref_m,y_ref_m,z_ref_m\n";
    double max_err_last_half = 0.0;
    for (Eigen::Index k = 0; k < run.t.size(); ++k) {
      const sim::PositionReference p = sim::trajectory_reference(sim::Trajectory::kHelix, run.t[k]);
      const Eigen::Vector3d pos = run.states.col(k).head<3>();
      if (run.t[k] >= duration_s / 2) max_err_last_half = std::max(max_err_last_half, (pos - p.position_m).norm());
      csv += fmt::format("{:.6g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}\n", run.t[k], pos.x(), pos.y(),
                         pos.z(), p.position_m.x(), p.position_m.y(), p.position_m.z());
    }
    io::write_file_atomic(argv[2], csv);
    std::printf("samples %ld finite %d saturated %d\n", static_cast<long>(run.t.size()), run.finite ? 1 : 0,
                run.saturated ? 1 : 0);
    std::printf("max_position_error_last_half_m %.6g\n", max_err_last_half);
    std::printf("wrote %s\n", argv[2]);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
