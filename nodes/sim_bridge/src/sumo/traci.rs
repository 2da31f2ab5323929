//! A small TraCI client: the commands riskmerge needs (getVersion, simulationStep, close,
//! vehicle get/set, vehicle and simulation variable subscriptions), over any byte stream
//! (a `TcpStream` to `sumo --remote-port`, or a scripted stream in the tests).
//!
//! Every request is one message; several commands may share it ([`Batch`]). Each command is
//! answered by a status `[len][id][result][description]` (result 0 = OK, 0x01 = not
//! implemented, 0xFF = error), followed by the command's own response where it has one.

use std::io::{Read, Write};

use crate::sumo::codec::{MAX_MESSAGE_BYTES, Reader, Value, Writer, frame_command, frame_message};
use crate::sumo::error::SumoError;

/// Command and variable ids (TraCI constants, as in SUMO's `traci/constants.py`).
pub mod id {
    /// getVersion.
    pub const CMD_GETVERSION: u8 = 0x00;
    /// simulationStep.
    pub const CMD_SIMSTEP: u8 = 0x02;
    /// close.
    pub const CMD_CLOSE: u8 = 0x7F;
    /// Get a vehicle variable.
    pub const CMD_GET_VEHICLE_VARIABLE: u8 = 0xa4;
    /// Set a vehicle variable.
    pub const CMD_SET_VEHICLE_VARIABLE: u8 = 0xc4;
    /// Subscribe to vehicle variables.
    pub const CMD_SUBSCRIBE_VEHICLE_VARIABLE: u8 = 0xd4;
    /// Subscribe to simulation variables.
    pub const CMD_SUBSCRIBE_SIM_VARIABLE: u8 = 0xdb;
    /// Response to a vehicle variable subscription.
    pub const RESPONSE_SUBSCRIBE_VEHICLE_VARIABLE: u8 = 0xe4;
    /// Response to a simulation variable subscription.
    pub const RESPONSE_SUBSCRIBE_SIM_VARIABLE: u8 = 0xeb;
    /// ID list of a domain.
    pub const ID_LIST: u8 = 0x00;
    /// Speed (m/s).
    pub const VAR_SPEED: u8 = 0x40;
    /// Front-bumper position (x, y).
    pub const VAR_POSITION: u8 = 0x42;
    /// Angle (degrees, 0 = north, clockwise).
    pub const VAR_ANGLE: u8 = 0x43;
    /// Length (m).
    pub const VAR_LENGTH: u8 = 0x44;
    /// Width (m).
    pub const VAR_WIDTH: u8 = 0x4d;
    /// Lane id.
    pub const VAR_LANE_ID: u8 = 0x51;
    /// Lane index.
    pub const VAR_LANE_INDEX: u8 = 0x52;
    /// Acceleration (m/s²).
    pub const VAR_ACCELERATION: u8 = 0x72;
    /// Speed mode bits.
    pub const VAR_SPEEDSETMODE: u8 = 0xb3;
    /// moveToXY.
    pub const MOVE_TO_XY: u8 = 0xb4;
    /// Lane-change mode bits.
    pub const VAR_LANECHANGE_MODE: u8 = 0xb6;
    /// Vehicles departed in the last step.
    pub const VAR_DEPARTED_VEHICLES_IDS: u8 = 0x74;
    /// Vehicles arrived in the last step.
    pub const VAR_ARRIVED_VEHICLES_IDS: u8 = 0x7a;
    /// Remove a vehicle.
    pub const REMOVE: u8 = 0x81;
    /// Add a vehicle (full form, 14 fields).
    pub const ADD_FULL: u8 = 0x85;
    /// Maximum speed (m/s).
    pub const VAR_MAXSPEED: u8 = 0x41;
    /// Removal reason "vaporized".
    pub const REMOVE_VAPORIZED: i8 = 0x03;
}

/// One object's subscribed values from a step (or the subscription's first answer).
#[derive(Debug, Clone, PartialEq)]
pub struct SubscriptionResult {
    /// The response id (command id + 0x10).
    pub response: u8,
    /// The object (vehicle id, or "" for the simulation).
    pub object: String,
    /// (variable id, value or SUMO's error text).
    pub values: Vec<(u8, Result<Value, String>)>,
}

