"""Gap likelihoods and posteriors of `riskmerge risk posterior` against scipy.

The reference is computed here with scipy.stats (Weibull, Gamma with shape 3.821 and
rate 0.067, Uniform), independently of the Rust code and of statrs: lik = F(a+0.5) -
F(a-0.5), taken as sf(a-0.5) - sf(a+0.5) in the upper tail so it does not cancel.
"""

import csv
import io
import math
import os
import pathlib
import subprocess

import pytest
from scipy import stats
from scipy.special import expit

REPO = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug")) / "riskmerge"

GAPS = [-6.0, -1.0, -0.5, -0.4, 0.0, 0.3, 1.0, 2.5, 5.0, 10.0, 20.0, 37.2, 52.0, 52.6,
        60.0, 100.0, 150.0, 200.0, 300.0]

LEAD = dict(risky=stats.uniform(loc=-4.997, scale=52.100 + 4.997),
            safe=stats.weibull_min(1.610, scale=49.766))
LAG = dict(risky=stats.weibull_min(1.178, scale=15.061),
           safe=stats.gamma(3.821, scale=1.0 / 0.067))


def interval(dist, a, d=0.5):
    lo, hi = a - d, a + d
    if dist.cdf(hi) <= 0.5:
        return dist.cdf(hi) - dist.cdf(lo)
    return dist.sf(lo) - dist.sf(hi)


def run(side, rows, header):
    assert BIN.exists(), f"{BIN} missing: build with `cargo build` or set RISKMERGE_BIN_DIR"
    text = ",".join(header) + "\n" + "".join(",".join(map(repr, r)) + "\n" for r in rows)
    out = subprocess.run([str(BIN), "risk", "posterior", "--side", side, "--input", "-"],
                         input=text, capture_output=True, text=True, check=True)
    return list(csv.DictReader(io.StringIO(out.stdout)))


def close(got, want, tol=1e-9):
    if want == 0.0:
        return got == 0.0
    return abs(got - want) <= tol * abs(want)


def posterior(z, l1, l0, gap):
    if l1 == 0.0 and l0 == 0.0:
        return 1.0 if gap < 0 else expit(z)
    if l1 == 0.0:
        return 0.0
    if l0 == 0.0:
        return 1.0
    return expit(z + math.log(l1) - math.log(l0))


@pytest.mark.parametrize("side", ["lead", "lag"])
def test_likelihoods_and_posterior_match_scipy(side):
    if side == "lead":
        header = ["acce_merge", "remaining_distance", "speed_lead", "acce_lead", "gap_lead"]
        rows = [[0.2, 60.0, 20.0, 0.0, g] for g in GAPS]
        beta = [1.349326, -0.443147, 0.051307, -0.634264, -0.496883, -0.574225]
        xs = [[1.0, r[0], r[1], r[2], r[3], r[4]] for r in rows]
        dists = LEAD
    else:
        header = ["speed_merge", "acce_merge", "speed_lag", "acce_lag", "gap_lag", "remaining_distance"]
        rows = [[6.0, -0.5, 5.5, 0.1, g, 60.0] for g in GAPS]
        beta = [-1.375914, 0.357079, -4.083407, 4.716775, 0.030880, 5.674505, -3.256164]
        # intercept, speed_merge, acce_merge, acce_lag, remaining_distance, speed_dif, gap_lag
        xs = [[1.0, r[0], r[1], r[3], r[5], r[2] - r[0], r[4]] for r in rows]
        dists = LAG
    out = run(side, rows, header)
    assert len(out) == len(GAPS)
    for gap, x, got in zip(GAPS, xs, out):
        z = sum(b * v for b, v in zip(beta, x))
        l1 = interval(dists["risky"], gap)
        l0 = interval(dists["safe"], gap)
        assert close(float(got["prior"]), expit(z)), (side, gap, got["prior"], expit(z))
        assert close(float(got["lik_risky"]), l1), (side, gap, got["lik_risky"], l1)
        assert close(float(got["lik_safe"]), l0), (side, gap, got["lik_safe"], l0)
        want = posterior(z, l1, l0, gap)
        got_p = float(got["posterior"])
        assert 0.0 <= got_p <= 1.0
        assert close(got_p, want) or abs(got_p - want) < 1e-300, (side, gap, got_p, want)


def test_gamma_cdf_values_for_shape_3_821():
    """Spot values of the lag-safe Gamma from scipy, through the CLI's lik_safe at gaps
    where the interval is well inside the support."""
    rows = [[6.0, -0.5, 5.5, 0.1, g, 60.0] for g in (3.0, 57.0, 250.0)]
    out = run("lag", rows, ["speed_merge", "acce_merge", "speed_lag", "acce_lag", "gap_lag", "remaining_distance"])
    g = LAG["safe"]
    for r, got in zip(rows, out):
        a = r[4]
        want = g.cdf(a + 0.5) - g.cdf(a - 0.5) if a < 57 else g.sf(a - 0.5) - g.sf(a + 0.5)
        assert close(float(got["lik_safe"]), want), (a, got["lik_safe"], want)
