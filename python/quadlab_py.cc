// Python bindings of quadlab (issue 10): module `quadlab._quadlab`, re-exported by the package
// `quadlab` (python/quadlab/__init__.py).
//
// Conventions of the Python API:
//  * matrices are numpy float64 arrays in and out (any array-like is accepted and converted);
//    poles are complex128 arrays; sizes and units as in the C++ headers named below.
//  * enum options are strings at this edge ("zoh", "tustin", "foh"; "zoh"/"foh" holds), as in the CLI.
//  * results are small read-only objects (TimeResponse, PlaceResult, LqrResult, ...) or dicts
//    (step metrics, fit metrics, study results) with the C++ field names; a metric that does not
//    exist is None.
//  * errors: quadlab::InputError → quadlab.InputError (a ValueError), quadlab::NumericalError →
//    quadlab.NumericalError (a RuntimeError), with the library's message unchanged. Every shape the
//    library would not check itself is checked here first, so bad input never reaches an Eigen
//    assertion (the interpreter is never aborted).
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/core/types.h"
#include "quadlab/design/bryson.h"
#include "quadlab/design/lqi.h"
#include "quadlab/design/lqr.h"
#include "quadlab/design/pole_placement.h"
#include "quadlab/design/specs.h"
#include "quadlab/ident/thrust_curve.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/fit.h"
#include "quadlab/lti/response.h"
#include "quadlab/lti/state_space.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/models/linearize.h"
#include "quadlab/models/quadrotor_6dof.h"
#include "quadlab/sim/hover_lqi_loop.h"
#include "quadlab/studies/registry.h"
#include "quadlab/version.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace quadlab::python {
namespace {

// --- conversions ----------------------------------------------------------------------------

// A 2-D matrix from any array-like: 0-D → 1×1, 1-D of length n → n×1 unless `row` (then 1×n).
Matrix to_matrix(const py::object& obj, const char* what, bool row = false) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a) throw InputError(std::string(what) + " must be a numeric array");
  if (a.ndim() == 0) return Matrix::Constant(1, 1, *a.data());
  if (a.ndim() == 1) {
    const Eigen::Index n = a.shape(0);
    Matrix m(row ? 1 : n, row ? n : 1);
    for (Eigen::Index i = 0; i < n; ++i) m(row ? 0 : i, row ? i : 0) = a.data()[i];
    return m;
  }
  if (a.ndim() != 2) {
    throw InputError(std::string(what) + " must be a 1-D or 2-D array, got " +
                     std::to_string(a.ndim()) + " dimensions");
  }
  Matrix m(a.shape(0), a.shape(1));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = a.data()[i * m.cols() + j];
  return m;
}

// A vector from a 1-D array-like (a 2-D array with one row or column is accepted too).
Vector to_vector(const py::object& obj, const char* what) {
  const Matrix m = to_matrix(obj, what);
  if (m.cols() == 1) return m.col(0);
  if (m.rows() == 1) return m.row(0).transpose();
  throw InputError(std::string(what) + " must be a vector, got a " + std::to_string(m.rows()) +
                   "x" + std::to_string(m.cols()) + " array");
}

// Complex poles from any array-like of real or complex numbers.
ComplexVector to_complex_vector(const py::object& obj, const char* what) {
  py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a || a.ndim() > 1) throw InputError(std::string(what) + " must be a 1-D array of numbers");
  const Eigen::Index n = a.ndim() == 0 ? 1 : a.shape(0);
  ComplexVector v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = a.data()[i];
  return v;
}

Matrix optional_matrix(const py::object& obj, const char* what) {
  if (obj.is_none()) return Matrix(0, 0);
  return to_matrix(obj, what);
}

py::object opt(const std::optional<double>& v) {
  if (v) return py::float_(*v);
  return py::none();
}

py::list strings(const std::vector<std::string>& v) {
  py::list l;
  for (const auto& s : v) l.append(s);
  return l;
}

