//! Bench (not a test): time `riskmerge risk posterior` and `prior` on 1,000,000 generated
//! rows. Run with `cargo bench -p riskmerge --bench risk_cli`; prints wall-clock seconds.

use std::io::{BufWriter, Write};
use std::process::{Command, Stdio};
use std::time::Instant;

const ROWS: usize = 1_000_000;

/// A small deterministic generator (xorshift64*), uniform in [lo, hi).
struct Gen(u64);
impl Gen {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn write_rows(path: &std::path::Path) -> std::io::Result<()> {
    let mut w = BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        w,
        "id,speed_merge,acce_merge,speed_lead,acce_lead,gap_lead,speed_lag,acce_lag,gap_lag,remaining_distance"
    )?;
    let mut g = Gen(0x9E37_79B9_7F4A_7C15);
    for i in 0..ROWS {
        writeln!(
            w,
            "{i},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5}",
            g.next(0.0, 30.0),
            g.next(-3.0, 3.0),
            g.next(0.0, 30.0),
            g.next(-3.0, 3.0),
            g.next(-2.0, 300.0),
            g.next(0.0, 30.0),
            g.next(-3.0, 3.0),
            g.next(-2.0, 300.0),
            g.next(0.0, 125.0),
        )?;
    }
    w.flush()
}

/// CPU seconds (user + system) of this process's waited-for children, from
/// /proc/self/stat (Linux; clock ticks of 1/100 s). `None` where that is unavailable.
fn children_cpu() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; cutime and cstime are fields 16 and 17.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i - 3).and_then(|f| f.parse::<f64>().ok());
    Some((ticks(16)? + ticks(17)?) / 100.0)
}

/// Best wall-clock and CPU seconds of three runs.
fn time(args: &[&str]) -> (f64, Option<f64>) {
    let mut best = f64::INFINITY;
    let mut best_cpu: Option<f64> = None;
    for _ in 0..3 {
        let cpu0 = children_cpu();
        let start = Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_riskmerge"))
            .args(args)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::piped())
            .output()
            .expect("riskmerge runs");
        let secs = start.elapsed().as_secs_f64();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines = out.stdout.iter().filter(|&&b| b == b'\n').count();
        assert_eq!(lines, ROWS + 1, "one output line per row plus the header");
        best = best.min(secs);
        if let (Some(a), Some(b)) = (cpu0, children_cpu()) {
            best_cpu = Some(best_cpu.map_or(b - a, |c: f64| c.min(b - a)));
        }
    }
    (best, best_cpu)
}

fn main() {
    let path = std::env::temp_dir().join(format!("riskmerge_bench_{}.csv", std::process::id()));
    write_rows(&path).expect("write bench input");
    let p = path.to_str().expect("utf-8 temp path");
    for (label, args) in [
        (
            "posterior --side lead",
            vec!["risk", "posterior", "--side", "lead", "--input", p],
        ),
        (
            "posterior --side lag",
            vec!["risk", "posterior", "--side", "lag", "--input", p],
        ),
        (
            "prior --model merge-lag",
            vec!["risk", "prior", "--model", "merge-lag", "--input", p],
        ),
    ] {
        let (secs, cpu) = time(&args);
        let cpu = cpu.map_or_else(|| "n/a".to_owned(), |c| format!("{c:.2} s"));
        println!(
            "riskmerge risk {label}: {ROWS} rows in {secs:.3} s wall (best of 3; CPU {cpu}), {:.0} rows/s",
            ROWS as f64 / secs
        );
    }
    std::fs::remove_file(&path).ok();
}
