//! Counters of inputs rejected at the boundary, for the node's diagnostics.

use serde::{Deserialize, Serialize};

/// Why an input (a message, or one track of a radar message) was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Reason {
    /// A field is NaN or infinite.
    NonFinite,
    /// A value is outside its plausible range (named in the detail).
    Absurd,
    /// The sensor's frame id (`header.frame_id`; an odometry's `child_frame_id`) is empty.
    EmptyFrameId,
    /// The sensor's frame id is not a configured sensor frame.
    UnknownFrameId,
    /// `header.stamp.nanosec` ≥ 10⁹.
    BadStamp,
    /// The stamp is not later than the previous accepted one of the same sensor.
    StampNotIncreasing,
    /// The stamp is too far after `now`.
    FutureStamp,
    /// The stamp is too far before `now`.
    StaleStamp,
    /// A radar message holds more tracks than allowed.
    TooManyTracks,
    /// A GPS fix without a position (status NO_FIX or unknown).
    NoFix,
    /// `now` was not finite or went backwards (the step's inputs were ignored).
    BadClock,
}

impl Reason {
    /// Every reason, in counter order.
    pub const ALL: [Reason; 11] = [
        Reason::NonFinite,
        Reason::Absurd,
        Reason::EmptyFrameId,
        Reason::UnknownFrameId,
        Reason::BadStamp,
        Reason::StampNotIncreasing,
        Reason::FutureStamp,
        Reason::StaleStamp,
        Reason::TooManyTracks,
        Reason::NoFix,
        Reason::BadClock,
    ];

    /// Snake-case name for diagnostics key/value pairs.
    pub fn name(self) -> &'static str {
        match self {
            Reason::NonFinite => "non_finite",
            Reason::Absurd => "absurd",
            Reason::EmptyFrameId => "empty_frame_id",
            Reason::UnknownFrameId => "unknown_frame_id",
            Reason::BadStamp => "bad_stamp",
            Reason::StampNotIncreasing => "stamp_not_increasing",
            Reason::FutureStamp => "future_stamp",
            Reason::StaleStamp => "stale_stamp",
            Reason::TooManyTracks => "too_many_tracks",
            Reason::NoFix => "no_fix",
            Reason::BadClock => "bad_clock",
        }
    }
}

/// One rejection with a human-readable detail naming the source and field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rejection {
    /// Why.
    pub reason: Reason,
    /// E.g. `radar_front track 3: velocity.x = NaN`.
    pub detail: String,
}

/// Totals per reason since start, and the rejections of the last step (at most
/// [`Rejections::RECENT_MAX`], for a rate-limited WARN).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Rejections {
    counts: [u64; Reason::ALL.len()],
    recent: Vec<Rejection>,
    recent_dropped: u64,
}

impl Rejections {
    /// Most details kept per step.
    pub const RECENT_MAX: usize = 16;

    pub(crate) fn start_step(&mut self) {
        self.recent.clear();
        self.recent_dropped = 0;
    }

    pub(crate) fn add(&mut self, reason: Reason, detail: impl FnOnce() -> String) {
        let i = Reason::ALL.iter().position(|&r| r == reason).unwrap_or(0);
        self.counts[i] = self.counts[i].saturating_add(1);
        if self.recent.len() < Self::RECENT_MAX {
            self.recent.push(Rejection {
                reason,
                detail: detail(),
            });
        } else {
            self.recent_dropped += 1;
        }
    }

    /// Total rejections for `reason` since start.
    pub fn count(&self, reason: Reason) -> u64 {
        Reason::ALL
            .iter()
            .position(|&r| r == reason)
            .map_or(0, |i| self.counts[i])
    }

    /// Total over every reason.
    pub fn total(&self) -> u64 {
        self.counts.iter().fold(0u64, |a, &b| a.saturating_add(b))
    }

    /// `(name, count)` per reason, for diagnostics.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, u64)> + '_ {
        Reason::ALL
            .iter()
            .zip(self.counts.iter())
            .map(|(r, &c)| (r.name(), c))
    }

    /// The rejections of the last step, and how many more were not kept.
    pub fn recent(&self) -> (&[Rejection], u64) {
        (&self.recent, self.recent_dropped)
    }
}
