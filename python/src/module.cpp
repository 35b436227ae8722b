// fingering._core: the compiled half of the Python package `fingering` (docs/python.md).
//
// Thin over the libraries' top-level entry points only: lib/theory's summaries (what `fingering
// theory` prints), growth::analyse_interfaces (the one analysis path of images and dumps) and
// results::analysis_summary (the shared summary.json keys). Units at this edge are the CLI's:
// mm, 1/mm (cycles), s, Pa s; SI inside. The pure-Python package (python/fingering) adds the
// keyword defaults, docstrings and the calls of the executable.
//
// InputError becomes the Python exception fingering.InputError (a ValueError) with the same
// one-line message. Long work runs with the GIL released: the NumPy inputs are copied into the
// library's value types first, and the results are converted back once the GIL is held again.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/core/interface_history.hpp"
#include "fingering/core/units.hpp"
#include "fingering/core/version.hpp"
#include "fingering/growth/interface_analysis.hpp"
#include "fingering/results/analysis_io.hpp"
#include "fingering/theory/summaries.hpp"
#include "fingering/theory/theory.hpp"

namespace py = pybind11;

namespace fingering::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

theory::Bed make_bed(double rho_heavy, double rho_light, double phi, double g) {
  theory::Bed bed;
  bed.rho_heavy = rho_heavy;
  bed.rho_light = rho_light;
  bed.phi = phi;
  bed.g = g;
  return bed;
}