py::object json_to_python(const io::Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

lti::InputHold parse_hold(const std::string& s) {
  if (s == "zoh") return lti::InputHold::kZoh;
  if (s == "foh") return lti::InputHold::kFoh;
  throw InputError("hold must be \"zoh\" or \"foh\", got \"" + s + "\"");
}

Eigen::Index channel_index(long i, Eigen::Index n, const char* what) {
  if (i < 0 || i >= n) {
    throw InputError(std::string(what) + " " + std::to_string(i) + " is out of range (the system has " +
                     std::to_string(n) + ")");
  }
  return static_cast<Eigen::Index>(i);
}

py::dict step_info_dict(const lti::StepInfo& s) {
  py::dict d;
  d["RiseTime"] = opt(s.rise_time_s);
  d["SettlingTime"] = opt(s.settling_time_s);
  d["SettlingMin"] = opt(s.settling_min);
  d["SettlingMax"] = opt(s.settling_max);
  d["Overshoot"] = opt(s.overshoot_percent);
  d["Undershoot"] = opt(s.undershoot_percent);
  d["Peak"] = opt(s.peak);
  d["PeakTime"] = opt(s.peak_time_s);
  d["DelayTime"] = opt(s.delay_time_s);
  d["RiseTime0to100"] = opt(s.rise_time_0to100_s);
  d["y_initial"] = s.y_initial;
  d["y_final"] = s.y_final;
  d["notes"] = strings(s.notes);
  return d;
}

lti::StepInfoOptions step_info_options(double band, const py::object& rise_limits) {
  lti::StepInfoOptions o;
  o.settling_band = band;
  const Vector lim = to_vector(rise_limits, "rise_limits");
  if (lim.size() != 2) throw InputError("rise_limits must be a pair (low, high)");
  o.rise_low = lim[0];
  o.rise_high = lim[1];
  return o;
}

lti::TimeGridOptions grid(double t_final, double dt) {
  lti::TimeGridOptions g;
  g.t_final_s = t_final;
  g.dt_s = dt;
  return g;
}

// --- the module -------------------------------------------------------------------------------

void bind_errors(py::module_& m) {
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NumericalError> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  input_error.doc() =
      "The data given is wrong (shape, value, file): quadlab::InputError, CLI exit code 2.";
  numerical_error.doc() =
      "Well-formed input that cannot be computed reliably (uncontrollable plant, failed Riccati "
      "check): quadlab::NumericalError, CLI exit code 1.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const NumericalError& e) {
      PyErr_SetString(numerical_error.ptr(), e.what());
    }
  });
}

