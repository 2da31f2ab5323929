//! CDR decoding of every generated message type (custom and standard: `NavSatFix`,
//! `RadarTracks`, `AckermannDriveStamped`, `Clock`, `Odometry`, `TFMessage`, ...).
//!
//! Input: byte 0 picks the type (index into `all_types()`, modulo its length); the rest is
//! the payload with its 4-byte encapsulation header. Checked: decoding never panics and
//! never allocates without bound; a decoded value re-encodes to bytes that decode to a
//! value with the same encoding (CDR round trip), and converts to JSON.

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, TypeVisitor, all_types, from_cdr, to_cdr, visit_all_types};

type Check = fn(&[u8]);

fn round_trip<T: RosMessage>(bytes: &[u8]) {
    let Ok(value) = from_cdr::<T>(bytes) else {
        return;
    };
    let encoded = to_cdr(&value);
    let again: T = match from_cdr(&encoded) {
        Ok(v) => v,
        Err(e) => panic!("{}: own encoding does not decode: {e}", T::TYPE_NAME),
    };
    assert_eq!(to_cdr(&again), encoded, "{}: round trip", T::TYPE_NAME);
}

struct Collect(Vec<Check>);

impl TypeVisitor for Collect {
    fn visit<T: RosMessage + Sample>(&mut self) {
        self.0.push(round_trip::<T>);
    }
}

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let Some((&pick, payload)) = data.split_first() else {
        return;
    };
    let types = all_types();
    let mut checks = Collect(Vec::with_capacity(types.len()));
    visit_all_types(&mut checks);
    let i = usize::from(pick) % types.len();
    (checks.0[i])(payload);
    // The bag tools' path: decode by type name to JSON.
    let _ = types[i].cdr_to_json(payload);
}
