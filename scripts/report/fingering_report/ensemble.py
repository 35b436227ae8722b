"""Replicates of one sweep value combined, by the rules of `fingering ensemble` (lib/ensemble,
docs/user-guide.md "Replicates"): the mean n(k_c) with the standard error of the spread
(s / sqrt(N)) and its 95 % interval's half-width t_{N-1}(0.975) s / sqrt(N) (`t95`,
`half_width_95` in ensemble.json: with s estimated from few replicates ± 2 s.e. covers only
70 % for N = 2), chi^2 of the spread around the inverse-variance weighted mean against the fit
errors with its p-value, and λ_c's mean with the spread's s.e. and the spectrum's resolution
(Δk / sqrt(12), λ² Δk / sqrt(12) in λ) in quadrature. Standard library and numpy only."""
import math

from .results import finite


def _betacf(a, b, x):
    """The continued fraction of the regularised incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (tiny if abs(d) < tiny else d)
    h = d
    for m in range(1, 1000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (tiny if abs(d) < tiny else d)
        c = 1.0 + aa / c
        c = tiny if abs(c) < tiny else c
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (tiny if abs(d) < tiny else d)
        c = 1.0 + aa / c
        c = tiny if abs(c) < tiny else c
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-16:
            break
    return h


def _beta_inc(a, b, x):
    """I_x(a, b), the regularised incomplete beta function."""
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1) / (a + b + 2):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def student_t95(dof):
    """t_dof(0.975), the Student-t quantile that makes mean ± t95 s.e. a 95 % interval (as
    lib/ensemble's student_t95: 12.706 for 1 degree of freedom, 4.303 for 2, 2.262 for 9); NaN
    for dof < 1. Solved by bisection on P(T > t) = I_{dof/(dof+t²)}(dof/2, 1/2) / 2 = 0.025."""
    if dof < 1:
        return float("nan")
    v = float(dof)
    lo, hi = 0.0, 1.0
    while 0.5 * _beta_inc(0.5 * v, 0.5, v / (v + hi * hi)) > 0.025:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if 0.5 * _beta_inc(0.5 * v, 0.5, v / (v + mid * mid)) > 0.025:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * hi:
            break
    return 0.5 * (lo + hi)


def chi2_p_value(chi2, dof):
    """P(chi^2_dof >= chi2) = Q(dof / 2, chi2 / 2) (series below a + 1, continued fraction above)."""
    if dof <= 0 or not finite(chi2) or chi2 < 0:
        return float("nan")
    a, x = 0.5 * dof, 0.5 * chi2
    if x == 0:
        return 1.0
    log_pre = -x + a * math.log(x) - math.lgamma(a)
    if x < a + 1:
        term = total = 1.0 / a
        for i in range(1, 1000):
            term *= x / (a + i)
            total += term
            if abs(term) < abs(total) * 1e-16:
                break
        return min(max(1.0 - total * math.exp(log_pre), 0.0), 1.0)
    tiny = 1e-300
    b, c, d = x + 1 - a, 1 / tiny, 1 / (x + 1 - a)
    h = d
    for i in range(1, 1000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1 / d
        h *= d * c
        if abs(d * c - 1) < 1e-16:
            break
    return min(max(math.exp(log_pre) * h, 0.0), 1.0)


class Group:
    """The replicates (results with a k_c) of one sweep value.

    rows: [(n, n_err, lambda_mm, dk_per_mm)] with dk the spectrum's mode spacing at k_c."""

    def __init__(self, rows, alpha=0.05):
        self.count = len(rows)
        n = [r[0] for r in rows]
        lam = [r[2] for r in rows]
        self.n_mean = sum(n) / len(n)
        self.lambda_mean = sum(lam) / len(lam)
        self.n_se = self.lambda_se = self.chi2 = self.chi2_reduced = self.p_value = float("nan")
        self.t95 = self.n_half_width_95 = self.lambda_half_width_95 = float("nan")
        self.spread_exceeds = False
        res = [r[2] ** 2 * r[3] / math.sqrt(12) for r in rows if finite(r[3]) and r[3] > 0]
        self.lambda_resolution = sum(res) / len(res) if res else float("nan")
        if self.count < 2:
            return
        sd_n = math.sqrt(sum((v - self.n_mean) ** 2 for v in n) / (self.count - 1))
        sd_l = math.sqrt(sum((v - self.lambda_mean) ** 2 for v in lam) / (self.count - 1))
        self.n_se = sd_n / math.sqrt(self.count)
        self.lambda_se = sd_l / math.sqrt(self.count)
        self.t95 = student_t95(self.count - 1)
        self.n_half_width_95 = self.t95 * self.n_se
        self.lambda_half_width_95 = self.t95 * self.lambda_se
        errs = [r[1] for r in rows]
        if all(finite(e) and e > 0 for e in errs):
            w = [1 / e ** 2 for e in errs]
            mean_w = sum(wi * v for wi, v in zip(w, n)) / sum(w)
            self.chi2 = sum((v - mean_w) ** 2 / e ** 2 for v, e in zip(n, errs))
            self.chi2_reduced = self.chi2 / (self.count - 1)
            self.p_value = chi2_p_value(self.chi2, self.count - 1)
            self.spread_exceeds = self.p_value < alpha

    def use_ensemble_json(self, e):
        """Take the spread's numbers from `fingering ensemble`'s output (a parsed ensemble.json of
        the same replicates) where it has them, so that the figure and the CLI quote one set of
        numbers; the values it lacks (null) stay those computed here."""
        def take(obj, key, scale=1.0):
            v = (obj or {}).get(key)
            return float(v) * scale if isinstance(v, (int, float)) and finite(v) else None
        n, lam = e.get("growth_rate_per_s") or {}, e.get("lambda_c_mm") or {}
        for attr, obj, key in (("n_mean", n, "mean"), ("n_se", n, "stderr"), ("t95", n, "t95"),
                               ("n_half_width_95", n, "half_width_95"),
                               ("lambda_mean", lam, "mean"), ("lambda_se", lam, "stderr"),
                               ("lambda_half_width_95", lam, "half_width_95"),
                               ("lambda_resolution", e, "lambda_c_resolution_mm"),
                               ("chi2", e, "chi2"), ("chi2_reduced", e, "chi2_reduced"),
                               ("p_value", e, "chi2_p_value")):
            v = take(obj, key)
            if v is not None:
                setattr(self, attr, v)
        if isinstance(e.get("spread_exceeds_fit_errors"), bool):
            self.spread_exceeds = e["spread_exceeds_fit_errors"]
        return self

    @property
    def lambda_error(self):
        """The spread's s.e. and the resolution in quadrature (either alone when the other is
        missing)."""
        parts = [v for v in (self.lambda_se, self.lambda_resolution) if finite(v)]
        return math.sqrt(sum(v * v for v in parts)) if parts else float("nan")

