"""Cross-checks of `riskmerge fit` (crate riskmerge_calib) against statsmodels and scipy.

- `fit logit` vs statsmodels GLM(Binomial): estimates, standard errors, z, p, null and
  residual deviance, AIC, degrees of freedom, to 1e-6 relative, on synthetic data sets.
- `fit glmm` vs an independent Laplace-approximation ML fit written here with numpy/scipy
  (statsmodels' BinomialBayesMixedGLM is variational Bayes, not Laplace ML, so it is not a
  reference): logLik, fixed effects, their standard errors and the random-intercept SD.
- `fit gaps` vs scipy.stats `fit` (floc=0 for Weibull, gamma, lognormal) for all five
  families on samples generated here with fixed seeds.

The binary is found at $RISKMERGE_BIN_DIR, then $CARGO_TARGET_DIR/debug, then
<repo>/target/debug; a missing binary is a failure, not a skip.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import statsmodels.api as sm
from scipy import optimize, special, stats

REPO = Path(__file__).resolve().parents[2]
BIN_NAME = 'riskmerge'


def binary() -> Path:
    candidates = []
    if os.environ.get('RISKMERGE_BIN_DIR'):
        candidates.append(Path(os.environ['RISKMERGE_BIN_DIR']) / BIN_NAME)
    if os.environ.get('CARGO_TARGET_DIR'):
        candidates.append(Path(os.environ['CARGO_TARGET_DIR']) / 'debug' / BIN_NAME)
    candidates.append(REPO / 'target' / 'debug' / BIN_NAME)
    for path in candidates:
        if path.is_file():
            return path
    pytest.fail(f'{BIN_NAME} not found (looked at {", ".join(map(str, candidates))}); run cargo build')


def fit(*args: str) -> dict:
    out = subprocess.run([str(binary()), 'fit', *args, '--format', 'json'], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> Path:
    names = list(columns)
    rows = zip(*(columns[n] for n in names))
    with path.open('w') as f:
        f.write(','.join(names) + '\n')
        for r in rows:
            f.write(','.join(repr(float(v)) if isinstance(v, (float, np.floating)) else str(v) for v in r) + '\n')
    return path


def rel_close(a: float, b: float, rtol: float) -> bool:
    return abs(a - b) <= rtol * max(abs(b), 1e-300)


# ---------------------------------------------------------------------------------------
# Logistic regression


def logit_data(seed: int, n: int, beta: list[float]) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    speed = rng.normal(20.0, 4.0, n)
    accel = rng.normal(0.0, 1.0, n)
    lane = rng.integers(0, 2, n)
    eta = beta[0] + beta[1] * speed + beta[2] * accel + beta[3] * lane
    y = (rng.uniform(size=n) < special.expit(eta)).astype(int)
    return {'risk': y, 'speed': speed, 'accel': accel, 'lane': lane}


@pytest.mark.parametrize('seed,n,beta', [
    (1, 300, [2.0, -0.12, 0.5, 0.8]),
    (2, 1000, [-1.0, 0.05, -1.2, 0.3]),
    (3, 2500, [0.5, -0.03, 0.9, -0.6]),
])
def test_logit_matches_statsmodels(tmp_path, seed, n, beta):
    cols = logit_data(seed, n, beta)
    csv = write_csv(tmp_path / 'logit.csv', cols)
    ours = fit('logit', '--input', str(csv), '--response', 'risk', '--terms', 'speed,accel,lane')
    assert ours['status'] == 'converged'
    X = sm.add_constant(np.column_stack([cols['speed'], cols['accel'], cols['lane']]))
    ref = sm.GLM(cols['risk'], X, family=sm.families.Binomial()).fit(tol=1e-12, maxiter=100)
    terms = ['(Intercept)', 'speed', 'accel', 'lane']
    for j, c in enumerate(ours['coefficients']):
        assert c['term'] == terms[j]
        assert rel_close(c['estimate'], ref.params[j], 1e-6), (c, ref.params[j])
        assert rel_close(c['std_error'], ref.bse[j], 1e-6), (c, ref.bse[j])
        assert rel_close(c['z'], ref.tvalues[j], 1e-6)
        # p = 2Φ(−|z|): its relative error is about z²·(relative error of z).
        assert rel_close(c['p'], ref.pvalues[j], 1e-6 * max(1.0, c['z'] ** 2))
    assert rel_close(ours['null_deviance'], ref.null_deviance, 1e-6)
    assert rel_close(ours['residual_deviance'], ref.deviance, 1e-6)
    assert rel_close(ours['aic'], ref.aic, 1e-6)
    assert ours['df_null'] == n - 1 and ours['df_residual'] == int(ref.df_resid)
    q = np.percentile(ref.resid_deviance, [0, 25, 50, 75, 100])  # R's type 7 quantiles
    r = ours['deviance_residuals']
    assert np.allclose([r['min'], r['q1'], r['median'], r['q3'], r['max']], q, rtol=1e-6, atol=1e-9)
    assert 3 <= ours['iterations'] <= 25


def test_logit_recovers_known_coefficients(tmp_path):
    beta = [1.0, -0.08, 0.7, -0.5]
    cols = logit_data(11, 20000, beta)
    csv = write_csv(tmp_path / 'big.csv', cols)
    ours = fit('logit', '--input', str(csv), '--response', 'risk', '--terms', 'speed,accel,lane')
    for c, b in zip(ours['coefficients'], beta):
        assert abs(c['estimate'] - b) < 4 * c['std_error'], (c, b)


def test_logit_separation_is_a_status(tmp_path):
    x = np.arange(20.0)
    y = (x > 9.5).astype(int)
    csv = write_csv(tmp_path / 'sep.csv', {'y': y, 'x': x})
    ours = fit('logit', '--input', str(csv), '--response', 'y', '--terms', 'x')
    assert ours['status'] == 'complete_separation'
    assert ours['coefficients'] is None and ours['aic'] is None
    assert ours['separation']['direction'][1] > 0
    # Quasi-complete: x = 9 appears twice, once per class; all other rows are separated.
    xq = np.append(x, 9.0)
    yq = np.append((x > 8.5).astype(int), 0)
    csv = write_csv(tmp_path / 'quasi.csv', {'y': yq, 'x': xq})
    assert fit('logit', '--input', str(csv), '--response', 'y', '--terms', 'x')['status'] == 'quasi_complete_separation'
    # Overlap: swapping two rows across the boundary gives a finite MLE.
    y[12], y[3] = 0, 1
    csv = write_csv(tmp_path / 'mixed.csv', {'y': y, 'x': x})
    assert fit('logit', '--input', str(csv), '--response', 'y', '--terms', 'x')['status'] == 'converged'


def test_holdout_is_stratified(tmp_path):
    cols = logit_data(5, 500, [2.0, -0.12, 0.5, 0.8])
    csv = write_csv(tmp_path / 'ho.csv', cols)
    ours = fit('logit', '--input', str(csv), '--response', 'risk', '--terms', 'speed,accel,lane',
               '--holdout', '0.2', '--seed', '9')
    h = ours['holdout']
    c = h['confusion']
    n1 = int(cols['risk'].sum())
    n0 = len(cols['risk']) - n1
    assert c['tn'] + c['fp'] == round(0.2 * n0) and c['fn'] + c['tp'] == round(0.2 * n1)
    assert h['n_train'] + h['n_test'] == 500
    m = h['metrics']
    assert m['recall'] == pytest.approx(c['tp'] / (c['tp'] + c['fn']))
    assert m['fp_rate'] == pytest.approx(c['fp'] / (c['fp'] + c['tn']))


# ---------------------------------------------------------------------------------------
# GLMM: an independent Laplace ML fit


def laplace_loglik(theta: np.ndarray, X: np.ndarray, y: np.ndarray, g: np.ndarray, ng: int) -> float:
    """Laplace approximation of the random-intercept logistic log-likelihood at
    theta = (beta, log sigma); modes by vectorised Newton over all groups at once."""
    beta, sigma2 = theta[:-1], np.exp(2 * theta[-1])
    off = X @ beta
    b = np.zeros(ng)
    for _ in range(100):
        p = special.expit(off + b[g])
        grad = np.bincount(g, y - p, ng) - b / sigma2
        hess = np.bincount(g, p * (1 - p), ng) + 1 / sigma2
        step = grad / hess
        b += step
        if np.max(np.abs(step)) < 1e-13:
            break
    eta = off + b[g]
    ll = np.bincount(g, y * eta - np.logaddexp(0, eta), ng)
    w = np.bincount(g, special.expit(eta) * (1 - special.expit(eta)), ng)
    return float(np.sum(ll - b ** 2 / (2 * sigma2) - 0.5 * np.log1p(sigma2 * w)))


def numeric_hessian(f, x: np.ndarray, h: float = 1e-4) -> np.ndarray:
    k = len(x)
    H = np.zeros((k, k))
    for i in range(k):
        for j in range(k):
            ei = np.eye(k)[i] * h
            ej = np.eye(k)[j] * h
            H[i, j] = (f(x + ei + ej) - f(x + ei - ej) - f(x - ei + ej) + f(x - ei - ej)) / (4 * h * h)
    return H


@pytest.mark.parametrize('seed,sigma', [(21, 1.0), (22, 2.5)])
def test_glmm_matches_an_independent_laplace_fit(tmp_path, seed, sigma):
    rng = np.random.default_rng(seed)
    ng, per = 50, 25
    g = np.repeat(np.arange(ng), per)
    gap = rng.uniform(0, 30, ng * per)
    acc = rng.normal(0, 1, ng * per)
    beta = np.array([1.0, -0.12, 0.8])
    u = rng.normal(0, sigma, ng)
    y = (rng.uniform(size=ng * per) < special.expit(beta[0] + beta[1] * gap + beta[2] * acc + u[g])).astype(int)
    ids = np.array([f'veh{i}' for i in g])
    csv = write_csv(tmp_path / 'glmm.csv', {'conflict': y, 'Gap_lag': gap, 'Acce_lag': acc, 'VehicleID': ids})
    ours = fit('glmm', '--input', str(csv), '--response', 'conflict', '--terms', 'Gap_lag,Acce_lag',
               '--group', 'VehicleID')
    assert ours['status'] == 'converged', ours['message']

    X = np.column_stack([np.ones(ng * per), gap, acc])
    negll = lambda t: -laplace_loglik(t, X, y, g, ng)  # noqa: E731
    start = np.zeros(4)
    res = optimize.minimize(negll, start, method='BFGS', options={'gtol': 1e-9, 'maxiter': 2000})
    res = optimize.minimize(negll, res.x, method='Nelder-Mead',
                            options={'xatol': 1e-10, 'fatol': 1e-12, 'maxiter': 20000, 'maxfev': 40000})
    ref_ll = -res.fun
    assert ours['log_lik'] == pytest.approx(ref_ll, abs=1e-7)
    assert ours['log_lik'] >= ref_ll - 1e-7  # ours is at least as high
    cov = np.linalg.inv(numeric_hessian(negll, res.x))
    for j, c in enumerate(ours['fixed_effects']):
        assert c['estimate'] == pytest.approx(res.x[j], rel=1e-5)
        assert c['std_error'] == pytest.approx(np.sqrt(cov[j, j]), rel=1e-4)
    assert ours['random_intercept_sd'] == pytest.approx(np.exp(res.x[-1]), rel=1e-5)
    n = ng * per
    assert ours['aic'] == pytest.approx(-2 * ref_ll + 8, abs=1e-5)
    assert ours['bic'] == pytest.approx(-2 * ref_ll + 4 * np.log(n), abs=1e-5)
    assert ours['n_obs'] == n and ours['n_groups'] == ng and ours['df_resid'] == n - 4
    # And the simulation truth lies within 4 standard errors.
    for c, b in zip(ours['fixed_effects'], beta):
        assert abs(c['estimate'] - b) < 4 * c['std_error']


# ---------------------------------------------------------------------------------------
# Distribution MLE vs scipy


def tight(func, x0, args=(), disp=0):
    return optimize.fmin(func, x0, args=args, xtol=1e-13, ftol=1e-15, maxiter=20000, maxfun=40000, disp=0)


def scipy_fits(x: np.ndarray) -> dict[str, tuple[dict, float] | None]:
    """(parameters in R's names, log-likelihood) per family, None if not applicable."""
    out: dict[str, tuple[dict, float] | None] = {}
    if np.all(x > 0):
        c, _, scale = stats.weibull_min.fit(x, floc=0, optimizer=tight)
        out['weibull'] = ({'shape': c, 'scale': scale}, stats.weibull_min.logpdf(x, c, 0, scale).sum())
        s, _, scale = stats.lognorm.fit(x, floc=0)
        out['lognormal'] = ({'meanlog': np.log(scale), 'sdlog': s}, stats.lognorm.logpdf(x, s, 0, scale).sum())
        a, _, scale = stats.gamma.fit(x, floc=0)
        out['gamma'] = ({'shape': a, 'rate': 1 / scale}, stats.gamma.logpdf(x, a, 0, scale).sum())
    else:
        out['weibull'] = out['lognormal'] = out['gamma'] = None
    loc, scale = stats.uniform.fit(x)
    out['uniform'] = ({'min': loc, 'max': loc + scale}, stats.uniform.logpdf(x, loc, scale).sum())
    m, sd = stats.norm.fit(x)
    out['normal'] = ({'mean': m, 'sd': sd}, stats.norm.logpdf(x, m, sd).sum())
    return out


def test_gap_mle_matches_scipy(tmp_path):
    rng = np.random.default_rng(2021)
    samples = {
        ('lead', 0): 49.766 * rng.weibull(1.610, 600),
        ('lead', 1): rng.uniform(-4.997, 52.100, 400),
        ('lag', 0): rng.gamma(3.821, 1 / 0.067, 500),
        ('lag', 1): rng.lognormal(2.3, 0.7, 450),
    }
    sides, gaps, status = [], [], []
    for (side, st), x in samples.items():
        sides += [side] * len(x)
        gaps += list(x)
        status += [st] * len(x)
    csv = write_csv(tmp_path / 'gaps.csv', {'side': np.array(sides), 'gap': np.array(gaps),
                                            'risk_status': np.array(status)})
    ours = fit('gaps', '--input', str(csv))
    assert len(ours['types']) == 4
    for t in ours['types']:
        x = samples[(t['side'], t['risk_status'])]
        assert t['n'] == len(x)
        ref = scipy_fits(x)
        best_ref = min((r[1] * -2 + 4, fam) for fam, r in ref.items() if r is not None)[1]
        for f in t['fits']:
            fam = f['family'] if f['status'] == 'not_applicable' else f['dist']['family']
            r = ref[fam]
            if r is None:
                assert f['status'] == 'not_applicable', (fam, f)
                continue
            assert f['status'] == 'fitted', (fam, f)
            params, ll = r
            for k, v in params.items():
                assert rel_close(f['dist'][k], v, 1e-6), (fam, k, f['dist'][k], v)
            assert rel_close(f['log_lik'], ll, 1e-9), (fam, f['log_lik'], ll)
            assert f['log_lik'] >= ll - 1e-9 * abs(ll)
            assert f['aic'] == pytest.approx(4 - 2 * ll, rel=1e-9)
        assert t['best']['family'] == best_ref
    # The generating families are recovered where the sample is large enough to tell.
    chosen = {(t['side'], t['risk_status']): t['best']['family'] for t in ours['types']}
    assert chosen[('lead', 1)] == 'uniform'
    assert chosen[('lag', 1)] == 'lognormal'


def test_normal_sample_with_all_five_families(tmp_path):
    rng = np.random.default_rng(7)
    x = rng.normal(40.0, 6.0, 800)
    assert np.all(x > 0)
    csv = write_csv(tmp_path / 'normal.csv', {'side': np.array(['lag'] * len(x)), 'gap': x,
                                              'risk_status': np.zeros(len(x), dtype=int)})
    ours = fit('gaps', '--input', str(csv))
    t = next(t for t in ours['types'] if t['side'] == 'lag' and t['risk_status'] == 0)
    ref = scipy_fits(x)
    for f in t['fits']:
        params, ll = ref[f['dist']['family']]
        for k, v in params.items():
            assert rel_close(f['dist'][k], v, 1e-6), (f['dist'], k, v)
        assert rel_close(f['log_lik'], ll, 1e-9)
    # Types without data are reported as not applicable, not as errors.
    empty = [t for t in ours['types'] if t['n'] == 0]
    assert len(empty) == 3 and all(t['best'] is None for t in empty)
