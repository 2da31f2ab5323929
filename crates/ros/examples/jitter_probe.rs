//! Scheduling-jitter probe (a benchmark tool, run by `tests/python/bench_nodes.py`): a
//! thread that sleeps to a 1 ms grid for `SECONDS` and measures how late it wakes. Run it at
//! the suite's real-time priority (`chrt -f 12 …`) beside the suite: a wake-up tens of
//! milliseconds late at the highest priority in use means the whole machine (here: the
//! virtual CPU, preempted by its host) stalled, not one node.
//!
//! Usage: `jitter_probe SECONDS [PERIOD_US]`. Prints one JSON object: wake-ups, lateness
//! percentiles and maximum (µs), the count above 5 / 20 ms, and every stall above 5 ms with
//! its wall-clock time (ns since the Unix epoch) and length, for correlating with missed
//! steps.

use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = match args.first().map(|s| s.parse()) {
        Some(Ok(s)) if s > 0.0 => s,
        _ => {
            eprintln!("usage: jitter_probe SECONDS [PERIOD_US]");
            std::process::exit(2);
        }
    };
    let period_us: u64 = match args.get(1).map(|s| s.parse()) {
        None => 1000,
        Some(Ok(p)) if p > 0 => p,
        Some(_) => {
            eprintln!("jitter_probe: PERIOD_US must be a positive integer");
            std::process::exit(2);
        }
    };
    let period = Duration::from_micros(period_us);
    let start = Instant::now();
    let end = start + Duration::from_secs_f64(seconds);
    let mut next = start + period;
    let mut late_us: Vec<f64> = Vec::new();
    let mut stalls: Vec<(u128, f64)> = Vec::new();
    while next < end {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        let woke = Instant::now();
        let late = woke.saturating_duration_since(next).as_secs_f64() * 1e6;
        late_us.push(late);
        if late > 5000.0 {
            let wall = SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map(|d| d.as_nanos())
                .unwrap_or(0);
            stalls.push((wall, late / 1000.0));
        }
        // The next grid point after the wake-up (a long stall skips grid points).
        while next <= woke {
            next += period;
        }
    }
    let mut sorted = late_us.clone();
    sorted.sort_by(f64::total_cmp);
    let q = |p: f64| -> f64 {
        if sorted.is_empty() {
            return 0.0;
        }
        let i = ((sorted.len() - 1) as f64 * p).round() as usize;
        sorted[i.min(sorted.len() - 1)]
    };
    let over = |ms: f64| late_us.iter().filter(|l| **l > ms * 1000.0).count();
    let out = serde_json::json!({
        "seconds": seconds,
        "period_us": period_us,
        "wakeups": late_us.len(),
        "late_p50_us": q(0.5),
        "late_p99_us": q(0.99),
        "late_max_us": sorted.last().copied().unwrap_or(0.0),
        "over_5ms": over(5.0),
        "over_20ms": over(20.0),
        "stalls": stalls.iter().map(|(w, ms)| serde_json::json!({"wall_ns": w.to_string(), "ms": ms})).collect::<Vec<_>>(),
    });
    println!("{out}");
}