impl SubscriptionResult {
    /// The value of `var`, if it was delivered without error.
    pub fn get(&self, var: u8) -> Option<&Value> {
        self.values
            .iter()
            .find(|(v, _)| *v == var)
            .and_then(|(_, r)| r.as_ref().ok())
    }
}

/// Commands collected into one message (no per-command round trip).
#[derive(Debug, Default, Clone)]
pub struct Batch {
    bytes: Vec<u8>,
    ids: Vec<u8>,
}

impl Batch {
    /// Set vehicle variable `var` of `veh` to `value`.
    pub fn set_vehicle(&mut self, var: u8, veh: &str, value: &Value) -> &mut Self {
        let mut w = Writer::default();
        w.u8(var).str(veh).value(value);
        self.push(id::CMD_SET_VEHICLE_VARIABLE, &w.buf)
    }

    fn push(&mut self, cmd: u8, content: &[u8]) -> &mut Self {
        self.bytes.extend(frame_command(cmd, content));
        self.ids.push(cmd);
        self
    }

    /// Whether nothing was queued.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The framed message (for tests).
    pub fn message(&self) -> Vec<u8> {
        frame_message(&self.bytes)
    }
}

/// The `moveToXY` compound: edge ("" = any), lane index (−1 = any), x, y (front bumper),
/// angle (degrees, navigational), keepRoute bits, match threshold (m).
pub fn move_to_xy(x: f64, y: f64, angle_deg: f64, keep_route: i8, threshold: f64) -> Value {
    Value::Compound(vec![
        Value::Str(String::new()),
        Value::Int(-1),
        Value::Double(x),
        Value::Double(y),
        Value::Double(angle_deg),
        Value::Byte(keep_route),
        Value::Double(threshold),
    ])
}

/// The `add` compound (14 fields): route, type, depart, departLane, departPos, departSpeed,
/// then arrival lane/pos/speed, fromTaz, toTaz, line (all defaults) and person capacity /
/// number 0.
pub fn add_vehicle(route: &str, vtype: &str, lane: u8, pos: f64, speed: f64) -> Value {
    let s = |t: &str| Value::Str(t.to_string());
    Value::Compound(vec![
        s(route),
        s(vtype),
        s("now"),
        s(&lane.to_string()),
        s(&format!("{pos}")),
        s(&format!("{speed}")),
        s("current"),
        s("max"),
        s("current"),
        s(""),
        s(""),
        s(""),
        Value::Int(0),
        Value::Int(0),
    ])
}

/// A TraCI connection over `S`.
#[derive(Debug)]
pub struct Traci<S: Read + Write> {
    stream: S,
    closed: bool,
}

impl<S: Read + Write> Traci<S> {
    /// Wrap an open stream.
    pub fn new(stream: S) -> Self {
        Traci {
            stream,
            closed: false,
        }
    }

    fn exchange(&mut self, message: &[u8]) -> Result<Vec<u8>, SumoError> {
        self.stream
            .write_all(message)
            .map_err(|e| SumoError::io("sending a TraCI message", e))?;
        let mut len = [0u8; 4];
        self.stream
            .read_exact(&mut len)
            .map_err(|e| SumoError::io("reading a TraCI answer (did sumo exit?)", e))?;
        let total = i32::from_be_bytes(len);
        let body = usize::try_from(total)
            .ok()
            .and_then(|t| t.checked_sub(4))
            .ok_or_else(|| SumoError::Protocol(format!("message length {total}")))?;
        if body > MAX_MESSAGE_BYTES {
            return Err(SumoError::Protocol(format!(
                "message length {total} above the limit of {MAX_MESSAGE_BYTES} bytes"
            )));
        }
        // Grown as the bytes arrive, not allocated from the length field.
        let mut buf = Vec::with_capacity(body.min(1 << 16));
        let got = (&mut self.stream)
            .take(body as u64)
            .read_to_end(&mut buf)
            .map_err(|e| SumoError::io("reading a TraCI answer body", e))?;
        if got < body {
            return Err(SumoError::io(
                "reading a TraCI answer body",
                std::io::Error::new(
                    std::io::ErrorKind::UnexpectedEof,
                    format!("{got} of {body} bytes (did sumo exit?)"),
                ),
            ));
        }
        Ok(buf)
    }

