#!/usr/bin/env python3
"""deploy/campaign/campaign_table.py's statistics against known values: Student's t two-sided p values
(tables: t 2.228 at 10 df and 12.706 at 1 df are p 0.05; t 2.0 at 10 df is 0.0734), the normal
limit, a brute-force integral of the t density at a fractional df, and the Welch-Satterthwaite
degrees of freedom computed by hand."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "deploy", "campaign"))
import campaign_table as ct  # noqa: E402


def close(a, b, tol):
    assert abs(a - b) <= tol, (a, b)


close(ct.t_p_two_sided(2.228, 10), 0.05, 1e-4)
close(ct.t_p_two_sided(12.706, 1), 0.05, 1e-4)
close(ct.t_p_two_sided(2.0, 10), 0.073388, 1e-5)
close(ct.t_p_two_sided(1.959964, 1e7), 0.05, 1e-5)
close(ct.t_p_two_sided(0.0, 7.3), 1.0, 1e-12)
close(ct.t_p_two_sided(-2.0, 10), ct.t_p_two_sided(2.0, 10), 1e-15)
# A fractional df, as Welch's gives: the density integrated by the midpoint rule.
df, t = 5.52, 1.7
dens = lambda x: math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi) \
    * (1 + x * x / df) ** (-(df + 1) / 2)
n = 200000
h = (200.0 - t) / n
tail = sum(dens(t + (k + 0.5) * h) for k in range(n)) * h
close(ct.t_p_two_sided(t, df), 2 * tail, 1e-6)
# Welch-Satterthwaite: variances 5/3 and 10 over 4 and 5 seeds.
va, vb = (5 / 3) / 4, 10 / 5
close(ct.welch_df([1, 2, 3, 4], [2, 4, 6, 8, 10]), (va + vb) ** 2 / (va * va / 3 + vb * vb / 4), 1e-12)
assert math.isnan(ct.welch_df([1.0], [2.0, 3.0]))
print("campaign statistics: 11 passed, 0 failed")