void bind_lti(py::module_& m) {
  py::class_<lti::StateSpace>(m, "StateSpace",
                              "Linear time-invariant system (lti/state_space.h): continuous if Ts == 0, "
                              "else discrete with sample time Ts [s]. A nx×nx, B nx×nu, C ny×nx, D ny×nu.")
      .def(py::init([](const py::object& A, const py::object& B, const py::object& C,
                       const py::object& D, double Ts) {
             return lti::StateSpace(to_matrix(A, "A"), to_matrix(B, "B"), to_matrix(C, "C", true),
                                    to_matrix(D, "D"), Ts);
           }),
           "A"_a, "B"_a, "C"_a, "D"_a, "Ts"_a = 0.0,
           "Validates shapes and finiteness (InputError naming the matrix). A 1-D C is a row.")
      .def_static("full_state",
                  [](const py::object& A, const py::object& B, double Ts) {
                    return lti::StateSpace::full_state(to_matrix(A, "A"), to_matrix(B, "B"), Ts);
                  },
                  "A"_a, "B"_a, "Ts"_a = 0.0, "System with C = I and D = 0.")
      .def_property_readonly("A", &lti::StateSpace::A)
      .def_property_readonly("B", &lti::StateSpace::B)
      .def_property_readonly("C", &lti::StateSpace::C)
      .def_property_readonly("D", &lti::StateSpace::D)
      .def_property_readonly("Ts", &lti::StateSpace::Ts)
      .def_property_readonly("nx", &lti::StateSpace::nx)
      .def_property_readonly("nu", &lti::StateSpace::nu)
      .def_property_readonly("ny", &lti::StateSpace::ny)
      .def_property_readonly("is_discrete", &lti::StateSpace::is_discrete)
      .def("__repr__", [](const lti::StateSpace& s) {
        return "<quadlab.StateSpace nx=" + std::to_string(s.nx()) + " nu=" + std::to_string(s.nu()) +
               " ny=" + std::to_string(s.ny()) +
               (s.is_discrete() ? " Ts=" + std::to_string(s.Ts()) : std::string(" continuous")) + ">";
      });

  m.def("poles", &lti::poles, "sys"_a, "Eigenvalues of A sorted by real then imaginary part (complex array).");
  m.def("dc_gain", &lti::dc_gain, "sys"_a, "Steady-state gain G(0) (continuous) or G(1) (discrete); +inf at an excited integrator.");
  m.def("ctrb", [](const py::object& A, const py::object& B) { return lti::ctrb(to_matrix(A, "A"), to_matrix(B, "B")); },
        "A"_a, "B"_a, "Controllability matrix [B AB ... A^(n-1)B].");
  m.def("obsv", [](const py::object& A, const py::object& C) { return lti::obsv(to_matrix(A, "A"), to_matrix(C, "C", true)); },
        "A"_a, "C"_a, "Observability matrix [C; CA; ...].");
  m.def("state_feedback",
        [](const lti::StateSpace& s, const py::object& K) { return lti::state_feedback(s, to_matrix(K, "K", true)); },
        "sys"_a, "K"_a, "Closed loop of u = -K x + v: (A - BK, B, C - DK, D).");

  m.def("c2d",
        [](const lti::StateSpace& s, double Ts, const std::string& method, double prewarp) {
          lti::C2dOptions o;
          o.prewarp_rad_s = prewarp;
          return lti::c2d(s, Ts, lti::parse_discretization(method), o);
        },
        "sys"_a, "Ts"_a, "method"_a = "zoh", "prewarp_rad_s"_a = 0.0,
        "Discretizes a continuous system: method 'zoh', 'tustin' (scipy's realisation, thesis eq. 4.5) or 'foh'.");
  m.def("expm", [](const py::object& M) { return lti::expm(to_matrix(M, "M")); }, "M"_a,
        "Matrix exponential (Higham 2005 scaling and squaring).");

  py::class_<lti::TimeResponse>(m, "TimeResponse", "Simulated response: t (N) [s], y (ny×N), x (nx×N).")
      .def_readonly("t", &lti::TimeResponse::t)
      .def_readonly("y", &lti::TimeResponse::y)
      .def_readonly("x", &lti::TimeResponse::x);

  m.def("step",
        [](const lti::StateSpace& s, long input, const py::object& t, double t_final, double dt) {
          const Eigen::Index j = channel_index(input, s.nu(), "input");
          if (!t.is_none()) return lti::step(s, j, Vector(to_vector(t, "t")));
          return lti::step(s, j, grid(t_final, dt));
        },
        "sys"_a, "input"_a = 0, "t"_a = py::none(), "t_final"_a = 0.0, "dt"_a = 0.0,
        "Unit-step response from rest of input `input` (0-based) on the grid t, or on an automatic "
        "grid (t_final, dt = 0: automatic).");
  m.def("impulse",
        [](const lti::StateSpace& s, long input, double t_final, double dt) {
          return lti::impulse(s, channel_index(input, s.nu(), "input"), grid(t_final, dt));
        },
        "sys"_a, "input"_a = 0, "t_final"_a = 0.0, "dt"_a = 0.0, "Impulse response of input `input`.");
  m.def("initial",
        [](const lti::StateSpace& s, const py::object& x0, double t_final, double dt) {
          return lti::initial(s, to_vector(x0, "x0"), grid(t_final, dt));
        },
        "sys"_a, "x0"_a, "t_final"_a = 0.0, "dt"_a = 0.0, "Free response from x0.");
  m.def("lsim",
        [](const lti::StateSpace& s, const py::object& u, const py::object& t, const py::object& x0,
           const std::string& hold) {
          const Vector tv = to_vector(t, "t");
          // 1-D u is one input over time (a row); a 2-D u is nu × N as in the C++ API.
          const Matrix um = to_matrix(u, "u", /*row=*/true);
          lti::LsimOptions o;
          o.hold = parse_hold(hold);
          if (!x0.is_none()) o.x0 = to_vector(x0, "x0");
          return lti::lsim(s, um, tv, o);
        },
        "sys"_a, "u"_a, "t"_a, "x0"_a = py::none(), "hold"_a = "zoh",
        "Response to the input samples u (nu×N, or 1-D of length N for one input) on the strictly "
        "increasing grid t (N) from x0; hold 'zoh' or 'foh'.");

  m.def("stepinfo",
        [](const lti::StateSpace& s, long input, long output, double band, const py::object& rise) {
          const auto o = step_info_options(band, rise);
          return step_info_dict(lti::step_info(s, channel_index(input, s.nu(), "input"),
                                               channel_index(output, s.ny(), "output"), o));
        },
        "sys"_a, "input"_a = 0, "output"_a = 0, "settling_band"_a = 0.02,
        "rise_limits"_a = py::make_tuple(0.1, 0.9),
        "MATLAB stepinfo metrics of the unit step input→output (dict; a missing metric is None and "
        "'notes' says why). Times in s, Overshoot/Undershoot in %.");
  m.def("stepinfo_data",
        [](const py::object& t, const py::object& y, const py::object& step_time, const py::object& y_initial,
           const py::object& y_final, double band, const py::object& rise, double initial_window,
           double final_window_fraction) {
          lti::DataStepInfoOptions o;
          o.metrics = step_info_options(band, rise);
          if (!step_time.is_none()) o.step_time_s = step_time.cast<double>();
          if (!y_initial.is_none()) o.y_initial = y_initial.cast<double>();
          if (!y_final.is_none()) o.y_final = y_final.cast<double>();
          o.initial_window_s = initial_window;
          o.final_window_fraction = final_window_fraction;
          return step_info_dict(lti::step_info(to_vector(t, "t"), to_vector(y, "y"), o));
        },
        "t"_a, "y"_a, "step_time"_a = py::none(), "y_initial"_a = py::none(), "y_final"_a = py::none(),
        "settling_band"_a = 0.02, "rise_limits"_a = py::make_tuple(0.1, 0.9), "initial_window"_a = 0.0,
        "final_window_fraction"_a = 0.1,
        "Step metrics of sampled data y(t) (e.g. a logged experiment); y0/yf estimated unless given.");
  m.def("fit_metrics",
        [](const py::object& measured, const py::object& model) {
          const lti::FitMetrics f = lti::fit_metrics(to_vector(measured, "measured"), to_vector(model, "model"));
          py::dict d;
          d["fit_percent"] = opt(f.fit_percent);
          d["mae"] = f.mae;
          d["rmse"] = f.rmse;
          d["mae_percent_of_mean_abs"] = opt(f.mae_percent_of_mean_abs);
          d["samples"] = f.samples;
          d["note"] = f.note;
          return d;
        },
        "measured"_a, "model"_a,
        "NRMSE fit % (MATLAB compare), MAE, RMSE and thesis 000's MAE % of mean|y| (dict).");
}

