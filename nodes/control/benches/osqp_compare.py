#!/usr/bin/env python3
"""MPC QP: riskmerge's structure-aware solve vs OSQP on the same closed-loop QP instances.

One run: builds and runs the Rust collector/timer (example `mpc_qp_bench`, release), which
writes the QPs of a closed-loop lane change + lane keeping run with its own solutions and
per-QP timings, then solves the same QPs with OSQP (PyPI `osqp`) at eps_abs = eps_rel = 1e-6,
warm-started along the closed-loop sequence (one OSQP object, data updated per QP, as an MPC
node would), and prints medians, p99 and the ratios.

OSQP is timed three ways: its own internal solve timer (`info.solve_time`, no Python
overhead, excludes the refactorisation done in `update`), `update()+solve()` with
perf_counter (the per-step cost of an OSQP-based MPC, including Python call overhead of a few
µs), and `solve()` alone with perf_counter.

Usage: .venv/bin/python nodes/control/benches/osqp_compare.py [REPEATS]
"""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import osqp
import scipy.sparse as sp

ROOT = Path(__file__).resolve().parents[3]
OUT = Path(os.environ.get("TMPDIR", "/tmp")) / "riskmerge_mpc_qps.json"


def run_rust(repeats: int) -> dict:
    cmd = ["cargo", "run", "--release", "-q", "-p", "riskmerge_control", "--example", "mpc_qp_bench",
           "--", str(OUT), str(repeats)]
    print("$", " ".join(cmd), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)
    with open(OUT) as f:
        return json.load(f)


def csc(d: dict) -> sp.csc_matrix:
    return sp.csc_matrix((np.array(d["nzval"], float), np.array(d["rowval"]), np.array(d["colptr"])),
                         shape=(d["m"], d["n"]))


def osqp_form(qp: dict, horizon: int):
    """Equality rows of Clarabel's A as l = u = b; the steering bound as one box row per u_k
    (OSQP's natural form), keeping a fixed sparsity pattern across instances."""
    a = csc(qp["A"])
    b = np.array(qp["b"], float)
    n_eq = qp["n_eq"]
    umax = b[n_eq]
    n = a.shape[1]
    # Build the CSC of [A_eq; I_u 0] column by column, keeping explicit zeros (fixed pattern).
    colptr, rows, vals = [0], [], []
    for j in range(n):
        lo, hi = a.indptr[j], a.indptr[j + 1]
        for k in range(lo, hi):
            if a.indices[k] < n_eq:
                rows.append(a.indices[k])
                vals.append(a.data[k])
        if j < horizon:
            rows.append(n_eq + j)
            vals.append(1.0)
        colptr.append(len(rows))
    m = n_eq + horizon
    a_osqp = sp.csc_matrix((np.array(vals), np.array(rows), np.array(colptr)), shape=(m, n))
    lower = np.concatenate([b[:n_eq], -umax * np.ones(horizon)])
    upper = np.concatenate([b[:n_eq], umax * np.ones(horizon)])
    p = csc(qp["P"])  # upper triangle already
    return p, np.array(qp["q"], float), a_osqp, lower, upper


def pct(xs, p):
    return float(np.percentile(np.asarray(xs), p))