Array to_array(const std::vector<double>& v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::object number_or_none(bool ok, double v) {
  return ok && std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

// ---- theory -------------------------------------------------------------------------------

// The CLI's conversions exactly (cmd_theory.cpp), so that the numbers match `--json` bit for bit:
// K = angular(per_mm_to_per_m(k)), k_max = per_m_to_per_mm(cycles(K_max)).
py::dict dispersion_curve(const std::string& model_name,
                          const Array& k_per_mm,
                          double eta_heavy,
                          double eta_light,
                          double surface_tension,
                          double rho_heavy,
                          double rho_light,
                          double phi,
                          double g) {
  const theory::Model model = theory::parse_model(model_name, "model");
  theory::Bed bed = make_bed(rho_heavy, rho_light, phi, g);
  bed.eta_heavy = eta_heavy;
  bed.eta_light = eta_light;
  bed.surface_tension = surface_tension;
  const py::buffer_info info = k_per_mm.request();
  if (info.ndim > 1) throw InputError("k_per_mm: expected a number or a 1-D array");
  std::vector<double> k(k_per_mm.data(), k_per_mm.data() + k_per_mm.size());
  if (k.empty()) throw InputError("k_per_mm: expected at least one wavenumber");
  theory::DispersionCurve c;
  {
    py::gil_scoped_release release;
    std::vector<double> K;
    K.reserve(k.size());
    for (const double v : k) {
      if (!(std::isfinite(v) && v > 0)) {
        throw InputError("k_per_mm: expected wavenumbers > 0 (cycles per mm), got " +
                         std::to_string(v));
      }
      K.push_back(units::angular(units::per_mm_to_per_m(v)));
    }
    c = theory::dispersion_curve(model, bed, K, "k_per_mm");
  }
  std::vector<double> n;
  py::list status;
  for (const auto& r : c.rates) {
    n.push_back(r.n);
    status.append(std::string(theory::status_name(r.status)));
  }
  const bool found = c.fastest.found();
  const double k_max = units::per_m_to_per_mm(units::cycles(c.fastest.K));
  py::dict d;
  d["model"] = std::string(theory::model_name(model));
  d["k_per_mm"] = to_array(k);
  d["n_per_s"] = to_array(n);
  d["status"] = status;
  d["k_max_per_mm"] = found ? py::object(py::float_(k_max)) : py::object(py::none());
  d["lambda_max_mm"] = found ? py::object(py::float_(1.0 / k_max)) : py::object(py::none());
  d["n_max_per_s"] = found ? py::object(py::float_(c.fastest.n)) : py::object(py::none());
  d["max_status"] = std::string(theory::max_status_name(c.fastest.status));
  d["note"] = c.fastest.note.empty() ? py::object(py::none()) : py::object(py::str(c.fastest.note));
  return d;
}

py::dict viscosity(
    double lambda_mm, double eta_ratio, double rho_heavy, double rho_light, double phi, double g) {
  const theory::Bed bed = make_bed(rho_heavy, rho_light, phi, g);
  theory::ViscosityEstimate e;
  {
    py::gil_scoped_release release;
    e = theory::estimate_viscosity(
        bed, units::mm_to_m(lambda_mm), eta_ratio, "lambda_mm " + std::to_string(lambda_mm));
  }
  py::dict d;
  d["lambda_mm"] = lambda_mm;
  d["k_c_per_mm"] = 1.0 / lambda_mm;
  d["eta_ratio"] = e.eta_ratio;
  d["eta_pa_s"] = e.eq12.mean();
  d["eta_heavy_pa_s"] = e.eq12.eta_heavy;
  d["eta_light_pa_s"] = e.eq12.eta_light;
  d["eta_eq8_pa_s"] = e.eq8.mean();
  d["eta_eq8_heavy_pa_s"] = e.eq8.eta_heavy;
  d["eta_eq8_light_pa_s"] = e.eq8.eta_light;
  d["n_eq8_at_kc_per_s"] = e.n_eq8;
  d["n_eq10_at_kc_per_s"] = e.n_eq10;
  d["n_eq8_at_kc_eta_eq8_per_s"] = e.n_eq8_eta8;
  return d;
}

py::dict yield_estimate(double pressure_pa,
                        double lambda_mm,
                        double mu_s,
                        std::optional<double> critical,
                        double rho_heavy,
                        double rho_light,
                        double phi,
                        double g) {
  const theory::Bed bed = make_bed(rho_heavy, rho_light, phi, g);
  const theory::YieldEstimate e = theory::estimate_yield(
      bed,
      pressure_pa,
      units::mm_to_m(lambda_mm),
      mu_s,
      critical,
      "pressure_pa " + std::to_string(pressure_pa) + " lambda_mm " + std::to_string(lambda_mm));
  py::dict d;
  d["pressure_pa"] = e.pressure_pa;
  d["lambda_mm"] = lambda_mm;
  d["mu_s"] = e.mu_s;
  d["tau_y_pa"] = e.tau_y;
  d["Y"] = e.Y;
  if (e.Y_c) {
    d["Y_c"] = *e.Y_c;
    d["critical_pressure_pa"] = e.critical_pressure_pa;
    d["fingering_expected"] = e.fingering_expected();
  }
  return d;
}

double correlation(double shear_rate, double phi) {
  const theory::ViscosityCorrelation c;
  const double eta = theory::eta_correlation(shear_rate, phi, c);
  if (!std::isfinite(eta)) {
    throw InputError("eta is not finite for shear_rate " + std::to_string(shear_rate) +
                     " (the inputs are outside the range the formulas hold for)");
  }
  return eta;
}

double lambda_from_eta(
    double eta_heavy, double eta_light, double rho_heavy, double rho_light, double phi, double g) {
  const theory::Bed bed =
      theory::with_viscosities(make_bed(rho_heavy, rho_light, phi, g), eta_heavy, eta_light);
  return units::m_to_mm(theory::lambda_from_eta_eq12(bed));
}

// ---- analyse_interface --------------------------------------------------------------------

/// The analysis of one z(x, t) and the options it ran with (the summary needs both).
struct InterfaceResult {
  growth::InterfaceAnalysis analysis;
  growth::AnalysisOptions options;
};

struct Options {
  std::string basis = "auto";
  std::string window = "none";
  int max_mode = 0;
  double max_k_per_mm = 0;
  std::optional<std::pair<double, double>> fit_window;
  double onset_factor = 2.0;
  double min_growth_factor = 3.0;
  double max_amplitude_per_lambda = 0.4;
  bool plateau_correction = true;
  double rho_heavy = 6000, rho_light = 2500, phi = 0.6, g = 9.81, eta_ratio = 1.0;
};

// The CLI's AnalysisFlags -> growth::AnalysisOptions (apps/fingering/analysis_flags.cpp), with
// the keyword names in messages. The numeric bounds are the CLI's.
void require(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

growth::AnalysisOptions analysis_options(const Options& f) {
  require(f.max_mode >= 0 && f.max_mode <= 10000,
          "max_mode: expected 0 (automatic) to 10000, got " + std::to_string(f.max_mode));
  require(f.max_k_per_mm >= 0 && f.max_k_per_mm <= 1e3,
          "max_k_per_mm: expected 0 (all modes) to 1000 1/mm");
  require(f.onset_factor > 0 && f.onset_factor <= 1e3, "onset_factor: expected (0, 1000]");
  require(f.min_growth_factor > 0 && f.min_growth_factor <= 1e6,
          "min_growth_factor: expected (0, 1e6]");
  require(f.max_amplitude_per_lambda > 0 && f.max_amplitude_per_lambda <= 10,
          "max_amplitude_per_lambda: expected (0, 10] (the paper uses 0.4)");
  require(f.eta_ratio >= 1e-6 && f.eta_ratio <= 1e6, "eta_ratio: expected [1e-6, 1e6]");
  growth::AnalysisOptions o;
  if (f.basis != "auto" && f.basis != "wall" && f.basis != "box" && f.basis != "fft") {
    throw InputError("basis: expected one of auto, wall, box, fft, got '" + f.basis + "'");
  }
  if (f.window != "none" && f.window != "hann") {
    throw InputError("window: expected none or hann, got '" + f.window + "'");
  }
  o.auto_basis = f.basis == "auto";
  o.spectrum.basis = f.basis == "fft"   ? spectral::Basis::kWindowFft
                     : f.basis == "box" ? spectral::Basis::kBoxModes
                                        : spectral::Basis::kWallModes;
  o.spectrum.window = f.window == "hann" ? spectral::Window::kHann : spectral::Window::kNone;
  if (o.spectrum.window == spectral::Window::kHann && f.basis != "fft") {
    throw InputError("window 'hann': only with basis 'fft' (the mode bases need no window)");
  }
  o.spectrum.max_mode = f.max_mode;
  o.spectrum.max_mode_name = "max_mode";
  o.max_k_per_m = units::per_mm_to_per_m(f.max_k_per_mm);
  if (f.fit_window) {
    const auto [t0, t1] = *f.fit_window;
    require(std::isfinite(t0) && std::isfinite(t1) && t1 > t0,
            "fit_window: expected (t0, t1) in s with t0 < t1");
    o.fit.window_start_s = t0;
    o.fit.window_end_s = t1;
  }
  o.fit.onset_factor = f.onset_factor;
  o.fit.min_growth_factor = f.min_growth_factor;
  o.fit.max_amplitude_per_wavelength = f.max_amplitude_per_lambda;
  o.fit.subtract_plateau = f.plateau_correction;
  o.eta_fit.eta_ratio = f.eta_ratio;
  o.bed = make_bed(f.rho_heavy, f.rho_light, f.phi, f.g);
  try {
    o.bed.validate_densities();
  } catch (const InputError& e) {
    throw InputError(std::string("rho_heavy/rho_light/phi/g: ") + e.what());
  }
  return o;
}

InterfaceResult analyse_interface(const Array& z_mm,
                                  const Array& x_mm,
                                  const Array& t_s,
                                  double box_width_mm,
                                  bool periodic_x,
                                  const Options& opts) {
  if (z_mm.ndim() != 2) {
    throw InputError("z_mm: expected a 2-D array (frames x columns), got " +
                     std::to_string(z_mm.ndim()) + " dimensions");
  }
  if (x_mm.ndim() != 1 || t_s.ndim() != 1) throw InputError("x_mm, t_s: expected 1-D arrays");
  const auto T = static_cast<std::size_t>(z_mm.shape(0));
  const auto N = static_cast<std::size_t>(z_mm.shape(1));
  if (static_cast<std::size_t>(t_s.size()) != T) {
    throw InputError("t_s: " + std::to_string(t_s.size()) + " times for " + std::to_string(T) +
                     " frames (rows of z_mm)");
  }
  if (static_cast<std::size_t>(x_mm.size()) != N) {
    throw InputError("x_mm: " + std::to_string(x_mm.size()) + " positions for " +
                     std::to_string(N) + " columns of z_mm");
  }
  require(std::isfinite(box_width_mm) && box_width_mm > 0,
          "box_width_mm: expected a width > 0 in mm");
  InterfaceResult r;
  r.options = analysis_options(opts);
  InterfaceHistory h;
  h.box_width_m = units::mm_to_m(box_width_mm);
  h.periodic_x = periodic_x;
  const double* x = x_mm.data();
  const double* t = t_s.data();
  const double* z = z_mm.data();
  for (std::size_t i = 0; i < N; ++i) {
    require(std::isfinite(x[i]), "x_mm: position " + std::to_string(i) + " is not finite");
    require(i == 0 || x[i] > x[i - 1], "x_mm: expected increasing positions");
    h.x_m.push_back(units::mm_to_m(x[i]));
  }
  for (std::size_t j = 0; j < T; ++j) {
    require(std::isfinite(t[j]), "t_s: time " + std::to_string(j) + " is not finite");
    require(j == 0 || t[j] > t[j - 1], "t_s: expected increasing times");
    h.time_s.push_back(t[j]);
  }
  // NaN marks a column without an interface (valid = 0); the analysis interpolates it.
  h.z_m.resize(T * N);
  h.valid.assign(T * N, 1);
  bool any_missing = false;
  for (std::size_t p = 0; p < T * N; ++p) {
    if (std::isnan(z[p])) {
      h.z_m[p] = 0;
      h.valid[p] = 0;
      any_missing = true;
    } else {
      require(std::isfinite(z[p]), "z_mm: expected finite heights (NaN where missing)");
      h.z_m[p] = units::mm_to_m(z[p]);
    }
  }
  if (!any_missing) h.valid.clear();
  {
    py::gil_scoped_release release;
    r.analysis = growth::analyse_interfaces(h, r.options);
  }
  return r;
}

py::object summary_json_text(const InterfaceResult& r) {
  return py::str(results::analysis_summary(r.analysis, r.options).dump());
}

py::dict modes(const InterfaceResult& r) {
  std::vector<double> k, n, ne, onset, onset_e, t0, t1, plateau, a0;
  std::vector<std::int64_t> points;
  py::list status, note;
  for (const auto& f : r.analysis.growth.modes) {
    const bool grew = f.status == growth::ModeStatus::kGrew;
    k.push_back(units::per_m_to_per_mm(f.k_per_m));
    n.push_back(grew ? f.n_per_s : kNaN);
    ne.push_back(grew ? f.n_stderr_per_s : kNaN);
    onset.push_back(grew ? f.onset_s : kNaN);
    onset_e.push_back(grew ? f.onset_stderr_s : kNaN);
    t0.push_back(grew ? f.window_start_s : kNaN);
    t1.push_back(grew ? f.window_end_s : kNaN);
    a0.push_back(grew ? units::m_to_mm(f.a0_m) : kNaN);
    plateau.push_back(units::m_to_mm(f.plateau_m));
    points.push_back(static_cast<std::int64_t>(f.window_points));
    status.append(growth::to_string(f.status));
    note.append(f.note);
  }
  py::dict d;
  d["k_per_mm"] = to_array(k);
  d["status"] = status;
  d["growth_rate_per_s"] = to_array(n);
  d["growth_rate_stderr_per_s"] = to_array(ne);
  d["onset_s"] = to_array(onset);
  d["onset_stderr_s"] = to_array(onset_e);
  d["fit_window_start_s"] = to_array(t0);
  d["fit_window_end_s"] = to_array(t1);
  d["fit_points"] =
      py::array_t<std::int64_t>(static_cast<py::ssize_t>(points.size()), points.data());
  d["a0_mm"] = to_array(a0);
  d["plateau_mm"] = to_array(plateau);
  d["note"] = note;
  return d;
}

py::dict spectra(const InterfaceResult& r) {
  const auto& sp = r.analysis.spectra;
  const std::size_t M = sp.k_per_m.size(), T = sp.time_s.size();
  py::array_t<double> amp({static_cast<py::ssize_t>(M), static_cast<py::ssize_t>(T)});
  double* out = amp.mutable_data();
  for (std::size_t m = 0; m < M; ++m) {
    for (std::size_t j = 0; j < T; ++j) out[m * T + j] = units::m_to_mm(sp.amplitude_m[m][j]);
  }
  std::vector<double> k;
  for (const double v : sp.k_per_m) k.push_back(units::per_m_to_per_mm(v));
  py::dict d;
  d["k_per_mm"] = to_array(k);
  d["time_s"] = to_array(sp.time_s);
  d["amplitude_mm"] = amp;
  d["mean_height_mm"] = to_array(units::m_to_mm(r.analysis.mean_height_m));
  d["basis"] = std::string(spectral::to_string(r.analysis.basis));
  d["description"] = r.analysis.spectrum_description;
  return d;
}

py::dict dispersion(const InterfaceResult& r) {
  std::vector<double> k, n, ne;
  for (const auto& p : r.analysis.dispersion) {
    k.push_back(units::per_m_to_per_mm(p.k_per_m));
    n.push_back(p.n_per_s);
    ne.push_back(p.n_stderr_per_s);
  }
  const auto& th = r.analysis.theory;
  std::vector<double> ck;
  for (const double v : th.curve_k_per_m) ck.push_back(units::per_m_to_per_mm(v));
  py::dict d;
  d["k_per_mm"] = to_array(k);
  d["growth_rate_per_s"] = to_array(n);
  d["growth_rate_stderr_per_s"] = to_array(ne);
  d["curve_k_per_mm"] = to_array(ck);
  d["curve_eq8_fit_per_s"] = to_array(th.curve_eq8_fit_n_per_s);
  d["curve_eq8_eta_from_lambda_per_s"] = to_array(th.curve_eq8_lambda_n_per_s);
  d["curve_chandrasekhar_fit_per_s"] = to_array(th.curve_chandrasekhar_fit_n_per_s);
  d["curve_inviscid_per_s"] = to_array(th.curve_inviscid_n_per_s);
  return d;
}

}  // namespace
}  // namespace fingering::python

PYBIND11_MODULE(_core, m) {
  using namespace fingering;
  using namespace fingering::python;
  m.doc() = "fingering's compiled core (use the package `fingering`; docs/python.md)";
  m.attr("version") = std::string(kVersion);
  // A ValueError: bad input, with the library's one-line message (file, line or keyword named).
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.def("dispersion_curve",
        &dispersion_curve,
        py::arg("model"),
        py::arg("k_per_mm"),
        py::arg("eta_heavy"),
        py::arg("eta_light"),
        py::arg("surface_tension"),
        py::arg("rho_heavy"),
        py::arg("rho_light"),
        py::arg("phi"),
        py::arg("g"));
  m.def("viscosity",
        &viscosity,
        py::arg("lambda_mm"),
        py::arg("eta_ratio"),
        py::arg("rho_heavy"),
        py::arg("rho_light"),
        py::arg("phi"),
        py::arg("g"));
  m.def("yield_estimate",
        &yield_estimate,
        py::arg("pressure_pa"),
        py::arg("lambda_mm"),
        py::arg("mu_s"),
        py::arg("critical"),
        py::arg("rho_heavy"),
        py::arg("rho_light"),
        py::arg("phi"),
        py::arg("g"));
  m.def("correlation", &correlation, py::arg("shear_rate"), py::arg("phi"));
  m.def("lambda_from_eta",
        &lambda_from_eta,
        py::arg("eta_heavy"),
        py::arg("eta_light"),
        py::arg("rho_heavy"),
        py::arg("rho_light"),
        py::arg("phi"),
        py::arg("g"));

  py::class_<Options>(m, "AnalysisOptions")
      .def(py::init<>())
      .def_readwrite("basis", &Options::basis)
      .def_readwrite("window", &Options::window)
      .def_readwrite("max_mode", &Options::max_mode)
      .def_readwrite("max_k_per_mm", &Options::max_k_per_mm)
      .def_readwrite("fit_window", &Options::fit_window)
      .def_readwrite("onset_factor", &Options::onset_factor)
      .def_readwrite("min_growth_factor", &Options::min_growth_factor)
      .def_readwrite("max_amplitude_per_lambda", &Options::max_amplitude_per_lambda)
      .def_readwrite("plateau_correction", &Options::plateau_correction)
      .def_readwrite("rho_heavy", &Options::rho_heavy)
      .def_readwrite("rho_light", &Options::rho_light)
      .def_readwrite("phi", &Options::phi)
      .def_readwrite("g", &Options::g)
      .def_readwrite("eta_ratio", &Options::eta_ratio);

  py::class_<InterfaceResult>(m, "InterfaceResult")
      .def_property_readonly("k_c_per_mm",
                             [](const InterfaceResult& r) {
                               const auto* kc = r.analysis.growth.kc();
                               return number_or_none(kc != nullptr,
                                                     kc ? units::per_m_to_per_mm(kc->k_per_m) : 0);
                             })
      .def_property_readonly("growth_rate_per_s",
                             [](const InterfaceResult& r) {
                               const auto* kc = r.analysis.growth.kc();
                               return number_or_none(kc != nullptr, kc ? kc->n_per_s : 0);
                             })
      .def_property_readonly("growth_rate_stderr_per_s",
                             [](const InterfaceResult& r) {
                               const auto* kc = r.analysis.growth.kc();
                               return number_or_none(kc != nullptr, kc ? kc->n_stderr_per_s : 0);
                             })
      .def_property_readonly("onset_s",
                             [](const InterfaceResult& r) {
                               const auto* kc = r.analysis.growth.kc();
                               return number_or_none(kc != nullptr, kc ? kc->onset_s : 0);
                             })
      .def_property_readonly("modes", &modes)
      .def_property_readonly("spectra", &spectra)
      .def_property_readonly("dispersion", &dispersion)
      .def("summary_json", &summary_json_text);

  m.def("analyse_interface",
        &analyse_interface,
        py::arg("z_mm"),
        py::arg("x_mm"),
        py::arg("t_s"),
        py::arg("box_width_mm"),
        py::arg("periodic_x"),
        py::arg("options"));
}
