"""Replicates of one sweep value combined, by the rules of `fingering ensemble` (lib/ensemble,
docs/user-guide.md "Replicates"): the mean n(k_c) with the standard error of the spread
(s / sqrt(N)), chi^2 of the spread around the inverse-variance weighted mean against the fit
errors with its p-value, and λ_c's mean with the spread's s.e. and the spectrum's resolution
(Δk / sqrt(12), λ² Δk / sqrt(12) in λ) in quadrature. Standard library and numpy only."""
import math

from .results import finite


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
        self.spread_exceeds = False
        res = [r[2] ** 2 * r[3] / math.sqrt(12) for r in rows if finite(r[3]) and r[3] > 0]
        self.lambda_resolution = sum(res) / len(res) if res else float("nan")
        if self.count < 2:
            return
        sd_n = math.sqrt(sum((v - self.n_mean) ** 2 for v in n) / (self.count - 1))
        sd_l = math.sqrt(sum((v - self.lambda_mean) ** 2 for v in lam) / (self.count - 1))
        self.n_se = sd_n / math.sqrt(self.count)
        self.lambda_se = sd_l / math.sqrt(self.count)
        errs = [r[1] for r in rows]
        if all(finite(e) and e > 0 for e in errs):
            w = [1 / e ** 2 for e in errs]
            mean_w = sum(wi * v for wi, v in zip(w, n)) / sum(w)
            self.chi2 = sum((v - mean_w) ** 2 / e ** 2 for v, e in zip(n, errs))
            self.chi2_reduced = self.chi2 / (self.count - 1)
            self.p_value = chi2_p_value(self.chi2, self.count - 1)
            self.spread_exceeds = self.p_value < alpha

    @property
    def lambda_error(self):
        """The spread's s.e. and the resolution in quadrature (either alone when the other is
        missing)."""
        parts = [v for v in (self.lambda_se, self.lambda_resolution) if finite(v)]
        return math.sqrt(sum(v * v for v in parts)) if parts else float("nan")
