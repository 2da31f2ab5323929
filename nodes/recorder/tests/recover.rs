//! A bag cut at random offsets (what `kill -9` leaves): every chunk complete before the cut
//! is read back and recovered into a finished file; nothing after it is invented.

mod common;

use std::time::Duration;

use common::{samples, scratch};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riskmerge_recorder::reader::{Flow, read_file};
use riskmerge_recorder::{BagWriter, ChannelSpec, WriterOptions, bag, recover_file};

#[test]
fn every_complete_chunk_before_a_cut_is_recovered() {
    let dir = scratch("recover");
    let path = dir.join("full.mcap");
    let sent = samples(4);
    let mut w = BagWriter::create(
        &path,
        WriterOptions {
            chunk_interval: Duration::from_millis(9),
            ..WriterOptions::default()
        },
    )
    .unwrap();
    for s in &sent {
        let ch = w
            .add_channel(ChannelSpec {
                topic: s.topic.clone(),
                type_name: s.type_name.to_owned(),
                offers: vec![],
            })
            .unwrap();
        w.write(ch, s.log_time, s.log_time, &s.data, s.log_time)
            .unwrap();
    }
    w.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let chunks = summary.chunk_indexes.clone();
    assert!(chunks.len() >= 10, "{} chunks", chunks.len());

    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let first = chunks[0].chunk_start_offset as usize;
    let mut cuts: Vec<usize> = (0..40)
        .map(|_| rng.random_range(first..bytes.len()))
        .collect();
    // Exact chunk boundaries too.
    cuts.extend(
        chunks
            .iter()
            .map(|c| (c.chunk_start_offset + c.chunk_length) as usize),
    );
    let mut distinct = std::collections::BTreeSet::new();
    for cut in cuts {
        let cut_path = dir.join("cut.mcap");
        std::fs::write(&cut_path, &bytes[..cut]).unwrap();
        // Messages of the chunks that end before the cut (the chunk index says where).
        let complete: u64 = chunks
            .iter()
            .filter(|c| (c.chunk_start_offset + c.chunk_length) as usize <= cut)
            .map(|c| {
                sent.iter()
                    .filter(|s| (c.message_start_time..=c.message_end_time).contains(&s.log_time))
                    .count() as u64
            })
            .sum();
        distinct.insert(complete);
        let info = bag::info(&cut_path).unwrap();
        let n = info.summary.message_count();
        assert_eq!(n, complete, "cut at {cut} of {}", bytes.len());
        if cut < (summary.chunk_indexes.last().unwrap().chunk_start_offset as usize) {
            assert!(!info.finished(), "cut at {cut}");
        }
        assert_eq!(info.scans[0].has_footer, cut == bytes.len());
        let out = dir.join("cut.recovered.mcap");
        let r = recover_file(&cut_path, &out).unwrap();
        assert_eq!(r.summary.message_count(), complete);
        // The output is a finished file with a summary, and its messages are a prefix of
        // what was written, byte for byte.
        let out_bytes = std::fs::read(&out).unwrap();
        let s = mcap::Summary::read(&out_bytes).unwrap().expect("summary");
        assert_eq!(s.stats.unwrap().message_count, complete);
        let mut i = 0usize;
        let scan = read_file(&out, |c, h, d| {
            let e = &sent[i];
            assert_eq!(
                (c.topic.as_str(), h.log_time, d),
                (e.topic.as_str(), e.log_time, &e.data[..])
            );
            i += 1;
            Ok(Flow::Continue)
        })
        .unwrap();
        assert!(scan.finished);
        assert_eq!(i as u64, complete);
        // Channels seen before the cut are all kept, with their metadata.
        let in_channels = read_file(&cut_path, |_, _, _| Ok(Flow::Continue))
            .unwrap()
            .channels;
        assert_eq!(scan.channels.len(), in_channels.len());
    }
    // The cuts fell at many different places (not all before or after every chunk).
    assert!(distinct.len() >= 10, "{distinct:?}");
    assert!(distinct.contains(&(sent.len() as u64)));
    // Not an MCAP file at all: an error naming the file, not a panic.
    let junk = dir.join("junk.mcap");
    std::fs::write(&junk, b"hello world, not a bag").unwrap();
    let e = bag::info(&junk).unwrap_err().to_string();
    assert!(e.contains("junk.mcap"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
