//! Bags as hostile input: length fields that claim more than the file holds or more than
//! the cap, a damaged chunk in the middle, `metadata.yaml` paths that leave the directory,
//! schemas shared between channels, and `recover` never overwriting the original unless
//! asked. Allocation is counted with a global allocator: a length field must never become
//! an allocation.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use common::{samples, scratch};
use riskmerge_recorder::reader::{Flow, ReadOptions, read_file, read_file_with};
use riskmerge_recorder::recover::{RecoverOptions, recover, recover_file};
use riskmerge_recorder::{BagError, BagWriter, ChannelSpec, ChunkCompression, WriterOptions, bag};

/// Counts the largest single allocation (enough to catch a length turned into a buffer).
struct Counting;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// A bag of `seeds` samples of every type in many small chunks; returns its bytes.
fn chunked_bag(path: &std::path::Path, compression: ChunkCompression) -> Vec<common::Sent> {
    let sent = samples(4);
    let mut w = BagWriter::create(
        path,
        WriterOptions {
            chunk_interval: Duration::from_millis(9),
            compression,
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
    sent
}

#[test]
fn a_20_byte_file_claiming_a_huge_record_is_a_clear_error() {
    let dir = scratch("hostile_small");
    for (opcode, len) in [
        (0x05u8, u64::MAX),
        (0x06, 1 << 40),
        (0x03, 1 << 31),
        (0x05, 100),
    ] {
        let path = dir.join(format!("huge_{opcode}_{len}.mcap"));
        let mut b = MAGIC.to_vec();
        b.push(opcode);
        b.extend(len.to_le_bytes());
        b.extend([0, 0, 0]);
        assert_eq!(b.len(), 20);
        std::fs::write(&path, &b).unwrap();
        LARGEST.store(0, Ordering::Relaxed);
        let e = read_file(&path, |_, _, _| Ok(Flow::Continue)).unwrap_err();
        assert!(LARGEST.load(Ordering::Relaxed) < 1 << 20);
        let text = e.to_string();
        assert!(matches!(e, BagError::Damaged { offset: 8, .. }), "{text}");
        assert!(
            text.contains(&format!("claims {len} bytes but only 3 follow")),
            "{text}"
        );
        assert!(
            text.contains(&format!("huge_{opcode}_{len}.mcap")),
            "{text}"
        );
        // `bag info` says the same; recovery finds nothing to resume at and says so.
        assert!(bag::info(&path).is_err());
        let out = dir.join(format!("huge_{opcode}_{len}.out.mcap"));
        let r = recover_file(&path, &out).unwrap();
        assert_eq!(r.summary.message_count(), 0);
        assert!(r.stopped.unwrap().contains("no intact chunk"));
        assert!(LARGEST.load(Ordering::Relaxed) < 16 << 20);
    }
    // Within the file but above the configured cap.
    let path = dir.join("capped.mcap");
    let mut b = MAGIC.to_vec();
    b.push(0x05);
    b.extend(5000u64.to_le_bytes());
    b.extend(vec![0u8; 5000]);
    std::fs::write(&path, &b).unwrap();
    let options = ReadOptions {
        max_record_bytes: 4096,
        ..ReadOptions::default()
    };
    let e = read_file_with(&path, &options, |_, _, _| Ok(Flow::Continue)).unwrap_err();
    assert!(
        e.to_string()
            .contains("claims 5000 bytes, above the limit of 4096"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Chunk record start offsets of `bytes` (from the summary, independent of our reader).
fn chunk_spans(bytes: &[u8]) -> Vec<(u64, u64, u64, u64)> {
    let s = mcap::Summary::read(bytes).unwrap().expect("summary");
    s.chunk_indexes
        .iter()
        .map(|c| {
            (
                c.chunk_start_offset,
                c.chunk_length,
                c.message_start_time,
                c.message_end_time,
            )
        })
        .collect()
}

#[test]
fn a_chunk_claiming_a_huge_uncompressed_size_is_refused_without_allocating_it() {
    let dir = scratch("hostile_chunk");
    let path = dir.join("b.mcap");
    let sent = chunked_bag(&path, ChunkCompression::Zstd);
    let mut bytes = std::fs::read(&path).unwrap();
    let chunks = chunk_spans(&bytes);
    let (start, _, t0, _) = chunks[1];
    // Chunk body: start time, end time, uncompressed size (offset 16 in the body).
    let at = start as usize + 9 + 16;
    bytes[at..at + 8].copy_from_slice(&(1u64 << 45).to_le_bytes());
    std::fs::write(&path, &bytes).unwrap();
    LARGEST.store(0, Ordering::Relaxed);
    let mut got = 0u64;
    let scan = read_file(&path, |_, _, _| {
        got += 1;
        Ok(Flow::Continue)
    })
    .unwrap();
    assert!(LARGEST.load(Ordering::Relaxed) < 64 << 20);
    let why = scan.stopped.expect("stopped at the damaged chunk");
    assert!(why.contains(&format!("offset {start}")), "{why}");
    let before = sent.iter().filter(|s| s.log_time < t0).count() as u64;
    assert_eq!(got, before);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn recover_skips_a_corrupt_chunk_and_resumes_at_the_next() {
    for compression in [ChunkCompression::None, ChunkCompression::Zstd] {
        let dir = scratch("hostile_skip");
        let path = dir.join("b.mcap");
        let sent = chunked_bag(&path, compression);
        let mut bytes = std::fs::read(&path).unwrap();
        let chunks = chunk_spans(&bytes);
        assert!(chunks.len() >= 6, "{} chunks", chunks.len());
        // Flip bytes in the middle of the data of chunk 3 (its CRC no longer checks).
        let (start, len, t0, t1) = chunks[3];
        let mid = (start + len / 2) as usize;
        for b in &mut bytes[mid..mid + 4] {
            *b ^= 0x5a;
        }
        std::fs::write(&path, &bytes).unwrap();
        // Plain reading stops there.
        let scan = read_file(&path, |_, _, _| Ok(Flow::Continue)).unwrap();
        assert!(scan.stopped.is_some());
        assert!(!scan.finished);
        // Recovery skips that chunk only: every other message, in order, byte for byte.
        let out = dir.join("b.recovered.mcap");
        let r = recover_file(&path, &out).unwrap();
        assert_eq!(r.skipped.len(), 1, "{:?}", r.skipped);
        assert_eq!(r.skipped[0].offset, start);
        // Resumed exactly at the next chunk (the damaged one's message indexes skipped too).
        assert_eq!(r.skipped[0].offset + r.skipped[0].bytes, chunks[4].0);
        assert!(r.skipped[0].bytes >= len);
        assert_eq!(r.orphans, 0, "channels come from the summary");
        assert!(r.stopped.is_none(), "{:?}", r.stopped);
        assert!(r.was_finished);
        let want: Vec<&common::Sent> = sent
            .iter()
            .filter(|s| !(t0..=t1).contains(&s.log_time))
            .collect();
        assert!(want.len() < sent.len() && want.len() > sent.len() / 2);
        let mut i = 0;
        let back = read_file(&out, |c, h, d| {
            let e = want[i];
            assert_eq!(
                (c.topic.as_str(), h.log_time, d),
                (e.topic.as_str(), e.log_time, &e.data[..])
            );
            i += 1;
            Ok(Flow::Continue)
        })
        .unwrap();
        assert_eq!(i, want.len());
        assert!(back.finished && back.has_footer);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn channels_share_one_schema() {
    let dir = scratch("hostile_schema");
    let path = dir.join("b.mcap");
    let mut w = BagWriter::create(&path, WriterOptions::default()).unwrap();
    for topic in ["/a", "/b", "/c"] {
        let ch = w
            .add_channel(ChannelSpec {
                topic: topic.into(),
                type_name: "rosgraph_msgs/msg/Clock".into(),
                offers: vec![],
            })
            .unwrap();
        w.write(ch, 1, 1, &[0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0], 1)
            .unwrap();
    }
    w.finish().unwrap();
    let scan = read_file(&path, |_, _, _| Ok(Flow::Continue)).unwrap();
    let chans: Vec<_> = scan.channels.values().collect();
    assert_eq!(chans.len(), 3);
    assert!(Arc::ptr_eq(&chans[0].schema, &chans[1].schema));
    assert!(Arc::ptr_eq(&chans[0].schema, &chans[2].schema));
    assert_eq!(chans[0].type_name(), "rosgraph_msgs/msg/Clock");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn metadata_paths_must_stay_in_the_bag_directory() {
    let dir = scratch("hostile_meta");
    let outside = dir.join("outside.mcap");
    chunked_bag(&outside, ChunkCompression::Zstd);
    let bagdir = dir.join("bag");
    std::fs::create_dir_all(bagdir.join("sub")).unwrap();
    std::fs::copy(&outside, bagdir.join("sub/in.mcap")).unwrap();
    std::os::unix::fs::symlink(&outside, bagdir.join("link.mcap")).unwrap();
    let yaml = |name: &str| {
        format!(
            "rosbag2_bagfile_information:\n  version: 8\n  relative_file_paths:\n    - \"{name}\"\n"
        )
    };
    for (name, why) in [
        ("../outside.mcap", "`..` leaves the bag directory"),
        ("sub/../../outside.mcap", "`..` leaves the bag directory"),
        (
            outside.to_str().unwrap(),
            "an absolute path leaves the bag directory",
        ),
        ("link.mcap", "symbolic link"),
        (".", "not a file name"),
    ] {
        std::fs::write(bagdir.join("metadata.yaml"), yaml(name)).unwrap();
        let e = bag::resolve(&bagdir).unwrap_err().to_string();
        assert!(
            e.contains("metadata.yaml") && e.contains(why),
            "{name}: {e}"
        );
    }
    // A plain relative path inside the directory is fine.
    std::fs::write(bagdir.join("metadata.yaml"), yaml("sub/in.mcap")).unwrap();
    let files = bag::resolve(&bagdir).unwrap();
    assert_eq!(files.files, vec![bagdir.join("sub/in.mcap")]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A file bag cut in its last chunk.
fn cut_bag(path: &std::path::Path) {
    chunked_bag(path, ChunkCompression::Zstd);
    let bytes = std::fs::read(path).unwrap();
    let chunks = chunk_spans(&bytes);
    let (start, len, _, _) = chunks[chunks.len() - 1];
    std::fs::write(path, &bytes[..(start + len / 2) as usize]).unwrap();
}

#[test]
fn recover_writes_a_new_file_unless_in_place() {
    let dir = scratch("hostile_inplace");
    let path = dir.join("cut.mcap");
    cut_bag(&path);
    let original = std::fs::read(&path).unwrap();
    let done = recover(&path, &RecoverOptions::default()).unwrap();
    let out = dir.join("cut.recovered.mcap");
    assert_eq!(done[0].output, out);
    assert_eq!(
        std::fs::read(&path).unwrap(),
        original,
        "the original is untouched"
    );
    assert!(bag::info(&out).unwrap().finished());
    // A second run does not overwrite the first output.
    let e = recover(&path, &RecoverOptions::default()).unwrap_err();
    assert!(e.to_string().contains("exists already"), "{e}");
    // --in-place replaces the original (and leaves no temporary file).
    let options = RecoverOptions {
        in_place: true,
        ..RecoverOptions::default()
    };
    let done = recover(&path, &options).unwrap();
    assert_eq!(done[0].output, path);
    let info = bag::info(&path).unwrap();
    assert!(info.finished() && info.scans[0].has_footer);
    assert_eq!(
        info.summary.message_count(),
        bag::info(&out).unwrap().summary.message_count()
    );
    assert!(!dir.join("cut.mcap.recovering").exists());
    // Both an output and --in-place: refused.
    let both = RecoverOptions {
        in_place: true,
        output: Some(dir.join("x.mcap")),
        ..RecoverOptions::default()
    };
    assert!(recover(&path, &both).is_err());

    // A directory goes to DIR.recovered with its own metadata.yaml; the original stays.
    let bagdir = dir.join("run");
    std::fs::create_dir_all(&bagdir).unwrap();
    cut_bag(&bagdir.join("run_0.mcap"));
    let original = std::fs::read(bagdir.join("run_0.mcap")).unwrap();
    recover(&bagdir, &RecoverOptions::default()).unwrap();
    let out = dir.join("run.recovered");
    assert_eq!(std::fs::read(bagdir.join("run_0.mcap")).unwrap(), original);
    assert!(!bagdir.join("metadata.yaml").exists());
    let info = bag::info(&out).unwrap();
    assert!(info.files.has_metadata && info.finished());
    assert_eq!(info.files.files, vec![out.join("run_0.mcap")]);
    std::fs::remove_dir_all(&dir).unwrap();
}
