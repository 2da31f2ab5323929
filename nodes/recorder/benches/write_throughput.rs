//! Write throughput of the bag writer on the library path (no DDS): a realistic mix of the
//! suite's topics at one cycle per 20 ms (50 Hz), per chunk compression. Prints messages/s
//! and MB/s of CDR payload. Run: `cargo bench -p riskmerge_recorder --bench write_throughput`
//! (add `--profile dev` for a quick figure).

use std::time::{Duration, Instant};

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, to_cdr};
use riskmerge_recorder::{BagWriter, ChannelSpec, ChunkCompression, WriterOptions};

fn payload<T: RosMessage + Sample>(topic: &str, k: u32) -> (String, &'static str, Vec<u8>) {
    (topic.to_owned(), T::TYPE_NAME, to_cdr(&T::sample(k)))
}

fn main() {
    use riskmerge_msgs::riskmerge_msgs::msg as rm;
    let mix = vec![
        payload::<riskmerge_msgs::rosgraph_msgs::msg::Clock>("/clock", 1),
        payload::<rm::MergeRisk>("/risk/merge", 2),
        payload::<rm::Surroundings>("/perception/surroundings", 3),
        payload::<rm::PlannerState>("/planner/state", 4),
        payload::<rm::VehicleState>("/sim/av_state", 5),
        payload::<riskmerge_msgs::radar_msgs::msg::RadarTracks>("/sensors/radar/front", 6),
        payload::<riskmerge_msgs::radar_msgs::msg::RadarTracks>("/sensors/radar/rear", 7),
        payload::<riskmerge_msgs::sensor_msgs::msg::NavSatFix>("/sensors/gps", 8),
        payload::<riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped>(
            "/control/command",
            9,
        ),
        payload::<riskmerge_msgs::diagnostic_msgs::msg::DiagnosticArray>("/diagnostics", 10),
    ];
    let cycle_bytes: usize = mix.iter().map(|m| m.2.len()).sum();
    let cycles: u64 = 20_000;
    let dir = std::env::temp_dir().join(format!("riskmerge_bench_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    println!(
        "{} topics, {} B of CDR per cycle, {} cycles (= {:.0} s of a 50 Hz run)",
        mix.len(),
        cycle_bytes,
        cycles,
        cycles as f64 * 0.02
    );
    // Durable (the recorder: fdatasync per closed chunk, directory fsync on create) beside
    // not, so the cost of durability is measured in one run.
    let runs = [
        ChunkCompression::None,
        ChunkCompression::Zstd,
        ChunkCompression::Lz4,
    ]
    .into_iter()
    .flat_map(|c| [(c, false), (c, true)]);
    for (compression, durable) in runs {
        let path = dir.join(format!("{compression:?}_{durable}.mcap"));
        let options = WriterOptions {
            chunk_interval: Duration::from_millis(500),
            compression,
            durable,
            ..WriterOptions::default()
        };
        let start = Instant::now();
        let mut w = BagWriter::create(&path, options).expect("create");
        let ids: Vec<_> = mix
            .iter()
            .map(|(t, ty, _)| {
                w.add_channel(ChannelSpec {
                    topic: t.clone(),
                    type_name: (*ty).to_owned(),
                    offers: vec![],
                })
                .expect("channel")
            })
            .collect();
        let t0: u64 = 1_700_000_000_000_000_000;
        for c in 0..cycles {
            // Simulated receive time: 20 ms per cycle, so chunks close on the 0.5 s interval.
            let now = t0 + c * 20_000_000;
            for (id, (_, _, data)) in ids.iter().zip(&mix) {
                w.write(*id, now, now, data, now).expect("write");
            }
        }
        let summary = w.finish().expect("finish");
        let secs = start.elapsed().as_secs_f64();
        let n = summary.message_count();
        let payload_mb = (cycle_bytes as f64 * cycles as f64) / 1e6;
        let file_mb = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
        println!(
            "{compression:?} {}: {n} msgs in {secs:.3} s = {:.0} msgs/s, {:.1} MB/s payload; file {file_mb:.1} MB",
            if durable {
                "fdatasync per chunk"
            } else {
                "no fsync"
            },
            n as f64 / secs,
            payload_mb / secs
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
