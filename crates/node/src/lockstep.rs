//! Stamp bookkeeping: each stage runs once per input stamp; inputs of several streams are
//! joined by stamp (lockstep) or paired with the newest other input (real time).

use std::collections::BTreeMap;

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_ros::clock::from_msg_time;

/// Buffered samples per stream beyond which the oldest are dropped.
pub const MAX_BUFFERED: usize = 256;

/// A stamp in nanoseconds.
pub fn stamp_ns(t: &Time) -> i64 {
    from_msg_time(t).nanos()
}

/// How a new input stamp relates to what the node already processed.
#[derive(Debug, PartialEq)]
pub enum Seen<'a, O> {
    /// Newer than anything processed: run the stage.
    Fresh,
    /// The stamp just processed (a resend): re-publish these outputs.
    Repeat(&'a O),
    /// Older: ignore.
    Old,
}

/// The last processed stamp and its outputs.
#[derive(Debug, Clone)]
pub struct Progress<O> {
    last: Option<(i64, O)>,
}

impl<O> Default for Progress<O> {
    fn default() -> Self {
        Progress { last: None }
    }
}

impl<O> Progress<O> {
    /// Classifies stamp `ns`.
    pub fn seen(&self, ns: i64) -> Seen<'_, O> {
        match &self.last {
            None => Seen::Fresh,
            Some((l, _)) if ns > *l => Seen::Fresh,
            Some((l, o)) if ns == *l => Seen::Repeat(o),
            Some(_) => Seen::Old,
        }
    }

    /// Records the outputs of stamp `ns`.
    pub fn done(&mut self, ns: i64, outputs: O) {
        self.last = Some((ns, outputs));
    }

    /// The last processed stamp.
    pub fn last_stamp(&self) -> Option<i64> {
        self.last.as_ref().map(|(s, _)| *s)
    }
}

/// A primary sample with the newest secondary sample (and their stamps).
pub type Latest<A, B> = (i64, A, Option<(i64, B)>);

/// Joins a primary stream with a secondary one by stamp.
#[derive(Debug, Clone)]
pub struct Join<A, B> {
    primary: BTreeMap<i64, A>,
    secondary: BTreeMap<i64, B>,
    newest_secondary: Option<(i64, B)>,
}

impl<A, B> Default for Join<A, B> {
    fn default() -> Self {
        Join {
            primary: BTreeMap::new(),
            secondary: BTreeMap::new(),
            newest_secondary: None,
        }
    }
}

fn bounded<T>(m: &mut BTreeMap<i64, T>) {
    while m.len() > MAX_BUFFERED {
        m.pop_first();
    }
}

impl<A, B: Clone> Join<A, B> {
    /// Buffers a primary sample (a later sample of the same stamp replaces it).
    pub fn push_primary(&mut self, ns: i64, a: A) {
        self.primary.insert(ns, a);
        bounded(&mut self.primary);
    }

    /// Buffers a secondary sample.
    pub fn push_secondary(&mut self, ns: i64, b: B) {
        if self.newest_secondary.as_ref().is_none_or(|(n, _)| ns >= *n) {
            self.newest_secondary = Some((ns, b.clone()));
        }
        self.secondary.insert(ns, b);
        bounded(&mut self.secondary);
    }

    /// Lockstep: the oldest primary stamp whose secondary of the same stamp is there,
    /// with both samples; everything up to that stamp is dropped.
    pub fn next_matched(&mut self) -> Option<(i64, A, B)> {
        let ns = *self
            .primary
            .keys()
            .find(|k| self.secondary.contains_key(k))?;
        let a = self.primary.remove(&ns)?;
        let b = self.secondary.remove(&ns)?;
        self.primary.retain(|k, _| *k > ns);
        self.secondary.retain(|k, _| *k > ns);
        Some((ns, a, b))
    }

    /// Real time: the newest primary sample (older ones dropped) with the newest secondary.
    pub fn next_latest(&mut self) -> Option<Latest<A, B>> {
        let (ns, a) = self.primary.pop_last()?;
        self.primary.clear();
        self.secondary.clear();
        Some((ns, a, self.newest_secondary.clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_runs_each_stamp_once() {
        let mut p = Progress::default();
        assert_eq!(p.seen(10), Seen::Fresh);
        p.done(10, "out10");
        assert_eq!(p.seen(10), Seen::Repeat(&"out10"));
        assert_eq!(p.seen(5), Seen::Old);
        assert_eq!(p.seen(11), Seen::Fresh);
        assert_eq!(p.last_stamp(), Some(10));
    }

    #[test]
    fn join_matches_by_stamp_in_any_arrival_order() {
        let mut j: Join<&str, u32> = Join::default();
        j.push_secondary(20, 2);
        j.push_primary(10, "a10");
        assert!(j.next_matched().is_none());
        j.push_primary(20, "a20");
        // 20 is matched; the unmatched 10 is dropped with it.
        assert_eq!(j.next_matched(), Some((20, "a20", 2)));
        assert!(j.next_matched().is_none());
        j.push_primary(30, "a30");
        j.push_secondary(30, 3);
        assert_eq!(j.next_matched(), Some((30, "a30", 3)));
    }

    #[test]
    fn join_latest_pairs_with_newest_secondary() {
        let mut j: Join<&str, u32> = Join::default();
        assert!(j.next_latest().is_none());
        j.push_primary(10, "a10");
        assert_eq!(j.next_latest(), Some((10, "a10", None)));
        j.push_secondary(10, 1);
        j.push_secondary(5, 0); // older: not the newest
        j.push_primary(20, "a20");
        j.push_primary(30, "a30");
        assert_eq!(j.next_latest(), Some((30, "a30", Some((10, 1)))));
        assert!(j.next_latest().is_none());
    }

    #[test]
    fn buffers_are_bounded() {
        let mut j: Join<u32, u32> = Join::default();
        for k in 0..(MAX_BUFFERED as i64 + 10) {
            j.push_primary(k, 0);
        }
        j.push_secondary(5, 0);
        // Stamp 5 was evicted (oldest first), so nothing matches.
        assert!(j.next_matched().is_none());
    }
}
