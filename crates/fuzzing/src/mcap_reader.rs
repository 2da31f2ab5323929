//! Bag reading and `bag recover` on arbitrary bytes: the record-by-record reader (length
//! fields checked against the file and the cap before allocating, chunks CRC-checked,
//! schemas shared), resynchronisation after damage, recovery into a new file, and the
//! confinement of `metadata.yaml` paths.
//!
//! Input: byte 0 holds flags: bit 0 reads with a small record cap (64 KiB) instead of the
//! default; bit 1 treats the rest as a bag directory's `metadata.yaml` (next to one empty
//! `.mcap`) instead of an MCAP file. Checked: no panic, no unbounded allocation; the message
//! count equals the callbacks made and every message's channel is known; `recover` of the
//! file writes a finished file (summary and footer) holding exactly the messages a
//! damage-skipping read delivers, in order, byte for byte; a directory resolves only to
//! files inside it.

use std::path::{Path, PathBuf};

use riskmerge_recorder::bag::resolve;
use riskmerge_recorder::reader::{Flow, ReadOptions, read_file_with};
use riskmerge_recorder::recover::recover_file_with;

/// A scratch directory of this process (libFuzzer runs one input at a time per process).
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("riskmerge_fuzz_mcap_{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    dir
}

type Seen = Vec<(String, u64, Vec<u8>)>;

fn read_all(path: &Path, options: &ReadOptions) -> Option<(Seen, u64)> {
    let mut seen: Seen = Vec::new();
    let scan = read_file_with(path, options, |c, h, d| {
        seen.push((c.topic.clone(), h.log_time, d.to_vec()));
        Ok(Flow::Continue)
    })
    .ok()?;
    assert_eq!(scan.messages, seen.len() as u64, "message count");
    Some((seen, scan.messages))
}

fn mcap_file(dir: &Path, bytes: &[u8], options: ReadOptions) {
    let input = dir.join("in.mcap");
    let output = dir.join("out.mcap");
    let _ = std::fs::remove_file(&output);
    if std::fs::write(&input, bytes).is_err() {
        return;
    }
    // Stop at damage, then skip it: the skipping read sees at least as much.
    let plain = read_all(&input, &options);
    let skipping = ReadOptions {
        skip_damage: true,
        ..options
    };
    let skipped = read_all(&input, &skipping);
    if let (Some((p, _)), Some((s, _))) = (&plain, &skipped) {
        assert!(s.len() >= p.len(), "skipping read lost messages");
        assert_eq!(
            &s[..p.len()],
            &p[..],
            "skipping read differs before the damage"
        );
    }
    match recover_file_with(&input, &output, &options) {
        Ok(r) => {
            let (want, _) = skipped.expect("recover succeeded where the skipping read failed");
            assert_eq!(r.summary.message_count(), want.len() as u64);
            let back = read_all(&output, &ReadOptions::default()).expect("recovered file reads");
            assert_eq!(back.0, want, "recovered messages");
            let mut scan_finished = false;
            let mut footer = false;
            if let Ok(s) = read_file_with(&output, &ReadOptions::default(), |_, _, _| {
                Ok(Flow::Continue)
            }) {
                scan_finished = s.finished;
                footer = s.has_footer;
            }
            assert!(scan_finished && footer, "recovered file is not finished");
        }
        Err(_) => assert!(
            skipped.is_none(),
            "recover failed where the skipping read did not"
        ),
    }
}

fn bag_dir(dir: &Path, yaml: &[u8]) {
    let bag = dir.join("bag");
    let _ = std::fs::remove_dir_all(&bag);
    if std::fs::create_dir_all(&bag).is_err()
        || std::fs::write(bag.join("metadata.yaml"), yaml).is_err()
        || std::fs::write(bag.join("a.mcap"), b"").is_err()
    {
        return;
    }
    if let Ok(files) = resolve(&bag) {
        let root = bag.canonicalize().expect("bag directory");
        for f in &files.files {
            // Lexically inside, and not through a link (none exists here).
            assert!(
                f.starts_with(&bag),
                "{} outside {}",
                f.display(),
                bag.display()
            );
            let rel = f.strip_prefix(&bag).expect("prefix");
            assert!(
                rel.components().all(|c| matches!(
                    c,
                    std::path::Component::Normal(_) | std::path::Component::CurDir
                )),
                "{}",
                rel.display()
            );
            if let Ok(c) = f.canonicalize() {
                assert!(c.starts_with(&root));
            }
        }
    }
}

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let Some((&flags, rest)) = data.split_first() else {
        return;
    };
    let options = ReadOptions {
        max_record_bytes: if flags & 1 != 0 {
            64 << 10
        } else {
            ReadOptions::default().max_record_bytes
        },
        skip_damage: false,
    };
    let dir = scratch();
    if flags & 2 != 0 {
        bag_dir(&dir, rest);
    } else {
        mcap_file(&dir, rest, options);
    }
}