void bind_design(py::module_& m) {
  m.def("poles_from_specs",
        [](double settling_time, double overshoot, double band, int order, double factor, double spread) {
          design::SpecsOptions o;
          o.band = band;
          o.order = order;
          o.extra_pole_factor = factor;
          o.extra_pole_spread = spread;
          const auto r = design::poles_from_specs(settling_time, overshoot, o);
          py::dict d;
          d["zeta"] = r.zeta;
          d["wn_rad_s"] = r.wn_rad_s;
          d["sigma_1_s"] = r.sigma_1_s;
          d["poles"] = r.poles;
          d["exact_settling_time_s"] = r.exact_settling_time_s;
          d["peak_time_s"] = r.peak_time_s;
          return d;
        },
        "settling_time_s"_a, "overshoot_pct"_a, "band"_a = 0.02, "order"_a = 2, "extra_pole_factor"_a = 5.0,
        "extra_pole_spread"_a = 0.1,
        "Desired poles from a settling time [s] and percent overshoot (thesis 000, section 2.3): dict "
        "with zeta, wn_rad_s, poles, ...");

  py::class_<design::PlaceResult>(m, "PlaceResult", "Result of place/acker: u = -K x.")
      .def_readonly("K", &design::PlaceResult::K)
      .def_readonly("requested", &design::PlaceResult::requested)
      .def_readonly("poles", &design::PlaceResult::poles)
      .def_readonly("max_relative_error", &design::PlaceResult::max_relative_error)
      .def_readonly("rank_B", &design::PlaceResult::rank_B)
      .def_readonly("iterations", &design::PlaceResult::iterations)
      .def_readonly("warnings", &design::PlaceResult::warnings);
  m.def("place",
        [](const py::object& A, const py::object& B, const py::object& poles) {
          return design::place(to_matrix(A, "A"), to_matrix(B, "B"), to_complex_vector(poles, "poles"));
        },
        "A"_a, "B"_a, "poles"_a,
        "Pole placement (design/pole_placement.h): single input by Hessenberg, multi-input KNV0, "
        "redundant inputs (rank B < m) by the minimum-norm allocation K = V_r K_v.");
  m.def("acker",
        [](const py::object& A, const py::object& B, const py::object& poles) {
          return design::acker(to_matrix(A, "A"), to_matrix(B, "B"), to_complex_vector(poles, "poles"));
        },
        "A"_a, "B"_a, "poles"_a, "Ackermann's formula (single input; for comparison).");

  py::class_<design::UncontrollableMode>(m, "UncontrollableMode")
      .def_readonly("eigenvalue", &design::UncontrollableMode::eigenvalue)
      .def_readonly("direction", &design::UncontrollableMode::direction);
  py::class_<design::LqrResult>(m, "LqrResult", "Result of lqr/dlqr: u = -K x, cost x0' S x0.")
      .def_readonly("K", &design::LqrResult::K)
      .def_readonly("S", &design::LqrResult::S)
      .def_readonly("poles", &design::LqrResult::poles)
      .def_readonly("residual", &design::LqrResult::residual)
      .def_readonly("warnings", &design::LqrResult::warnings)
      .def_readonly("uncontrollable_modes", &design::LqrResult::uncontrollable_modes)
      .def_readonly("cost_on_controllable_subspace_only", &design::LqrResult::cost_on_controllable_subspace_only)
      .def_readonly("n_controllable", &design::LqrResult::n_controllable);
  m.def("lqr",
        [](const py::object& A, const py::object& B, const py::object& Q, const py::object& R, const py::object& N) {
          return design::lqr(to_matrix(A, "A"), to_matrix(B, "B"), to_matrix(Q, "Q"), to_matrix(R, "R"),
                             optional_matrix(N, "N"));
        },
        "A"_a, "B"_a, "Q"_a, "R"_a, "N"_a = py::none(),
        "Continuous LQR (design/lqr.h); exact gain for non-stabilizable-but-marginal plants with a warning.");
  m.def("dlqr",
        [](const py::object& A, const py::object& B, const py::object& Q, const py::object& R, const py::object& N) {
          return design::dlqr(to_matrix(A, "A"), to_matrix(B, "B"), to_matrix(Q, "Q"), to_matrix(R, "R"),
                              optional_matrix(N, "N"));
        },
        "A"_a, "B"_a, "Q"_a, "R"_a, "N"_a = py::none(), "Discrete LQR (design/lqr.h).");

  py::class_<design::LqiResult>(m, "LqiResult", "LQR with integral action: u = -Kx x - Ki d, d = ∫(r - y).")
      .def_readonly("K", &design::LqiResult::K)
      .def_readonly("Kx", &design::LqiResult::Kx)
      .def_readonly("Ki", &design::LqiResult::Ki)
      .def_readonly("lqr", &design::LqiResult::lqr)
      .def_readonly("augmented", &design::LqiResult::augmented);
  m.def("lqi",
        [](const lti::StateSpace& plant, const py::object& Q, const py::object& R) {
          return design::lqi(plant, to_matrix(Q, "Q"), to_matrix(R, "R"));
        },
        "plant"_a, "Q"_a, "R"_a,
        "LQI (thesis 001 section 3.3): Q (n+p)×(n+p) states then integrators, R m×m.");
  m.def("lqi_sampled",
        [](const lti::StateSpace& plant, double Ts, const py::object& Q, const py::object& R) {
          return design::lqi_sampled(plant, Ts, to_matrix(Q, "Q"), to_matrix(R, "R"));
        },
        "plant"_a, "Ts"_a, "Q"_a, "R"_a, "Exact sampled-data LQI of a continuous plant for sample time Ts [s].");
  m.def("bryson",
        [](const py::object& max_states, const py::object& max_inputs) {
          const auto w = design::bryson(to_vector(max_states, "max_states"), to_vector(max_inputs, "max_inputs"));
          return py::make_tuple(w.Q, w.R);
        },
        "max_states"_a, "max_inputs"_a,
        "Bryson's rule (thesis 001 eq. 3.42): returns (Q, R) = (diag(1/x_max²), diag(1/u_max²)); inf leaves "
        "an entry unweighted.");
}