    /// Send one command and check its status; returns the rest of the answer.
    fn command(&mut self, cmd: u8, content: &[u8]) -> Result<Vec<u8>, SumoError> {
        let msg = frame_message(&frame_command(cmd, content));
        let buf = self.exchange(&msg)?;
        let mut r = Reader::new(&buf);
        status(&mut r, cmd)?;
        let consumed = buf.len() - r.remaining();
        Ok(buf[consumed..].to_vec())
    }

    /// Send a batch (commands without answers beyond their status).
    pub fn send(&mut self, batch: &Batch) -> Result<(), SumoError> {
        if batch.is_empty() {
            return Ok(());
        }
        let buf = self.exchange(&batch.message())?;
        let mut r = Reader::new(&buf);
        for &cmd in &batch.ids {
            status(&mut r, cmd)?;
        }
        Ok(())
    }

    /// TraCI API version and SUMO's version string.
    pub fn get_version(&mut self) -> Result<(i32, String), SumoError> {
        let rest = self.command(id::CMD_GETVERSION, &[])?;
        let mut r = Reader::new(&rest);
        r.command_length()?;
        expect_id(r.u8()?, id::CMD_GETVERSION)?;
        Ok((r.i32()?, r.str()?))
    }

    /// Advance to `target` seconds (0 = one step); returns every subscription's values.
    pub fn simulation_step(&mut self, target: f64) -> Result<Vec<SubscriptionResult>, SumoError> {
        self.step_after(&Batch::default(), target)
    }

    /// `batch`, then a simulation step to `target`, in **one** message and one round trip
    /// (TraCI executes a message's commands in order and answers them in one message).
    pub fn step_after(
        &mut self,
        batch: &Batch,
        target: f64,
    ) -> Result<Vec<SubscriptionResult>, SumoError> {
        let mut commands = batch.bytes.clone();
        commands.extend(frame_command(id::CMD_SIMSTEP, &target.to_be_bytes()));
        let buf = self.exchange(&frame_message(&commands))?;
        let mut r = Reader::new(&buf);
        for &cmd in &batch.ids {
            status(&mut r, cmd)?;
        }
        status(&mut r, id::CMD_SIMSTEP)?;
        // A subscription result takes at least 7 bytes (length, id, object length, count).
        let n = r.item_count("subscription count", 7)?;
        let mut out = Vec::with_capacity(n.min(4096));
        for _ in 0..n {
            out.push(subscription(&mut r)?);
        }
        Ok(out)
    }

    /// Get vehicle variable `var` of `veh` ("" for domain variables such as the id list).
    pub fn get_vehicle(&mut self, var: u8, veh: &str) -> Result<Value, SumoError> {
        let mut w = Writer::default();
        w.u8(var).str(veh);
        let rest = self.command(id::CMD_GET_VEHICLE_VARIABLE, &w.buf)?;
        let mut r = Reader::new(&rest);
        r.command_length()?;
        expect_id(r.u8()?, id::CMD_GET_VEHICLE_VARIABLE + 0x10)?;
        expect_id(r.u8()?, var)?;
        let _obj = r.str()?;
        r.value()
    }

    /// Set vehicle variable `var` of `veh`.
    pub fn set_vehicle(&mut self, var: u8, veh: &str, value: &Value) -> Result<(), SumoError> {
        let mut b = Batch::default();
        b.set_vehicle(var, veh, value);
        self.send(&b)
    }

    /// Subscribe to `vars` of object `obj` with command `cmd` (vehicle: 0xd4, simulation:
    /// 0xdb) for the whole run; returns the first values.
    pub fn subscribe(
        &mut self,
        cmd: u8,
        obj: &str,
        vars: &[u8],
    ) -> Result<SubscriptionResult, SumoError> {
        let mut w = Writer::default();
        // Begin/end: the whole simulation (TraCI's INVALID_DOUBLE_VALUE bounds).
        w.f64(-1073741824.0).f64(1073741824.0).str(obj);
        w.u8(u8::try_from(vars.len()).unwrap_or(u8::MAX));
        for &v in vars.iter().take(255) {
            w.u8(v);
        }
        let rest = self.command(cmd, &w.buf)?;
        let mut r = Reader::new(&rest);
        let s = subscription(&mut r)?;
        expect_id(s.response, cmd + 0x10)?;
        Ok(s)
    }

