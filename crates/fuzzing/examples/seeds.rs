//! Writes the hand-made seeds of `fuzz/corpus/mcap_reader` and `fuzz/corpus/traci_codec`:
//! `cargo run -p riskmerge_fuzzing --example seeds` (from the repository root).

use std::path::Path;
use std::time::Duration;

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, to_cdr};
use riskmerge_recorder::{BagWriter, ChannelSpec, ChunkCompression, WriterOptions};

fn bag(compression: ChunkCompression, chunks: u32) -> Vec<u8> {
    use riskmerge_msgs::riskmerge_msgs::msg as rm;
    let path = std::env::temp_dir().join(format!("riskmerge_seed_{}.mcap", std::process::id()));
    let mut w = BagWriter::create(
        &path,
        WriterOptions {
            chunk_interval: Duration::from_nanos(1),
            compression,
            ..WriterOptions::default()
        },
    )
    .expect("create");
    let a = w
        .add_channel(ChannelSpec {
            topic: "/clock".into(),
            type_name: riskmerge_msgs::rosgraph_msgs::msg::Clock::TYPE_NAME.into(),
            offers: vec![],
        })
        .expect("channel");
    let b = w
        .add_channel(ChannelSpec {
            topic: "/risk/merge".into(),
            type_name: rm::MergeRisk::TYPE_NAME.into(),
            offers: vec![],
        })
        .expect("channel");
    for k in 0..chunks {
        let t = 1_000 + u64::from(k) * 10;
        w.write(
            a,
            t,
            t,
            &to_cdr(&riskmerge_msgs::rosgraph_msgs::msg::Clock::sample(k)),
            t,
        )
        .expect("write");
        w.write(b, t + 1, t + 1, &to_cdr(&rm::MergeRisk::sample(k)), t + 5)
            .expect("write");
    }
    w.finish().expect("finish");
    let bytes = std::fs::read(&path).expect("read");
    let _ = std::fs::remove_file(&path);
    bytes
}

fn put(dir: &Path, name: &str, flags: u8, body: &[u8]) {
    let mut v = vec![flags];
    v.extend_from_slice(body);
    std::fs::write(dir.join(name), v).expect("write seed");
}

/// `[len][cmd][result][description]` status.
fn status(cmd: u8) -> Vec<u8> {
    vec![7, cmd, 0x00, 0, 0, 0, 0]
}

fn message(parts: &[Vec<u8>]) -> Vec<u8> {
    let body: Vec<u8> = parts.concat();
    let mut m = ((body.len() + 4) as i32).to_be_bytes().to_vec();
    m.extend(body);
    m
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    let m = root.join("mcap_reader");
    std::fs::create_dir_all(&m).expect("dir");
    let plain = bag(ChunkCompression::None, 3);
    let zstd = bag(ChunkCompression::Zstd, 3);
    put(&m, "seed-uncompressed", 0, &plain);
    put(&m, "seed-zstd", 0, &zstd);
    put(&m, "seed-lz4-small-cap", 1, &bag(ChunkCompression::Lz4, 2));
    put(&m, "seed-truncated", 0, &plain[..plain.len() * 2 / 3]);
    let mut damaged = plain.clone();
    let mid = damaged.len() / 3;
    damaged[mid] ^= 0xff;
    put(&m, "seed-damaged-chunk", 0, &damaged);
    let mut huge = b"\x89MCAP0\r\n\x05".to_vec();
    huge.extend(u64::MAX.to_le_bytes());
    huge.extend([0, 0, 0]);
    put(&m, "seed-huge-record", 0, &huge);
    put(
        &m,
        "seed-metadata",
        2,
        b"rosbag2_bagfile_information:\n  version: 8\n  relative_file_paths:\n    - \"a.mcap\"\n    - \"../x.mcap\"\n",
    );

    let t = root.join("traci_codec");
    std::fs::create_dir_all(&t).expect("dir");
    // getVersion: status, then [len][0x00][api i32][version string].
    let mut version = vec![0x0e, 0x00, 0, 0, 0, 21, 0, 0, 0, 3];
    version.extend(b"1.x");
    put(&t, "seed-version", 0, &message(&[status(0x00), version]));
    // Batch (one set) + step with one vehicle subscription (speed, position).
    let mut sub = vec![0, 0xe4, 0, 0, 0, 2, b'a', b'v', 2, 0x40, 0x00, 0x0b];
    sub.extend(25.0f64.to_be_bytes());
    sub.extend([0x42, 0x00, 0x01]);
    sub.extend(1.0f64.to_be_bytes());
    sub.extend(2.0f64.to_be_bytes());
    sub[0] = sub.len() as u8;
    put(
        &t,
        "seed-step",
        1,
        &message(&[status(0xc4), status(0x02), vec![0, 0, 0, 1], sub.clone()]),
    );
    // get vehicle position: [len][0xb4][var][obj][value].
    let mut get = vec![0, 0xb4, 0x42, 0, 0, 0, 2, b'a', b'v', 0x01];
    get.extend(1.0f64.to_be_bytes());
    get.extend(2.0f64.to_be_bytes());
    get[0] = get.len() as u8;
    put(&t, "seed-get", 2, &message(&[status(0xa4), get]));
    put(&t, "seed-subscribe", 3, &message(&[status(0xd4), sub]));
    // A compound of a string list and a ubyte.
    put(
        &t,
        "seed-value",
        4,
        &[
            0x0F, 0, 0, 0, 2, 0x0E, 0, 0, 0, 2, 0, 0, 0, 1, b'a', 0, 0, 0, 2, b'b', b'c', 0x07, 7,
        ],
    );
}