void bind_models_and_sim(py::module_& m) {
  py::class_<models::QuadrotorParams>(m, "QuadrotorParams",
                                      "Thesis-001 vehicle parameters, SI units (models/quadrotor_6dof.h).")
      .def(py::init<>())
      .def_readwrite("mass_kg", &models::QuadrotorParams::mass_kg)
      .def_readwrite("gravity_m_s2", &models::QuadrotorParams::gravity_m_s2)
      .def_readwrite("Ixx_kg_m2", &models::QuadrotorParams::Ixx_kg_m2)
      .def_readwrite("Iyy_kg_m2", &models::QuadrotorParams::Iyy_kg_m2)
      .def_readwrite("Izz_kg_m2", &models::QuadrotorParams::Izz_kg_m2)
      .def_readwrite("arm_length_m", &models::QuadrotorParams::arm_length_m)
      .def_readwrite("thrust_coeff_N_s2", &models::QuadrotorParams::thrust_coeff_N_s2)
      .def_readwrite("moment_coeff_N_m_s2", &models::QuadrotorParams::moment_coeff_N_m_s2)
      .def_readwrite("rotor_inertia_kg_m2", &models::QuadrotorParams::rotor_inertia_kg_m2)
      .def_readwrite("gyro_rotor_speed_rad_s", &models::QuadrotorParams::gyro_rotor_speed_rad_s)
      .def_property(
          "kinematics", [](const models::QuadrotorParams& p) { return std::string(models::to_string(p.kinematics)); },
          [](models::QuadrotorParams& p, const std::string& s) { p.kinematics = models::parse_kinematics(s); },
          "'small-angle' (the thesis) or 'full-euler'")
      .def("validate", [](const models::QuadrotorParams& p) { p.validate(); })
      .def("hover_thrust_N", &models::QuadrotorParams::hover_thrust_N);

  m.def("quadrotor_derivative",
        [](const models::QuadrotorParams& P, const py::object& x, const py::object& u) {
          P.validate();
          const Vector xv = to_vector(x, "x"), uv = to_vector(u, "u");
          require_shape(xv, 12, 1, "x");
          require_shape(uv, 4, 1, "u");
          return Vector(models::quadrotor_derivative<double>(P, models::State6(xv), models::Input6(uv)));
        },
        "params"_a, "x"_a, "u"_a,
        "ẋ = f(x, u) of thesis 001 eq. 2.33 (12 states x y z vx vy vz φ θ ψ p q r, 4 inputs U1..U4; z down).");
  m.def("linearize_hover",
        [](const models::QuadrotorParams& P) {
          const auto l = models::linearize_hover(P);
          return py::make_tuple(l.A, l.B);
        },
        "params"_a, "Exact hover Jacobians (A 12×12, B 12×4) by automatic differentiation.");

  py::class_<sim::HoverLqiWorkload>(m, "Sim6dofWorkload",
                                    "The issue-8 closed-loop workload (sim/hover_lqi_loop.h): nonlinear "
                                    "quadrotor under hover LQI following the helix, RK4 at dt.")
      .def(py::init<>())
      .def_readwrite("params", &sim::HoverLqiWorkload::params)
      .def_property(
          "K", [](const sim::HoverLqiWorkload& w) { return Matrix(w.K); },
          [](sim::HoverLqiWorkload& w, const py::object& K) {
            const Matrix k = to_matrix(K, "K");
            require_shape(k, 4, sim::kLoopStateSize, "K");
            require_finite(k, "K");
            w.K = k;
          },
          "4×16 gain, u = [m g 0 0 0] - K (s - s_ref)")
      .def_readwrite("dt_s", &sim::HoverLqiWorkload::dt_s)
      .def_readwrite("steps", &sim::HoverLqiWorkload::steps);
  m.def("issue8_workload", &sim::issue8_workload,
        "The workload exactly as issue 8 states it: K = lqr(Ã, B̃, I16, I4), dt 1 ms, 20000 steps.");
  m.def("sim6dof_augmented_model",
        [](const models::QuadrotorParams& P) {
          Matrix A, B;
          sim::hover_lqi_augmented_model(P, A, B);
          return py::make_tuple(A, B);
        },
        "params"_a, "The augmented hover model (Ã 16×16, B̃ 16×4) the workload's K is designed for.");

  py::class_<sim::HoverLqiSimulator>(m, "Sim6dof", "The fast fixed-step simulator of the workload.")
      .def(py::init<const sim::HoverLqiWorkload&>(), "workload"_a)
      .def(
          "run",
          [](const sim::HoverLqiSimulator& s, const py::object& s0, long first_step, const py::object& steps) {
            sim::LoopState x0 = sim::LoopState::Zero();
            if (!s0.is_none()) {
              const Vector v = to_vector(s0, "s0");
              require_shape(v, sim::kLoopStateSize, 1, "s0");
              require_finite(v, "s0");
              x0 = v;
            }
            const long n = steps.is_none() ? s.workload().steps : steps.cast<long>();
            if (n < 0) throw InputError("steps must be ≥ 0, got " + std::to_string(n));
            if (first_step < 0) throw InputError("first_step must be ≥ 0, got " + std::to_string(first_step));
            sim::LoopState out;
            {
              py::gil_scoped_release release;
              out = s.run(x0, first_step, n);
            }
            return Vector(out);
          },
          "s0"_a = py::none(), "first_step"_a = 0, "steps"_a = py::none(),
          "Runs `steps` (default workload.steps) RK4 steps from the 16-entry loop state s0 (default 0) "
          "at step index first_step and returns the final loop state (12 plant states, 4 integrators).")
      .def_property_readonly("uses_block_gain", &sim::HoverLqiSimulator::uses_block_gain)
      .def_property_readonly("workload", &sim::HoverLqiSimulator::workload);
}

