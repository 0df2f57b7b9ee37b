"""Statistics without scipy: Student's t (through the regularized incomplete beta function), the paired t-test, and
the gamma distribution of Appendix A."""

import math

import numpy as np

import bestpick


def _betacf(a, b, x):
    """The continued fraction of the incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            return h
    raise bestpick.Error("incomplete beta: the continued fraction did not converge")


def betainc(a, b, x):
    """The regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1]."""
    if not (a > 0 and b > 0 and 0.0 <= x <= 1.0):
        raise bestpick.InputError(f"betainc: expected a, b > 0 and x in [0, 1], got {a}, {b}, {x}")
    if x == 0.0 or x == 1.0:
        return x
    log_front = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _betacf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _betacf(b, a, 1.0 - x) / b


def student_t_two_sided(t, df):
    """``P(|T| >= |t|)`` for Student's t with df degrees of freedom: ``I_{df / (df + t^2)}(df / 2, 1 / 2)``."""
    if not df > 0:
        raise bestpick.InputError(f"student_t_two_sided: expected df > 0, got {df}")
    if math.isinf(t):
        return 0.0
    return betainc(0.5 * df, 0.5, df / (df + t * t))


def paired_t_test(a, b):
    """The paired t-test of H0 "a and b have the same mean": (t, two-sided p, degrees of freedom). With no spread
    in the differences, p is 1 for equal means and 0 otherwise; with fewer than 2 pairs t and p are None."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise bestpick.InputError(f"paired_t_test: expected as many a as b, got {a.size} and {b.size}")
    n = a.size
    if n < 2:
        return None, None, n - 1
    d = a - b
    mean, sd = d.mean(), d.std(ddof=1)
    if sd == 0:
        return (0.0, 1.0, n - 1) if mean == 0 else (math.copysign(math.inf, mean), 0.0, n - 1)
    t = mean / (sd / math.sqrt(n))
    return float(t), float(student_t_two_sided(t, n - 1)), n - 1


def gamma_sigma(mean, alpha=2.0):
    """sigma of the gamma distribution of shape alpha with this mean (Appendix A: mu = alpha beta,
    sigma^2 = alpha beta^2, so sigma = mu / sqrt(alpha)). With alpha = 2 it reproduces every sigma of Table 4.8
    from its means (6.1 / sqrt 2 = 4.3, 56.1 / sqrt 2 = 39.7, ...)."""
    return float(mean) / math.sqrt(alpha)


def gamma_pdf(y, mean, alpha=2.0):
    """The gamma density of shape alpha and mean `mean` (beta = mean / alpha) at y >= 0."""
    y = np.asarray(y, dtype=float)
    if mean <= 0:
        return np.zeros_like(y)
    beta = mean / alpha
    out = np.where(y >= 0, np.power(np.maximum(y, 0), alpha - 1) * np.exp(-np.maximum(y, 0) / beta), 0.0)
    return out / (beta**alpha * math.gamma(alpha))


def format_p(p):
    if p is None:
        return "n/a"
    return "0" if p == 0 else f"{p:.3g}"
