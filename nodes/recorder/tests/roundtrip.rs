//! A bag of sample messages of every generated type, written and read back: bytes, times,
//! schemas, channel metadata, counts, summary and statistics.

mod common;

use std::collections::BTreeMap;
use std::time::Duration;

use common::{Sent, samples, scratch};
use riskmerge_recorder::metadata::metadata_yaml;
use riskmerge_recorder::reader::{Flow, read_file};
use riskmerge_recorder::{
    BagWriter, ChannelSpec, ChunkCompression, OfferedQos, WriterOptions, bag, export,
};

fn write_bag(path: &std::path::Path, sent: &[Sent], options: WriterOptions) {
    let mut w = BagWriter::create(path, options).unwrap();
    let offer = OfferedQos {
        history: 3,
        depth: 0,
        reliable: true,
        transient_local: false,
        deadline: None,
        lifespan: None,
        manual_liveliness: false,
        liveliness_lease: None,
    };
    for s in sent {
        let ch = w
            .add_channel(ChannelSpec {
                topic: s.topic.clone(),
                type_name: s.type_name.to_owned(),
                offers: vec![offer.clone()],
            })
            .unwrap();
        w.write(ch, s.log_time, s.log_time + 7, &s.data, s.log_time)
            .unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn every_type_round_trips_byte_exact() {
    for compression in [
        ChunkCompression::None,
        ChunkCompression::Zstd,
        ChunkCompression::Lz4,
    ] {
        let dir = scratch("roundtrip");
        let path = dir.join("all.mcap");
        let sent = samples(3);
        assert!(sent.len() > 30, "expected many types, got {}", sent.len());
        let options = WriterOptions {
            compression,
            chunk_interval: Duration::from_millis(20),
            ..WriterOptions::default()
        };
        write_bag(&path, &sent, options);

        let mut got = Vec::new();
        let scan = read_file(&path, |c, h, d| {
            got.push((c.topic.clone(), h.log_time, h.publish_time, d.to_vec()));
            assert_eq!(c.message_encoding, "cdr");
            assert_eq!(c.schema_encoding(), "ros2msg");
            Ok(Flow::Continue)
        })
        .unwrap();
        assert!(scan.finished && scan.stopped.is_none() && scan.has_footer);
        assert_eq!(got.len(), sent.len());
        for (s, g) in sent.iter().zip(&got) {
            assert_eq!(
                (&s.topic, s.log_time, s.log_time + 7, &s.data),
                (&g.0, g.1, g.2, &g.3)
            );
        }
        // Schemas and hashes are the generated ones.
        for c in scan.channels.values() {
            let info = riskmerge_msgs::find_type(c.type_name()).unwrap();
            assert_eq!(c.schema_data(), info.schema_text.as_bytes());
            assert_eq!(c.type_hash(), info.type_hash);
            assert!(c.qos_yaml().contains("reliability: 1"), "{}", c.qos_yaml());
        }
        // The library's own indexed reader accepts the summary.
        let bytes = std::fs::read(&path).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().expect("summary");
        let stats = summary.stats.expect("statistics");
        assert_eq!(stats.message_count, sent.len() as u64);
        assert_eq!(stats.channel_count as usize, summary.channels.len());
        assert_eq!(stats.message_start_time, sent[0].log_time);
        assert_eq!(stats.message_end_time, sent.last().unwrap().log_time);
        // 1 ms apart, 20 ms chunks: 21 messages per chunk (0..=20 ms after its first).
        assert_eq!(summary.chunk_indexes.len(), sent.len().div_ceil(21));
        let full: Vec<_> = mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap().data.into_owned())
            .collect();
        assert_eq!(
            full,
            sent.iter().map(|s| s.data.clone()).collect::<Vec<_>>()
        );
        // The rosbag2 metadata record is there.
        assert_eq!(summary.metadata_indexes.len(), 1);
        assert_eq!(summary.metadata_indexes[0].name, "rosbag2");

        let info = bag::info(&path).unwrap();
        assert!(info.finished());
        let mut expect: BTreeMap<&str, u64> = BTreeMap::new();
        for s in &sent {
            *expect.entry(&s.topic).or_default() += 1;
        }
        let counts: BTreeMap<&str, u64> = info
            .summary
            .topics
            .iter()
            .map(|t| (t.topic.as_str(), t.count))
            .collect();
        assert_eq!(counts, expect);
        assert_eq!(info.summary.start_ns, sent[0].log_time);
        assert_eq!(info.summary.end_ns, sent.last().unwrap().log_time);
        assert!(info.topics.iter().all(|t| t.qos_error.is_none()));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn directory_form_and_csv_export() {
    let dir = scratch("dir");
    let bag_dir = dir.join("b");
    std::fs::create_dir_all(&bag_dir).unwrap();
    let sent = samples(2);
    let file = bag_dir.join("b_0.mcap");
    write_bag(&file, &sent, WriterOptions::default());
    let info = bag::info(&file).unwrap();
    std::fs::write(
        bag_dir.join("metadata.yaml"),
        metadata_yaml(&info.summary, "b_0.mcap"),
    )
    .unwrap();
    let dinfo = bag::info(&bag_dir).unwrap();
    assert_eq!(dinfo.files.form, bag::BagForm::Directory);
    assert!(dinfo.files.has_metadata);
    assert_eq!(dinfo.summary, info.summary);

    // CSV of one topic: header + one row per message; values of seed 0 and 1.
    let topic = "/samples/builtin_interfaces/Time";
    let mut out = Vec::new();
    let report = export::export_csv(&bag_dir, topic, &mut out).unwrap();
    assert_eq!(report.rows, 2);
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("log_time_ns,publish_time_ns,sequence,sec,nanosec")
    );
    use riskmerge_msgs::samples::Sample;
    for k in 0..2 {
        let t = riskmerge_msgs::builtin_interfaces::msg::Time::sample(k);
        let row = lines.next().unwrap();
        assert!(
            row.ends_with(&format!(",{k},{},{}", t.sec, t.nanosec)),
            "{row}"
        );
    }
    assert!(export::export_csv(&bag_dir, "/nope", Vec::new()).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
