// The hover-6dof study's guard rails (include/quadlab/studies/hover_6dof_guard_rails.h).
#include "quadlab/studies/hover_6dof_guard_rails.h"

#include <fmt/format.h>

#include <cmath>

#include "quadlab/design/bryson.h"
#include "quadlab/design/guard_rails.h"
#include "quadlab/design/lqi.h"
#include "quadlab/models/linearize.h"

namespace quadlab::studies {
namespace {

// One LQI loop as design_loop computes it (design::lqi with Bryson weights; `r_scale` multiplies
// R as design_cascade does), with its design-time guard rails under `name`.
void loop_rails(const lti::StateSpace& plant, const BrysonSpec& b, double r_scale, double dt_s,
                const std::string& name, StudyWarnings& W, const ComplexVector* sampled_poles = nullptr) {
  const auto w = design::bryson(b.max_states, b.max_inputs);
  const Matrix R = w.R * r_scale;
  const design::LqiResult r = design::lqi(plant, w.Q, R);
  const lti::StateSpace& aug = r.augmented;
  W.add("controllability", design::check_controllability(aug.A(), aug.B()), name);
  if (r.lqr.uncontrollable_modes.empty() && !r.lqr.cost_on_controllable_subspace_only) {
    W.add("riccati", design::check_riccati(aug.A(), aug.B(), w.Q, R, Matrix(0, 0), r.lqr.S), name);
  }
  W.add("controller sample time",
        design::check_controller_sample_time(sampled_poles ? *sampled_poles : r.lqr.poles, dt_s), name);
}

}  // namespace

StudyWarnings check_hover_6dof_designs(const Hover6dofStudy& s) {
  StudyWarnings W;
  const models::HoverSubsystems sub = models::hover_subsystems(s.vehicle);
  loop_rails(sub.attitude, s.attitude, 1.0, s.dt_s, "attitude", W);
  loop_rails(sub.altitude, s.altitude, 1.0, s.dt_s, "altitude", W);
  loop_rails(sub.xy, s.xy, 1.0, s.dt_s, "xy", W);
  loop_rails(sub.altitude, s.altitude_redesign, 1.0, s.dt_s, "altitude_redesign", W);
  const ThesisLoops loops = design_thesis_loops(s.vehicle, s.attitude, s.altitude, s.xy);
  const CascadeDesign cd = design_cascade(s.vehicle, loops, s.xy_redesign, s.cascade_bandwidth_ratio);
  loop_rails(sub.xy, s.xy_redesign, cd.rho, s.dt_s, "xy_cascade_redesign", W, &cd.poles);
  return W;
}

void add_hover_6dof_saturation_warnings(const io::Json& requirements, StudyWarnings& W) {
  for (const auto& row : requirements) {
    if (row.value("plant", "") != "nonlinear") continue;
    const bool met = row.value("overshoot_ok", false) && row.value("rise_ok", false);
    const double fraction = row.value("saturated", false) ? 1.0 : 0.0;
    const std::string channel = row.value("channel", "");
    W.add("saturation",
          design::check_saturation_in_linear_spec(
              fraction, met,
              fmt::format("to meet Table 3.1 (overshoot <= {:g} %, rise time <= {:g} s) on the {} channel",
                          row.value("max_overshoot", 0.0), row.value("max_rise_time", 0.0), channel)),
          row.value("design", ""), fmt::format("requirements {} step ({})", channel, row.value("loop", "")));
  }
}

void add_hover_6dof_warnings(const io::ConfigNode& root, StudyOutput& out) {
  if (out.results.contains("warnings")) return;
  StudyWarnings W = check_hover_6dof_designs(load_hover_6dof(root));
  if (out.results.contains("requirements")) add_hover_6dof_saturation_warnings(out.results["requirements"], W);
  out.results["warnings"] = W.warnings_json();
  out.results["guard_rails_checked"] = W.checked_json();
}

}  // namespace quadlab::studies
