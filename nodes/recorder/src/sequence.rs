//! Loss accounting from the DDS writers' sequence numbers.
//!
//! Every DDS writer numbers its samples 1, 2, 3, … (RTPS §8.3.5.4). A recorder that got the
//! samples `first..=last` of a writer with none missing has exactly `last - first + 1` of
//! them; every number short of that is a sample the writer sent that never reached the bag
//! (`gaps`), and `first - 1` samples were written before the recorder was matched
//! (`before_first`). So the publishers' own counts can be checked from the bag side without
//! asking the publishers: a writer that published `n` samples and lost none to the recorder
//! shows `first == 1`, `last == n`, `gaps == 0`.

use std::collections::BTreeMap;

/// What one writer's samples looked like on arrival.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriterSpan {
    /// Lowest sequence number received.
    pub first: i64,
    /// Highest sequence number received.
    pub last: i64,
    /// Samples received (duplicates included; reliable DDS does not duplicate).
    pub received: u64,
}

impl WriterSpan {
    /// Sequence numbers in `first..=last` that never arrived.
    pub fn gaps(&self) -> u64 {
        let span = u64::try_from(self.last - self.first + 1).unwrap_or(0);
        span.saturating_sub(self.received)
    }

    /// Samples the writer wrote before the first one received (`first - 1`; 0 when the
    /// recorder got the writer's very first sample).
    pub fn before_first(&self) -> u64 {
        u64::try_from(self.first - 1).unwrap_or(0)
    }
}

/// Per-writer spans of one topic, keyed by the writer's id (any ordered key: a GID).
#[derive(Debug, Clone, Default)]
pub struct SequenceTracker<K: Ord> {
    writers: BTreeMap<K, WriterSpan>,
}

impl<K: Ord> SequenceTracker<K> {
    /// An empty tracker.
    pub fn new() -> Self {
        Self {
            writers: BTreeMap::new(),
        }
    }

    /// Notes the arrival of sample `seq` of writer `key`.
    pub fn note(&mut self, key: K, seq: i64) {
        self.writers
            .entry(key)
            .and_modify(|w| {
                w.first = w.first.min(seq);
                w.last = w.last.max(seq);
                w.received += 1;
            })
            .or_insert(WriterSpan {
                first: seq,
                last: seq,
                received: 1,
            });
    }

    /// Every writer seen, in key order.
    pub fn writers(&self) -> impl Iterator<Item = (&K, &WriterSpan)> {
        self.writers.iter()
    }

    /// Sum of the writers' gaps: samples lost between publisher and bag.
    pub fn gaps(&self) -> u64 {
        self.writers.values().map(WriterSpan::gaps).sum()
    }

    /// Sum of the writers' samples written before the recorder received any.
    pub fn before_first(&self) -> u64 {
        self.writers.values().map(WriterSpan::before_first).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contiguous_from_one_has_no_gaps() {
        let mut t = SequenceTracker::new();
        for s in 1..=5 {
            t.note(7u8, s);
        }
        let (k, w) = t.writers().next().unwrap();
        assert_eq!(*k, 7);
        assert_eq!(
            *w,
            WriterSpan {
                first: 1,
                last: 5,
                received: 5
            }
        );
        assert_eq!((t.gaps(), t.before_first()), (0, 0));
    }

    #[test]
    fn missing_numbers_and_late_start_are_counted_per_writer() {
        let mut t = SequenceTracker::new();
        // Writer 1: 3, 4, 6, 9 -> span 3..=9 (7 numbers), 4 received: 3 gaps, 2 before.
        for s in [3, 4, 6, 9] {
            t.note(1u8, s);
        }
        // Writer 2: 1, 2 -> nothing lost.
        for s in [1, 2] {
            t.note(2u8, s);
        }
        assert_eq!(t.gaps(), 3);
        assert_eq!(t.before_first(), 2);
        let spans: Vec<_> = t.writers().map(|(k, w)| (*k, w.gaps())).collect();
        assert_eq!(spans, vec![(1, 3), (2, 0)]);
    }

    #[test]
    fn out_of_order_arrival_still_spans_correctly() {
        let mut t = SequenceTracker::new();
        for s in [2, 1, 4, 3] {
            t.note((), s);
        }
        let (_, w) = t.writers().next().unwrap();
        assert_eq!((w.first, w.last, w.received, w.gaps()), (1, 4, 4, 0));
    }
}