void bind_ident_and_studies(py::module_& m) {
  m.def("fit_thrust_curve",
        [](const py::object& signal, const py::object& thrust, const py::object& sigma, const std::string& unit,
           bool group) {
          ident::ThrustCurveOptions o;
          o.unit = ident::parse_thrust_unit(unit);
          o.grouping = group ? ident::Grouping::kAuto : ident::Grouping::kNone;
          std::optional<Vector> s;
          if (!sigma.is_none()) s = to_vector(sigma, "sigma");
          const auto c = ident::fit_thrust_curve(to_vector(signal, "signal_us"), to_vector(thrust, "thrust"), s, o);
          py::dict d;
          d["slope_N_per_us"] = c.fit.slope;
          d["intercept_N"] = c.fit.intercept;
          d["slope_se"] = c.fit.slope_se;
          d["intercept_se"] = c.fit.intercept_se;
          d["r2"] = c.fit.r2;
          d["chi2"] = c.fit.chi2;
          d["residuals_N"] = c.fit.residuals;
          d["n"] = c.fit.n;
          d["method"] = c.method;
          d["rows"] = c.rows;
          return d;
        },
        "signal_us"_a, "thrust"_a, "sigma"_a = py::none(), "unit"_a = "N", "group"_a = true,
        "Affine thrust curve thrust = slope·signal + intercept (ident/thrust_curve.h); thrust in `unit` "
        "('N', 'mN', 'g', 'gf'), result in N and N/µs.");

  m.def("registered_studies",
        [] {
          py::dict d;
          for (const auto& e : studies::registered_studies()) d[e.name] = e.description;
          return d;
        },
        "Known studies: {name: description}.");
  m.def("run_study",
        [](const std::string& path, const py::object& out_dir) {
          studies::StudyOutput out;
          {
            py::gil_scoped_release release;
            out = studies::run_study_file(path);
          }
          if (!out_dir.is_none()) {
            studies::write_study_output(out, std::filesystem::path(py::str(out_dir).cast<std::string>()));
          }
          py::dict files;
          for (const auto& [name, content] : out.files) files[py::str(name)] = py::bytes(content);
          py::dict d;
          d["results"] = json_to_python(out.results);
          d["files"] = files;
          return d;
        },
        "path"_a, "out_dir"_a = py::none(),
        "Runs a study file (what `quadlab run FILE --out DIR` does) and returns {'results': the "
        "results.json content as Python objects, 'files': {relative path: bytes}}; writes them under "
        "out_dir if given (nothing is written if the study fails).");
}

}  // namespace
}  // namespace quadlab::python

PYBIND11_MODULE(_quadlab, m) {
  using namespace quadlab::python;
  m.doc() = "quadlab: quadrotor identification, control design and simulation (C++ core).";
  m.attr("__version__") = QUADLAB_VERSION_STRING;
  bind_errors(m);
  bind_lti(m);
  bind_design(m);
  bind_models_and_sim(m);
  bind_ident_and_studies(m);
}
