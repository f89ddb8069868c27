"""log of the upper incomplete gamma function Gamma(s, x) for any real s and x > 0.

scipy's gammaincc needs s > 0, but the truncated power law's normaliser
Gamma(1 - alpha, lambda x_min) has s = 1 - alpha < 0.  We use
- x > 1: the Legendre continued fraction (modified Lentz), valid for all s:
      Gamma(s, x) = e^-x x^s / (x + 1 - s - 1(1 - s)/(x + 3 - s - 2(2 - s)/(x + 5 - s - ...)));
- x <= 1, s > 0: scipy (gammaincc * Gamma);  s = 0: E1(x);
- x <= 1, s < 0: the recurrence Gamma(s, x) = (x^s e^-x - Gamma(s + 1, x)) / (-s),
  upward until s + k >= 0; both terms are positive and for x <= 1 the first
  dominates, so there is no cancellation.
"""

from __future__ import annotations

import math

from scipy import special

CF_TOL = 1e-15
CF_MAX = 10000
TINY = 1e-300


def _log_cf(s: float, x: float) -> float:
    """log of the continued-fraction factor CF, Gamma(s, x) = e^-x x^s CF."""
    b = x + 1.0 - s
    c = 1.0 / TINY
    d = 1.0 / b
    h = d
    for i in range(1, CF_MAX):
        an = -i * (i - s)
        b += 2.0
        d = an * d + b
        d = TINY if abs(d) < TINY else d
        c = b + an / c
        c = TINY if abs(c) < TINY else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < CF_TOL:
            return math.log(h)
    raise ArithmeticError(f"incomplete gamma continued fraction did not converge (s={s}, x={x})")


def _small_x(s: float, x: float) -> float:
    if s > 0:
        return special.gammaincc(s, x) * special.gamma(s)
    if s == 0:
        return special.exp1(x)
    return (x**s * math.exp(-x) - _small_x(s + 1.0, x)) / (-s)


def log_upper_gamma(s: float, x: float) -> float:
    """log Gamma(s, x), x > 0, any real s."""
    if not x > 0:
        raise ValueError(f"upper incomplete gamma needs x > 0 (got {x})")
    if x > 1.0:
        return -x + s * math.log(x) + _log_cf(s, x)
    return math.log(_small_x(s, x))