    /// Close the connection (sumo then exits).
    pub fn close(&mut self) -> Result<(), SumoError> {
        if self.closed {
            return Ok(());
        }
        self.closed = true;
        self.command(id::CMD_CLOSE, &[]).map(|_| ())
    }
}

/// A byte stream that answers with scripted bytes (the fuzz input) and swallows requests.
struct Scripted<'a> {
    answers: &'a [u8],
}

impl Read for Scripted<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.answers.read(buf)
    }
}

impl Write for Scripted<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The body of the `traci_codec` fuzz target (and of its corpus replay test): `answers`
/// plays SUMO. Byte 0 picks the client call (get version, a step with a batch, get a vehicle
/// variable, subscribe, or a typed value decoded directly); the rest is what SUMO sends. A
/// bad answer must be an error, never a panic or an allocation from a length field; a typed
/// value that decodes re-encodes to the bytes it came from. Panics (the fuzz oracle) when
/// that property fails.
pub fn fuzz_answers(answers: &[u8]) {
    let Some((&pick, rest)) = answers.split_first() else {
        return;
    };
    let mut c = Traci::new(Scripted { answers: rest });
    match pick % 5 {
        0 => {
            let _ = c.get_version();
        }
        1 => {
            let mut b = Batch::default();
            b.set_vehicle(id::VAR_SPEED, "av", &Value::Double(1.0));
            if let Ok(results) = c.step_after(&b, 0.0) {
                for r in results {
                    assert!((0xe0..=0xef).contains(&r.response));
                }
            }
        }
        2 => {
            let _ = c.get_vehicle(id::VAR_POSITION, "av");
        }
        3 => {
            let _ = c.subscribe(
                id::CMD_SUBSCRIBE_VEHICLE_VARIABLE,
                "av",
                &[id::VAR_SPEED, id::VAR_POSITION],
            );
        }
        _ => {
            let mut r = Reader::new(rest);
            if let Ok(v) = r.value() {
                let used = rest.len() - r.remaining();
                let mut w = Writer::default();
                w.value(&v);
                // Doubles re-encode bit for bit (NaN payloads included).
                assert_eq!(w.buf, rest[..used], "{v:?} does not re-encode to its bytes");
            }
        }
    }
}

fn expect_id(got: u8, want: u8) -> Result<(), SumoError> {
    if got == want {
        Ok(())
    } else {
        Err(SumoError::Protocol(format!(
            "answer id 0x{got:02x}, expected 0x{want:02x}"
        )))
    }
}

fn status(r: &mut Reader, cmd: u8) -> Result<(), SumoError> {
    r.command_length()?;
    let got = r.u8()?;
    let result = r.u8()?;
    let message = r.str()?;
    expect_id(got, cmd)?;
    match result {
        0x00 => Ok(()),
        0x01 => Err(SumoError::Command {
            command: cmd,
            message: format!("not implemented: {message}"),
        }),
        _ => Err(SumoError::Command {
            command: cmd,
            message,
        }),
    }
}

fn subscription(r: &mut Reader) -> Result<SubscriptionResult, SumoError> {
    r.command_length()?;
    let response = r.u8()?;
    if !(0xe0..=0xef).contains(&response) {
        return Err(SumoError::Protocol(format!(
            "subscription response 0x{response:02x} is not a variable subscription"
        )));
    }
    let object = r.str()?;
    let n = r.u8()?;
    let mut values = Vec::with_capacity(usize::from(n));
    for _ in 0..n {
        let var = r.u8()?;
        let ok = r.u8()? == 0;
        let v = r.value()?;
        values.push((var, if ok { Ok(v) } else { Err(format!("{v:?}")) }));
    }
    Ok(SubscriptionResult {
        response,
        object,
        values,
    })
}

#[cfg(test)]
#[path = "traci_tests.rs"]
mod tests;
