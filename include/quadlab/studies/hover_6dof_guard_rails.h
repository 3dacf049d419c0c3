// The numerical guard rails of the hover-6dof study (issue 9; design/guard_rails.h,
// study_warnings.h): the checks that apply to each of its designs and to its Table 3.1 scenarios.
#pragma once

#include "quadlab/io/json.h"
#include "quadlab/studies/hover_6dof.h"
#include "quadlab/studies/study_warnings.h"

namespace quadlab::studies {

/// Design-time guard rails of every design of the study, computed again from the study's Bryson
/// maxima (design_loop, design_cascade; no simulation): for the thesis's attitude, altitude and
/// XY loops ("attitude", "altitude", "xy"), the redesigned altitude loop ("altitude_redesign")
/// and the redesigned XY loop of the cascade ("xy_cascade_redesign"): controllability of the
/// augmented (integral) plant, the CARE's residual and condition estimate (not for a loop with
/// uncontrollable modes, whose cost matrix covers the controllable subspace only — the
/// controllability rail reports it), and the simulations' control period `dt_s` against the
/// loop's designed closed-loop poles (for the cascade redesign: the poles of the whole cascade).
/// Throws NumericalError if a design fails, as the run would.
StudyWarnings check_hover_6dof_designs(const Hover6dofStudy& study);

/// The saturation rail over results.json's `requirements` rows (Table 3.1): a row on the
/// nonlinear plant that meets its requirements (overshoot_ok and rise_ok) claims a linear spec;
/// if its run `saturated` (HoverRun::saturated: a rotor limit clipped the allocation at least
/// once; rows without the field count as not saturated) that is a kSaturationInLinearSpec
/// warning, with value 1 (the simulator records whether, not how often, it saturated).
/// Design "thesis"/"redesigned", scenario "requirements <channel> step (<loop>)".
void add_hover_6dof_saturation_warnings(const io::Json& requirements, StudyWarnings& warnings);

/// Puts `warnings` and `guard_rails_checked` into `out.results` (unless the run already did):
/// check_hover_6dof_designs of the study in `root`, then add_hover_6dof_saturation_warnings over
/// `out.results["requirements"]`. Called by run_hover_6dof before the report, and by
/// add_hover_6dof_report for results that lack them, so that the report and results.json show the
/// same warnings. Throws as load_hover_6dof and the designs.
void add_hover_6dof_warnings(const io::ConfigNode& root, StudyOutput& out);

}  // namespace quadlab::studies
