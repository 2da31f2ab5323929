#!/usr/bin/env bash
# The project's whole test suite: formatting, lints, every Rust test of the workspace, and
# the Python cross-checks (rosbags, mcap, cyclonedds, scipy, statsmodels) in .venv.
# Usage: tests/run.sh            (from anywhere; needs cargo and python3)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export CARGO_TERM_COLOR=never

step() { printf '\n=== %s\n' "$*"; }

step "python venv (.venv)"
bash tests/python/setup-venv.sh

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo build (all binaries, used by the Python tests)"
cargo build --workspace --bins --examples --quiet

step "cargo check for ROS 2 Humble (--no-default-features --features humble)"
# The whole workspace for Humble: riskmerge_ros checks at compile time that ros2-client was
# built for the distribution its feature names (no crate turned on Jazzy beside it).
cargo check --workspace --bins --no-default-features --features humble --quiet

target_dir="${CARGO_TARGET_DIR:-$root/target}"
step "cargo test"
cargo test --workspace --quiet 2>&1 | tee "$target_dir/cargo-test.log"
grep -q '^test result: ' "$target_dir/cargo-test.log" || { echo "cargo test ran no test" >&2; exit 1; }

step "soak subset: 500 randomised seeds, risk strategy (riskmerge soak, in-process, sensors)"
# A gate: any AV collision of the risk strategy fails the run (--fail-on-collision), as
# does any error of the soak itself (docs/experiments/soak/README.md has the 10,000 seeds).
soak_dir=$(mktemp -d)
"$target_dir/debug/riskmerge" soak --seeds 500 --strategy risk --fail-on-collision --out "$soak_dir"
# ... and every row equals the committed full soak's (behaviour unchanged).
python3 tests/soak_matches_committed.py "$soak_dir/runs.csv"
rm -rf "$soak_dir"

step "pytest tests/python"
RISKMERGE_BIN_DIR="$target_dir/debug" \
  .venv/bin/python -m pytest -q --durations=20 tests/python
