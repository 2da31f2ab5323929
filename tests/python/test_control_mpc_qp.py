"""Cross-check of the lateral MPC's QP solutions (crate riskmerge_control) against OSQP.

The example `mpc_qp_bench` (built by `cargo test -p riskmerge_control`, or `cargo build
--examples -p riskmerge_control`) runs a closed-loop lane change + lane keeping, writes every
QP it solved in Clarabel's sparse form with riskmerge's solution (exact Riccati path when the
steering bound is inactive, Clarabel otherwise). Here each QP is solved independently with
OSQP at tight tolerance with polishing, and the solutions are compared: objective to 1e-6
relative, feasibility, and the bound. No timing here (that is `nodes/control/benches/
osqp_compare.py`).

The example is found at $RISKMERGE_BIN_DIR/examples, then $CARGO_TARGET_DIR/debug/examples,
then <repo>/target/debug/examples; a missing binary is a failure, not a skip.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import osqp
import pytest
import scipy.sparse as sp

REPO = Path(__file__).resolve().parents[2]
NAME = "mpc_qp_bench"


def example() -> Path:
    dirs = []
    if os.environ.get("RISKMERGE_BIN_DIR"):
        dirs.append(Path(os.environ["RISKMERGE_BIN_DIR"]) / "examples")
    if os.environ.get("CARGO_TARGET_DIR"):
        dirs.append(Path(os.environ["CARGO_TARGET_DIR"]) / "debug" / "examples")
    dirs.append(REPO / "target" / "debug" / "examples")
    for d in dirs:
        if (d / NAME).is_file():
            return d / NAME
    pytest.fail(f"{NAME} not found in {[str(d) for d in dirs]}: run `cargo test -p riskmerge_control`")


def csc(d: dict) -> sp.csc_matrix:
    return sp.csc_matrix((np.array(d["nzval"], float), np.array(d["rowval"]), np.array(d["colptr"])),
                         shape=(d["m"], d["n"]))


@pytest.fixture(scope="module")
def dump(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("mpc") / "qps.json"
    subprocess.run([str(example()), str(out), "1"], check=True, capture_output=True, text=True)
    with open(out) as f:
        return json.load(f)


def test_solutions_match_osqp(dump):
    qps = dump["qps"]
    assert len(qps) > 500
    paths = {q["path"] for q in qps}
    assert paths == {"Exact", "Clarabel"}, paths
    horizon = dump["horizon"]
    worst = 0.0
    for qp in qps:
        p = csc(qp["P"])
        a = csc(qp["A"])
        b = np.array(qp["b"])
        q = np.array(qp["q"])
        n_eq = qp["n_eq"]
        # Clarabel's form: rows < n_eq are equalities, the rest A z <= b.
        lower = np.concatenate([b[:n_eq], np.full(len(b) - n_eq, -np.inf)])
        solver = osqp.OSQP()
        solver.setup(p.copy(), q.copy(), a.copy(), lower, b.copy(), eps_abs=1e-9, eps_rel=1e-9,
                     polishing=True, verbose=False, max_iter=200000)
        res = solver.solve(raise_error=False)
        assert res.info.status in ("solved",), res.info.status
        z_ref = np.array(res.x, copy=True)
        z = np.array(qp["z_ours"])
        full = p + p.T - sp.diags(p.diagonal())
        j = 0.5 * z @ (full @ z) + q @ z
        j_ref = 0.5 * z_ref @ (full @ z_ref) + q @ z_ref
        rel = (j - j_ref) / max(abs(j_ref), 1.0)
        worst = max(worst, abs(rel))
        assert abs(rel) < 1e-6, (qp["scenario"], qp["path"], j, j_ref)
        # riskmerge's point: dynamics satisfied, bound respected
        assert np.max(np.abs(a[:n_eq] @ z - b[:n_eq])) < 1e-8
        assert np.max(np.abs(z[:horizon])) <= 0.25 + 1e-12
        if qp["path"] == "Exact":
            # exact path: the bound is inactive at the optimum, and the minimiser is unique
            assert np.max(np.abs(z[:horizon] - z_ref[:horizon])) < 1e-5
    print(f"max relative objective difference {worst:.2e}")
