#pragma once
// Replicate runs of one system (other seeds, other experiments) combined into the system's
// numbers (docs/user-guide.md, "Replicates"). One run's fit error is right for that realisation;
// the physicist comparing with the paper needs the spread over realisations:
//  * n(k_c): the plain mean over the replicates that grew, with the standard error of their
//    spread, s / sqrt(N) (s the sample standard deviation): the ensemble error; the 95 %
//    interval is mean +- t s / sqrt(N) with t the Student-t quantile t_{N-1}(0.975) (12.7 for
//    N = 2, 2.26 for N = 10): +-2 s.e. covers only 92.4 % at N = 10 and 70 % at N = 2, since s
//    is itself estimated from N values;
//  * chi^2 = sum_i (n_i - n_w)^2 / sigma_i^2 around the inverse-variance weighted mean n_w, with
//    N - 1 degrees of freedom and its p-value P(chi^2_{N-1} >= chi^2): a small p says the spread
//    exceeds what the fit errors sigma_i explain (realisations differ, not only their noise);
//  * the k_c distribution (how many replicates chose each k_c), the mean k_c and its spread;
//  * lambda_c = 1 / k_c per replicate: its mean, the spread's s.e., and the spectrum's resolution
//    (k_c is one of a discrete set of modes, known to +- dk/2, uniform: sigma_k = dk / sqrt(12),
//    sigma_lambda = lambda^2 sigma_k), which averaging does not remove; the quoted error is both
//    in quadrature;
//  * the onset of the k_c mode: mean and the spread's s.e.
// SI units. A replicate in which no mode grew counts in `replicates` and is named, never a
// point at n = 0.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace fingering::ensemble {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One run's headline numbers (read from a results file by ensemble_io.hpp).
struct Replicate {
  std::string name;                  ///< the file, for messages and the JSON
  bool grew = false;                 ///< a k_c was found
  double k_c_per_m = kNaN;           ///< cycles per metre
  double n_per_s = kNaN;             ///< n(k_c)
  double n_stderr_per_s = kNaN;      ///< the fit's standard error
  double mode_spacing_per_m = kNaN;  ///< dk of the spectrum at k_c (its resolution)
  double onset_s = kNaN, onset_stderr_s = kNaN;
  std::string note;  ///< why no mode grew, when so
};

/// Mean over replicates with the standard error of their spread.
struct Spread {
  std::size_t count = 0;
  double mean = kNaN;
  double sd = kNaN;  ///< sample standard deviation (N - 1); NaN for N < 2
  double se = kNaN;  ///< standard error of the mean: sd / sqrt(N)
  /// Student-t quantile t_{N-1}(0.975): the factor that makes mean +- t95 se a 95 % interval
  /// (NaN for N < 2; 1.96 as N grows).
  double t95 = kNaN;
  double half_width_95 = kNaN;  ///< t95 * se
};

struct KcCount {
  double k_per_m = 0;
  std::size_t count = 0;
};

struct Ensemble {
  std::size_t replicates = 0;               ///< all inputs
  std::vector<std::string> without_growth;  ///< names of those in which no mode grew
  Spread n;                                 ///< n(k_c), 1/s
  double n_weighted_mean_per_s = kNaN;      ///< inverse-variance weighted mean
  double n_weighted_stderr_per_s = kNaN;    ///< 1 / sqrt(sum 1/sigma_i^2): the fit errors alone
  double chi2 = kNaN;
  std::size_t dof = 0;  ///< N - 1
  double chi2_reduced = kNaN;
  double p_value = kNaN;                   ///< P(chi^2_dof >= chi2)
  bool spread_exceeds_fit_errors = false;  ///< p_value < alpha
  double alpha = 0.05;
  std::vector<KcCount> k_c_distribution;  ///< ascending k, k_c equal to 1e-9 relative merged
  Spread k_c;                             ///< 1/m
  Spread lambda_c;                        ///< m
  double lambda_c_resolution_m = kNaN;    ///< mean of lambda^2 dk / sqrt(12)
  double lambda_c_error_m = kNaN;         ///< se and resolution in quadrature
  Spread onset;                           ///< s
  std::string note;                       ///< one plain sentence on the result
};

/// Mean, sample sd, sd / sqrt(N) and the 95 % half-width t_{N-1}(0.975) sd / sqrt(N) (NaN sd,
/// s.e. and half-width for fewer than 2 values).
Spread spread_of(const std::vector<double>& values);

/// t_dof(0.975), the two-sided 95 % Student-t quantile; NaN for dof 0.
double student_t95(std::size_t dof);

/// P(chi^2_dof >= chi2): the regularised upper incomplete gamma Q(dof / 2, chi2 / 2).
/// NaN for dof 0 or a negative or non-finite chi2.
double chi2_p_value(double chi2, std::size_t dof);

/// Combines the replicates (any number; the statistics need 2 that grew, else they are NaN and
/// the note says so). `alpha`: the level below which the spread exceeds the fit errors.
Ensemble combine(const std::vector<Replicate>& replicates, double alpha = 0.05);

}  // namespace fingering::ensemble
