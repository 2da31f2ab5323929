//! The TraCI wire format: big-endian scalars, length-prefixed strings, typed values and the
//! command framing (`[len:u8][id][content]`, or `[0][len:i32][id][content]` when the command
//! is longer than 255 bytes; a message is `[total len:i32][commands…]`).

use crate::sumo::error::SumoError;

/// The largest TraCI message accepted from SUMO (its answers to riskmerge are a few KB: a
/// step's subscriptions of a few hundred vehicles).
pub const MAX_MESSAGE_BYTES: usize = 16 << 20;
/// How deep compound values may nest (SUMO's own values nest at most 2 levels).
pub const MAX_VALUE_DEPTH: usize = 8;

/// Type tags of typed values.
pub(crate) mod tag {
    pub const POSITION_2D: u8 = 0x01;
    pub const UBYTE: u8 = 0x07;
    pub const BYTE: u8 = 0x08;
    pub const INTEGER: u8 = 0x09;
    pub const DOUBLE: u8 = 0x0B;
    pub const STRING: u8 = 0x0C;
    pub const STRINGLIST: u8 = 0x0E;
    pub const COMPOUND: u8 = 0x0F;
}

/// A typed TraCI value (the subset riskmerge reads and writes).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `0x07`.
    UByte(u8),
    /// `0x08`.
    Byte(i8),
    /// `0x09`.
    Int(i32),
    /// `0x0B`.
    Double(f64),
    /// `0x0C`.
    Str(String),
    /// `0x0E`.
    StrList(Vec<String>),
    /// `0x01`: x, y.
    Pos2D(f64, f64),
    /// `0x0F`: the items, each typed.
    Compound(Vec<Value>),
}

/// Appends raw fields to a buffer.
#[derive(Debug, Default, Clone)]
pub(crate) struct Writer {
    pub buf: Vec<u8>,
}

impl Writer {
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.buf.push(v);
        self
    }
    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.buf.extend_from_slice(&v.to_be_bytes());
        self
    }
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.buf.extend_from_slice(&v.to_be_bytes());
        self
    }
    /// A raw string: `[len:i32][utf-8 bytes]`.
    pub fn str(&mut self, s: &str) -> &mut Self {
        self.i32(len_i32(s.len()));
        self.buf.extend_from_slice(s.as_bytes());
        self
    }
    /// A typed value: `[tag][payload]`.
    pub fn value(&mut self, v: &Value) -> &mut Self {
        match v {
            Value::UByte(b) => self.u8(tag::UBYTE).u8(*b),
            Value::Byte(b) => self.u8(tag::BYTE).u8(b.to_be_bytes()[0]),
            Value::Int(i) => self.u8(tag::INTEGER).i32(*i),
            Value::Double(d) => self.u8(tag::DOUBLE).f64(*d),
            Value::Str(s) => self.u8(tag::STRING).str(s),
            Value::StrList(l) => {
                self.u8(tag::STRINGLIST).i32(len_i32(l.len()));
                for s in l {
                    self.str(s);
                }
                self
            }
            Value::Pos2D(x, y) => self.u8(tag::POSITION_2D).f64(*x).f64(*y),
            Value::Compound(items) => {
                self.u8(tag::COMPOUND).i32(len_i32(items.len()));
                for it in items {
                    self.value(it);
                }
                self
            }
        }
    }
}

fn len_i32(n: usize) -> i32 {
    // TraCI lengths are i32; anything we send is far below 2 GiB.
    i32::try_from(n).unwrap_or(i32::MAX)
}

/// Frames one command: the short form up to 255 bytes, the extended form above.
pub(crate) fn frame_command(id: u8, content: &[u8]) -> Vec<u8> {
    let short = content.len() + 2;
    let mut out = Vec::with_capacity(short + 4);
    if short <= 255 {
        out.push(short as u8);
    } else {
        out.push(0);
        out.extend_from_slice(&len_i32(short + 4).to_be_bytes());
    }
    out.push(id);
    out.extend_from_slice(content);
    out
}

/// Frames a message of already framed commands: `[total len:i32][commands]`.
pub(crate) fn frame_message(commands: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(commands.len() + 4);
    out.extend_from_slice(&len_i32(commands.len() + 4).to_be_bytes());
    out.extend_from_slice(commands);
    out
}

