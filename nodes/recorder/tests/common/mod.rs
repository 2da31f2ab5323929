//! Shared test helpers: a scratch directory and a bag of sample messages of every type.

#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicU32, Ordering};

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, TypeVisitor, to_cdr, visit_all_types};

/// A fresh, empty directory under the system temp dir.
pub fn scratch(tag: &str) -> PathBuf {
    static N: AtomicU32 = AtomicU32::new(0);
    let dir = std::env::temp_dir().join(format!(
        "riskmerge_recorder_{tag}_{}_{}",
        std::process::id(),
        N.fetch_add(1, Ordering::SeqCst)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// One message to write: topic, type, hash, log time, bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Sent {
    pub topic: String,
    pub type_name: &'static str,
    pub type_hash: &'static str,
    pub log_time: u64,
    pub data: Vec<u8>,
}

struct Collect {
    seeds: u32,
    out: Vec<Sent>,
}

impl TypeVisitor for Collect {
    fn visit<T: RosMessage + Sample>(&mut self) {
        for k in 0..self.seeds {
            self.out.push(Sent {
                topic: format!("/samples/{}/{}", T::package(), T::name()),
                type_name: T::TYPE_NAME,
                type_hash: T::TYPE_HASH,
                log_time: 0,
                data: to_cdr(&T::sample(k)),
            });
        }
    }
}

/// `seeds` samples of every generated type, interleaved by seed, log times 1 ms apart from
/// 1_700_000_000 s.
pub fn samples(seeds: u32) -> Vec<Sent> {
    let mut c = Collect {
        seeds,
        out: Vec::new(),
    };
    visit_all_types(&mut c);
    // Interleave topics: order by seed index within each type, then type.
    let mut indexed: Vec<(u32, usize, Sent)> = c
        .out
        .into_iter()
        .enumerate()
        .map(|(i, s)| ((i as u32) % seeds, i, s))
        .collect();
    indexed.sort_by_key(|(k, i, _)| (*k, *i));
    indexed
        .into_iter()
        .enumerate()
        .map(|(j, (_, _, mut s))| {
            s.log_time = 1_700_000_000_000_000_000 + (j as u64) * 1_000_000;
            s
        })
        .collect()
}
