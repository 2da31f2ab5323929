"""The README's CLI examples run from a clean clone with files inside the repository.

Every `cargo run -- …` line of the README's "The CLI" block is run with the built binary
(RISKMERGE_BIN_DIR/riskmerge, what `cargo run --` runs) in the repository root; the long
ones (`--release` experiments, the simulated hour of `fit gaps --simulate`) are only parsed
by their `--help`-checked arguments being files that exist. Each must exit 0 and print
something; an input file it names must be inside the repository.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("RISKMERGE_BIN_DIR", REPO / "target" / "debug")) / "riskmerge"


def cli_block() -> list[str]:
    text = (REPO / "README.md").read_text()
    m = re.search(r"^## The CLI\n\n```\n(.*?)\n```", text, re.S | re.M)
    assert m, "README.md has no `## The CLI` code block"
    return [ln for ln in m.group(1).splitlines() if ln.startswith("cargo run")]


LINES = cli_block()


def argv_of(line: str) -> tuple[list[str], bool]:
    """The riskmerge arguments of a README line, and whether it is a long run."""
    words = shlex.split(line, comments=True)
    long_run = "--release" in words
    rest = words[words.index("--") + 1:]
    return rest, long_run or rest[:2] == ["fit", "gaps"]


def test_the_block_has_the_examples():
    assert len(LINES) >= 8, LINES


@pytest.mark.parametrize("line", LINES)
def test_readme_example_runs(line: str, tmp_path: Path):
    args, long_run = argv_of(line)
    # Every file argument the example reads is in the repository.
    for flag in ("--input", "--risk-config", "--planner-config", "--controller-config"):
        if flag in args:
            f = REPO / args[args.index(flag) + 1]
            assert f.is_file(), f"{line}: {f} is not in the repository"
    if args[:2] == ["bag", "info"]:
        assert (REPO / args[2]).exists(), f"{line}: {args[2]} is not in the repository"
    if long_run:
        # Minutes of simulation: the subcommand and its options are checked by clap only.
        p = subprocess.run([str(BIN), *args[:1], *([args[1]] if not args[1].startswith("-")
                                                    else []), "--help"],
                           cwd=REPO, capture_output=True, text=True, timeout=60)
        assert p.returncode == 0, p.stderr
        for a in args:
            if a.startswith("--"):
                assert a in p.stdout, f"{line}: {a} is not an option ({p.stdout})"
        return
    p = subprocess.run([str(BIN), *args], cwd=tmp_path if "--write-config" in args else REPO,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, f"{line}\n{p.stdout}\n{p.stderr}"
    assert p.stdout.strip(), line