def line(name, xs, mins=None):
    mins = xs if mins is None else mins
    print(f"  {name:<50} median {pct(xs, 50):8.2f} [{pct(mins, 50):8.2f}] µs   "
          f"p99 {pct(xs, 99):8.2f} [{pct(mins, 99):8.2f}] µs   max {max(xs):8.2f} µs")


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    doc = run_rust(repeats)
    qps, horizon, tol = doc["qps"], doc["horizon"], doc["tolerance"]
    forms = [osqp_form(q, horizon) for q in qps]
    settings = dict(eps_abs=tol, eps_rel=tol, warm_starting=True, verbose=False, polishing=False,
                    max_iter=20000)
    n = len(qps)
    internal = [[] for _ in range(n)]
    upd_solve = [[] for _ in range(n)]
    solve_only = [[] for _ in range(n)]
    iters = [0] * n
    z_osqp = [None] * n
    statuses = set()
    for _ in range(repeats):
        # OSQP's Python interface keeps references to the arrays given to setup()/update() and
        # writes later updates into them: hand it copies, or the stored instances get corrupted.
        p0, q0, a0, l0, u0 = forms[0]
        prob = osqp.OSQP()
        prob.setup(p0.copy(), q0.copy(), a0.copy(), l0.copy(), u0.copy(), **settings)
        for i, (p, q, a, lo, up) in enumerate(forms):
            q, lo, up, ax = q.copy(), lo.copy(), up.copy(), a.data.copy()
            t0 = time.perf_counter()
            prob.update(q=q, l=lo, u=up, Ax=ax)
            t1 = time.perf_counter()
            res = prob.solve(raise_error=False)
            t2 = time.perf_counter()
            statuses.add(res.info.status)
            internal[i].append(res.info.solve_time * 1e6)
            upd_solve[i].append((t2 - t0) * 1e6)
            solve_only[i].append((t2 - t1) * 1e6)
            iters[i] = res.info.iter
            z_osqp[i] = np.array(res.x, copy=True)  # res.x aliases the solver buffer
    med = lambda per: [float(np.median(s)) for s in per]
    mn = lambda per: [float(np.min(s)) for s in per]
    ours = [q["time_us_ours"] for q in qps]
    ours_min = [q["time_us_ours_min"] for q in qps]
    clar = [q["time_us_clarabel"] for q in qps]
    paths = [q["path"] for q in qps]
    # accuracy: objective ½zᵀPz + qᵀz of both solutions (P holds the upper triangle), constraint
    # violation of OSQP's point, and max |u| difference
    obj = lambda p, q, z: 0.5 * z @ (p @ z + p.T @ z - sp.diags(p.diagonal()) @ z) + q @ z
    rel, du, viol = [], [], []
    for (p, q, a, lo, up), qp, zo in zip(forms, qps, z_osqp):
        zr = np.array(qp["z_ours"])
        jr, jo = obj(p, q, zr), obj(p, q, zo)
        rel.append((jo - jr) / max(abs(jr), 1.0))
        du.append(float(np.max(np.abs(zr[:horizon] - zo[:horizon]))))
        az = a @ zo
        viol.append(float(np.max(np.maximum(az - up, 0) + np.maximum(lo - az, 0))))
    print(f"\n{n} closed-loop QPs ({paths.count('Exact')} exact path, {paths.count('Clarabel')} Clarabel path), "
          f"{repeats} passes")
    print(f"OSQP {osqp.__version__}: statuses {sorted(statuses)}, iterations median {int(np.median(iters))}, "
          f"max {max(iters)}; eps_abs = eps_rel = {tol}")
    print("per-QP median over passes [per-QP minimum over passes], then statistics over the QPs")
    line("riskmerge structure-aware (exact | Clarabel)", ours, ours_min)
    line("riskmerge Clarabel sparse only (kept solver)", clar)
    line("OSQP warm, internal solve_time", med(internal), mn(internal))
    line("OSQP warm, update()+solve() wall (incl. Python)", med(upd_solve), mn(upd_solve))
    line("OSQP warm, solve() wall (incl. Python)", med(solve_only), mn(solve_only))
    steps = doc["step_us"]
    line("riskmerge whole MPC step (linearise + SQP)", steps)
    for mask_name, mask in (("exact-path QPs", "Exact"), ("Clarabel-path QPs", "Clarabel")):
        sel = [i for i in range(n) if paths[i] == mask]
        if sel:
            print(f"  on the {mask_name} ({len(sel)}): ours median {np.median([ours[i] for i in sel]):.2f} µs, "
                  f"OSQP internal median {np.median([med(internal)[i] for i in sel]):.2f} µs")
    m_ours, m_osqp = pct(ours, 50), pct(med(internal), 50)
    m_osqp_us = pct(med(upd_solve), 50)
    print(f"ratio of medians OSQP/ours: {m_osqp / m_ours:.1f}x (internal solve_time), "
          f"{m_osqp_us / m_ours:.1f}x (update+solve)")
    print(f"ratio of p99 OSQP/ours: {pct(med(internal), 99) / pct(ours, 99):.2f}x (internal solve_time), "
          f"{pct(med(upd_solve), 99) / pct(ours, 99):.2f}x (update+solve)")
    print(f"ratio of medians of per-QP minima OSQP/ours: {pct(mn(internal), 50) / pct(ours_min, 50):.1f}x (internal)")
    rel = np.array(rel)
    print(f"accuracy: (J_osqp − J_ours)/max(|J_ours|,1): min {rel.min():.2e}, median {np.median(rel):.2e}, "
          f"max {rel.max():.2e}; QPs where OSQP is worse by > 1e-6: {int((rel > 1e-6).sum())}, better by > 1e-6: "
          f"{int((rel < -1e-6).sum())}; max |u_ours − u_osqp| = {max(du):.2e} rad; "
          f"max constraint violation of OSQP's point {max(viol):.1e}")
    print("(OSQP's default adaptive-rho interval depends on its setup time, so its iterates and the "
          "figures above vary slightly from run to run)")

if __name__ == "__main__":
    main()
