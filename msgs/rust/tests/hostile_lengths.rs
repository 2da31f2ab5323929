//! Sequence length prefixes far beyond the payload (a hostile or corrupt sender claiming
//! 4 billion radar tracks in 80 bytes) are errors, and decoding them allocates memory in
//! proportion to the payload, not to the claimed length.
//!
//! The test binary counts live heap bytes with its own global allocator; it has a single
//! test so that no other test allocates meanwhile.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use riskmerge_msgs::diagnostic_msgs::msg::{DiagnosticArray, DiagnosticStatus};
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::TrafficState;
use riskmerge_msgs::{CdrError, RosMessage, from_cdr, to_cdr};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded unchanged to the system allocator.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::SeqCst) + layout.size();
            PEAK.fetch_max(now, Ordering::SeqCst);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `alloc` above with this layout.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::SeqCst);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Peak extra heap bytes while decoding `bytes` as `T`, and whether it failed as malformed.
fn decode_peak<T: RosMessage>(bytes: &[u8]) -> (usize, bool) {
    let base = LIVE.load(Ordering::SeqCst);
    PEAK.store(base, Ordering::SeqCst);
    let malformed = matches!(from_cdr::<T>(bytes), Err(CdrError::Malformed { .. }));
    (PEAK.load(Ordering::SeqCst) - base, malformed)
}

/// The encoding of `value` (whose last 4 bytes are an empty sequence's count) with that
/// count replaced by `count`, and `padding` zero bytes appended.
fn claim<T: RosMessage>(value: &T, count: u32, padding: usize) -> Vec<u8> {
    let mut b = to_cdr(value);
    let n = b.len();
    b[n - 4..].copy_from_slice(&count.to_le_bytes());
    b.extend(std::iter::repeat_n(0u8, padding));
    b
}

/// Decoding a few hundred bytes may use at most this much heap (the decoder's
/// preallocation cap is 1 MiB per sequence; two nested sequences at most).
const LIMIT: usize = 4 << 20;

#[test]
fn huge_sequence_lengths_fail_without_huge_allocations() {
    let mut cases: Vec<(&str, usize, bool)> = Vec::new();
    for count in [u32::MAX, 0x8000_0000, 1 << 20] {
        let radar = claim(&RadarTracks::default(), count, 80);
        let (peak, bad) = decode_peak::<RadarTracks>(&radar);
        cases.push(("RadarTracks.tracks", peak, bad));
        let traffic = claim(&TrafficState::default(), count, 80);
        let (peak, bad) = decode_peak::<TrafficState>(&traffic);
        cases.push(("TrafficState.vehicles", peak, bad));
        let diag = claim(&DiagnosticArray::default(), count, 80);
        let (peak, bad) = decode_peak::<DiagnosticArray>(&diag);
        cases.push(("DiagnosticArray.status", peak, bad));
        // Nested: one status whose `values` claims `count` key-value pairs.
        let nested = DiagnosticArray {
            status: vec![DiagnosticStatus::default()],
            ..DiagnosticArray::default()
        };
        let (peak, bad) = decode_peak::<DiagnosticArray>(&claim(&nested, count, 80));
        cases.push(("DiagnosticArray.status[0].values", peak, bad));
    }
    for (what, peak, malformed) in cases {
        assert!(malformed, "{what}: a truncated sequence must be malformed");
        assert!(
            peak < LIMIT,
            "{what}: decoding 100 bytes allocated {peak} bytes"
        );
    }
}
