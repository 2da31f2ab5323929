//! Deterministic non-default sample values of every message type, for tests and for the
//! `riskmerge-msg-samples` tool that cross-checks the CDR bytes with PyPI `rosbags`.
//!
//! `Sample::sample(k)` derives every field from `k` and the field's position, so distinct
//! fields get distinct values, sequences are non-empty, and bounded strings respect their
//! bound. Floats are non-dyadic (k/3), integers use the high bits of wide types, strings
//! contain non-ASCII text, so that encoding mistakes show.

/// A deterministic value built from a seed `k`.
pub trait Sample {
    /// The sample for seed `k`.
    fn sample(k: u32) -> Self;
}

impl Sample for bool {
    fn sample(k: u32) -> Self {
        k % 2 == 1
    }
}

macro_rules! unsigned_sample {
    ($($t:ty),*) => {$(
        impl Sample for $t {
            fn sample(k: u32) -> Self {
                // Spread k over the type's width: 0x..a5 pattern in the high byte.
                let v = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - <$t>::BITS);
                (v as $t) | 1
            }
        }
    )*};
}
unsigned_sample!(u8, u16, u32, u64);

macro_rules! signed_sample {
    ($($t:ty => $u:ty),*) => {$(
        impl Sample for $t {
            fn sample(k: u32) -> Self {
                let v = <$u as Sample>::sample(k) as $t;
                if k % 2 == 0 { v.wrapping_neg() } else { v }
            }
        }
    )*};
}
signed_sample!(i8 => u8, i16 => u16, i32 => u32, i64 => u64);

impl Sample for f64 {
    fn sample(k: u32) -> Self {
        f64::from(k) / 3.0 - 1.25
    }
}

impl Sample for f32 {
    fn sample(k: u32) -> Self {
        (k as f32) / 3.0 - 1.25
    }
}

impl Sample for String {
    fn sample(k: u32) -> Self {
        format!("s{k} Spur \u{e4}\u{df}")
    }
}

/// A string of at most `bound` characters (and bytes) for `string<=bound` fields.
pub fn bounded_string(k: u32, bound: u64) -> String {
    let full = format!("b{k}-bounded");
    full.chars().take(bound.min(64) as usize).collect()
}

/// Length of a sample sequence: 1 to 3 elements, at most `bound`.
pub fn sequence_len(k: u32, bound: u64) -> u32 {
    let len = u64::from(1 + k % 3);
    len.min(bound) as u32
}