/// Reads fields from a received message (without its 4-byte total length).
#[derive(Debug, Clone)]
pub(crate) struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(buf: &'a [u8]) -> Self {
        Reader { buf, pos: 0 }
    }

    pub fn remaining(&self) -> usize {
        self.buf.len() - self.pos
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], SumoError> {
        if self.remaining() < n {
            return Err(SumoError::Protocol(format!(
                "message truncated: wanted {n} bytes at offset {}, {} left",
                self.pos,
                self.remaining()
            )));
        }
        let s = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    pub fn u8(&mut self) -> Result<u8, SumoError> {
        Ok(self.take(1)?[0])
    }

    pub fn i32(&mut self) -> Result<i32, SumoError> {
        let b = self.take(4)?;
        Ok(i32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    }

    pub fn f64(&mut self) -> Result<f64, SumoError> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_be_bytes(a))
    }

    fn count(&mut self, what: &str) -> Result<usize, SumoError> {
        let n = self.i32()?;
        usize::try_from(n).map_err(|_| SumoError::Protocol(format!("negative {what} {n}")))
    }

    /// A count of items that take at least `min_item` bytes each: more than the rest of the
    /// message can hold is an error (before anything is allocated for them).
    pub fn item_count(&mut self, what: &str, min_item: usize) -> Result<usize, SumoError> {
        let at = self.pos;
        let n = self.count(what)?;
        let room = self.remaining() / min_item.max(1);
        if n > room {
            return Err(SumoError::Protocol(format!(
                "{what} {n} at offset {at}: the {} byte(s) left hold at most {room}",
                self.remaining()
            )));
        }
        Ok(n)
    }

    pub fn str(&mut self) -> Result<String, SumoError> {
        let n = self.count("string length")?;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec())
            .map_err(|_| SumoError::Protocol("string is not UTF-8".to_string()))
    }

    /// A command's length field (short or extended); returns the content length after the
    /// length field itself (i.e. id + content).
    pub fn command_length(&mut self) -> Result<usize, SumoError> {
        let short = self.u8()?;
        if short != 0 {
            return Ok(usize::from(short) - 1);
        }
        let long = self.count("command length")?;
        long.checked_sub(5)
            .ok_or_else(|| SumoError::Protocol(format!("extended length {long} < 5")))
    }

    /// A typed value (compounds nested at most [`MAX_VALUE_DEPTH`] deep).
    pub fn value(&mut self) -> Result<Value, SumoError> {
        self.value_at(0)
    }

    fn value_at(&mut self, depth: usize) -> Result<Value, SumoError> {
        let t = self.u8()?;
        Ok(match t {
            tag::UBYTE => Value::UByte(self.u8()?),
            tag::BYTE => Value::Byte(i8::from_be_bytes([self.u8()?])),
            tag::INTEGER => Value::Int(self.i32()?),
            tag::DOUBLE => Value::Double(self.f64()?),
            tag::STRING => Value::Str(self.str()?),
            tag::STRINGLIST => {
                // Each string takes at least its 4-byte length.
                let n = self.item_count("string list length", 4)?;
                let mut v = Vec::with_capacity(n.min(4096));
                for _ in 0..n {
                    v.push(self.str()?);
                }
                Value::StrList(v)
            }
            tag::POSITION_2D => Value::Pos2D(self.f64()?, self.f64()?),
            tag::COMPOUND => {
                if depth >= MAX_VALUE_DEPTH {
                    return Err(SumoError::Protocol(format!(
                        "compound values nested deeper than {MAX_VALUE_DEPTH} at offset {}",
                        self.pos - 1
                    )));
                }
                // Each item takes at least its 1-byte type tag.
                let n = self.item_count("compound length", 1)?;
                let mut v = Vec::with_capacity(n.min(256));
                for _ in 0..n {
                    v.push(self.value_at(depth + 1)?);
                }
                Value::Compound(v)
            }
            other => {
                return Err(SumoError::Protocol(format!(
                    "unsupported value type 0x{other:02x} at offset {}",
                    self.pos - 1
                )));
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_values_match_hand_built_bytes() {
        let mut w = Writer::default();
        w.value(&Value::Int(-2))
            .value(&Value::Double(1.5))
            .value(&Value::Str("av".into()))
            .value(&Value::Byte(-1))
            .value(&Value::Pos2D(1.0, -2.0));
        let mut want = vec![0x09, 0xff, 0xff, 0xff, 0xfe];
        want.extend([0x0B, 0x3f, 0xf8, 0, 0, 0, 0, 0, 0]);
        want.extend([0x0C, 0, 0, 0, 2, b'a', b'v']);
        want.extend([0x08, 0xff]);
        want.extend([
            0x01, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0, 0xc0, 0, 0, 0, 0, 0, 0, 0,
        ]);
        assert_eq!(w.buf, want);
        let mut r = Reader::new(&want);
        assert_eq!(r.value().ok(), Some(Value::Int(-2)));
        assert_eq!(r.value().ok(), Some(Value::Double(1.5)));
        assert_eq!(r.value().ok(), Some(Value::Str("av".into())));
        assert_eq!(r.value().ok(), Some(Value::Byte(-1)));
        assert_eq!(r.value().ok(), Some(Value::Pos2D(1.0, -2.0)));
        assert_eq!(r.remaining(), 0);
    }

    #[test]
    fn compound_and_string_list_round_trip() {
        let v = Value::Compound(vec![
            Value::StrList(vec!["a".into(), "bc".into()]),
            Value::UByte(7),
        ]);
        let mut w = Writer::default();
        w.value(&v);
        let want = [
            0x0F, 0, 0, 0, 2, 0x0E, 0, 0, 0, 2, 0, 0, 0, 1, b'a', 0, 0, 0, 2, b'b', b'c', 0x07, 7,
        ];
        assert_eq!(w.buf, want);
        assert_eq!(Reader::new(&want).value().ok(), Some(v));
    }

    #[test]
    fn short_and_extended_command_framing() {
        // simulationStep(0): [len 10][0x02][f64 0].
        let c = frame_command(0x02, &0.0f64.to_be_bytes());
        assert_eq!(c, [10, 0x02, 0, 0, 0, 0, 0, 0, 0, 0]);
        let m = frame_message(&c);
        assert_eq!(&m[..4], &[0, 0, 0, 14]);
        // 300 content bytes: [0][i32 306][id][content].
        let big = frame_command(0xc4, &[0u8; 300]);
        assert_eq!(&big[..6], &[0, 0, 0, 0x01, 0x32, 0xc4]);
        assert_eq!(big.len(), 306);
        let mut r = Reader::new(&big);
        assert_eq!(r.command_length().ok(), Some(301));
        let mut r = Reader::new(&c);
        assert_eq!(r.command_length().ok(), Some(9));
    }

    #[test]
    fn hostile_counts_and_nesting_are_errors_without_allocation() {
        // A string list claiming 2^31-1 strings in 5 bytes.
        let e = Reader::new(&[0x0E, 0x7f, 0xff, 0xff, 0xff]).value();
        assert!(
            matches!(&e, Err(SumoError::Protocol(m)) if m.contains("string list length 2147483647")),
            "{e:?}"
        );
        // A compound claiming 2^31-1 items.
        let e = Reader::new(&[0x0F, 0x7f, 0xff, 0xff, 0xff, 0x07, 1]).value();
        assert!(
            matches!(&e, Err(SumoError::Protocol(m)) if m.contains("compound length")),
            "{e:?}"
        );
        // Compounds of one compound, nested past the limit (and far past it: no stack
        // overflow).
        for depth in [MAX_VALUE_DEPTH + 1, 100_000] {
            let mut b = Vec::new();
            for _ in 0..depth {
                b.extend([0x0F, 0, 0, 0, 1]);
            }
            b.extend([0x07, 1]);
            let e = Reader::new(&b).value();
            assert!(
                matches!(&e, Err(SumoError::Protocol(m)) if m.contains("nested deeper")),
                "{depth}: {e:?}"
            );
        }
        // At the limit it is read.
        let mut b = Vec::new();
        for _ in 0..MAX_VALUE_DEPTH {
            b.extend([0x0F, 0, 0, 0, 1]);
        }
        b.extend([0x07, 1]);
        let mut want = Value::UByte(1);
        for _ in 0..MAX_VALUE_DEPTH {
            want = Value::Compound(vec![want]);
        }
        assert_eq!(Reader::new(&b).value().ok(), Some(want));
    }

    #[test]
    fn truncated_and_unknown_inputs_are_errors() {
        assert!(Reader::new(&[0x09, 0, 0]).value().is_err());
        assert!(Reader::new(&[0x42]).value().is_err());
        assert!(
            Reader::new(&[0x0C, 0xff, 0xff, 0xff, 0xff])
                .value()
                .is_err()
        );
        assert!(Reader::new(&[0, 0, 0, 0, 2]).command_length().is_err());
    }
}
