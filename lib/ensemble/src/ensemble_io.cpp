// Replicates read from results files; the ensemble JSON (docs/formats.md, "ensemble.json").
#include "fingering/ensemble/ensemble_io.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/version.hpp"
#include "fingering/h5/h5.hpp"

namespace fingering::ensemble {
namespace {

std::vector<double> read_doubles(const h5::Object& group, const std::string& name) {
  const h5::Object ds = group.open_dataset(name);
  const std::vector<hsize_t> dims = ds.dims();
  if (dims.size() != 1) ds.fail("expected a one-dimensional dataset");
  std::vector<double> v(static_cast<std::size_t>(dims[0]));
  if (!v.empty()) ds.read(H5T_NATIVE_DOUBLE, v.data());
  return v;
}

nlohmann::json number_or_null(double v, double scale = 1.0) {
  return std::isfinite(v) ? nlohmann::json(v * scale) : nlohmann::json(nullptr);
}

nlohmann::json spread_json(const Spread& s, double scale) {
  return {{"count", s.count},
          {"mean", number_or_null(s.mean, scale)},
          {"sd", number_or_null(s.sd, scale)},
          {"stderr", number_or_null(s.se, scale)},
          {"t95", number_or_null(s.t95)},
          {"half_width_95", number_or_null(s.half_width_95, scale)}};
}

/// /growth/status (docs/formats.md) names each mode's fate as text; a file whose status is of
/// another type or length was not written by images or dumps, so its numbers are not trusted
/// either (an integer status went through with exit 0).
void check_status(const h5::Object& g, std::size_t modes) {
  if (!g.has("status")) g.fail("no dataset 'status' (one text per mode) in");
  const h5::Object ds = g.open_dataset("status");
  const h5::Handle type(H5Dget_type(ds.id()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING)
    ds.fail("expected text (grew, no growth, ...) in");
  const std::vector<hsize_t> dims = ds.dims();
  if (dims.size() != 1 || dims[0] != modes)
    ds.fail("expected one text per mode of k_per_mm (" + std::to_string(modes) + ") in");
}

}  // namespace

Replicate read_replicate(const std::filesystem::path& results_h5) {
  const std::string p = results_h5.string();
  // By its type first: a FIFO was reported as missing, and a read of one would block.
  require_regular_file(results_h5, "a results.h5 file of images or dumps");
  h5::init();
  if (H5Fis_hdf5(p.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(p + ": not an HDF5 file (expected results.h5 of images or dumps)");
  }
  const h5::InputFile file(results_h5);
  const h5::Object root = file.root();
  const std::optional<std::string> format = root.read_string_attr("format");
  if (!format || *format != "fingering-results") {
    throw InputError(p + ": not a fingering results file (root attribute 'format')");
  }
  const std::string kind = root.read_string_attr("kind").value_or("");
  if (!root.has("growth")) {
    throw InputError(p + ": a " + (kind.empty() ? std::string("results") : kind) +
                     " file without /growth (expected results of images or dumps)");
  }
  const h5::Object g = root.open_group("growth");
  std::int64_t kc = -1;
  if (!g.has_attr("kc_index")) g.fail("attribute kc_index is missing in");
  g.read_attr("kc_index", H5T_NATIVE_INT64, &kc);
  const std::vector<double> k = read_doubles(g, "k_per_mm");
  check_status(g, k.size());
  Replicate r;
  r.name = p;
  if (kc < 0) {
    r.note = "no mode grew";
    return r;
  }
  const auto i = static_cast<std::size_t>(kc);
  if (i >= k.size()) g.fail("kc_index beyond k_per_mm in");
  const std::vector<double> n = read_doubles(g, "growth_rate_per_s");
  const std::vector<double> ne = read_doubles(g, "growth_rate_stderr_per_s");
  const std::vector<double> onset = read_doubles(g, "onset_s");
  const std::vector<double> onset_e = read_doubles(g, "onset_stderr_s");
  if (n.size() != k.size() || ne.size() != k.size() || onset.size() != k.size() ||
      onset_e.size() != k.size()) {
    g.fail("datasets of different lengths in");
  }
  r.grew = std::isfinite(n[i]);
  if (!r.grew) {
    r.note = "k_c has no growth rate";
    return r;
  }
  r.k_c_per_m = k[i] * 1e3;
  r.n_per_s = n[i];
  r.n_stderr_per_s = ne[i];
  r.onset_s = onset[i];
  r.onset_stderr_s = onset_e[i];
  // The resolution at k_c: the spacing to the neighbouring modes (uniform for both bases).
  if (k.size() >= 2) {
    const std::size_t j = i + 1 < k.size() ? i + 1 : i - 1;
    r.mode_spacing_per_m = std::abs(k[j] - k[i]) * 1e3;
  }
  return r;
}

std::string ensemble_json(const Ensemble& e,
                          const std::vector<Replicate>& replicates,
                          const std::vector<std::string>& command_line) {
  using nlohmann::json;
  json j;
  j["format"] = "fingering-ensemble";
  j["version"] = 1;
  j["toolkit_version"] = kVersion;
  j["command_line"] = command_line;
  j["units"] = {{"k", "cycles per mm"}, {"lambda", "mm"}, {"n", "1/s"}, {"time", "s"}};
  j["replicates"] = e.replicates;
  j["replicates_with_growth"] = e.n.count;
  j["without_growth"] = e.without_growth;
  j["growth_rate_per_s"] = spread_json(e.n, 1.0);
  j["growth_rate_weighted_mean_per_s"] = number_or_null(e.n_weighted_mean_per_s);
  j["growth_rate_weighted_stderr_per_s"] = number_or_null(e.n_weighted_stderr_per_s);
  j["chi2"] = number_or_null(e.chi2);
  j["chi2_dof"] = e.dof;
  j["chi2_reduced"] = number_or_null(e.chi2_reduced);
  j["chi2_p_value"] = number_or_null(e.p_value);
  j["alpha"] = e.alpha;
  j["spread_exceeds_fit_errors"] = e.spread_exceeds_fit_errors;
  json dist = json::array();
  for (const KcCount& c : e.k_c_distribution) {
    dist.push_back({{"k_per_mm", c.k_per_m / 1e3}, {"count", c.count}});
  }
  j["k_c_distribution"] = dist;
  j["k_c_per_mm"] = spread_json(e.k_c, 1e-3);
  j["lambda_c_mm"] = spread_json(e.lambda_c, 1e3);
  j["lambda_c_resolution_mm"] = number_or_null(e.lambda_c_resolution_m, 1e3);
  j["lambda_c_error_mm"] = number_or_null(e.lambda_c_error_m, 1e3);
  j["onset_s"] = spread_json(e.onset, 1.0);
  j["note"] = e.note;
  json reps = json::array();
  for (const Replicate& r : replicates) {
    reps.push_back({{"file", r.name},
                    {"grew", r.grew},
                    {"k_c_per_mm", number_or_null(r.k_c_per_m, 1e-3)},
                    {"lambda_c_mm", number_or_null(r.grew ? 1.0 / r.k_c_per_m : kNaN, 1e3)},
                    {"growth_rate_per_s", number_or_null(r.n_per_s)},
                    {"growth_rate_stderr_per_s", number_or_null(r.n_stderr_per_s)},
                    {"onset_s", number_or_null(r.onset_s)},
                    {"onset_stderr_s", number_or_null(r.onset_stderr_s)},
                    {"note", r.note}});
  }
  j["replicate_results"] = reps;
  return j.dump(1) + "\n";
}

}  // namespace fingering::ensemble
