//! The client against hand-built answers (bytes written out from the TraCI specification).

use std::io::{Cursor, Read, Write};

use super::*;

/// Replays `answers`, records what the client wrote.
struct Script {
    answers: Cursor<Vec<u8>>,
    sent: Vec<u8>,
}

impl Read for Script {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.answers.read(buf)
    }
}

impl Write for Script {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.sent.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn client(answer: Vec<u8>) -> Traci<Script> {
    Traci::new(Script {
        answers: Cursor::new(answer),
        sent: Vec::new(),
    })
}

/// `[len][cmd][0x00][""]` = 7 bytes.
fn ok_status(cmd: u8) -> Vec<u8> {
    vec![7, cmd, 0x00, 0, 0, 0, 0]
}

fn message(parts: &[Vec<u8>]) -> Vec<u8> {
    let body: Vec<u8> = parts.concat();
    let mut m = ((body.len() + 4) as i32).to_be_bytes().to_vec();
    m.extend(body);
    m
}

#[test]
fn get_version_request_and_answer() {
    // Answer: status, then [len 17][0x00][i32 21]["SUMO 1.28"(9)] = 1+1+4+4+9 = 19.
    let mut ver = vec![19, 0x00, 0, 0, 0, 21, 0, 0, 0, 9];
    ver.extend(b"SUMO 1.28");
    let mut c = client(message(&[ok_status(0x00), ver]));
    let (api, s) = c.get_version().expect("version");
    assert_eq!((api, s.as_str()), (21, "SUMO 1.28"));
    // Request: [0,0,0,6][len 2][0x00].
    assert_eq!(c.stream.sent, vec![0, 0, 0, 6, 2, 0x00]);
}

#[test]
fn simulation_step_with_a_vehicle_subscription() {
    // One subscription result for vehicle "h1": speed 12.5 and position (3, 4).
    let mut sub = vec![0xe4, 0, 0, 0, 2, b'h', b'1', 2];
    sub.extend([0x40, 0x00, 0x0B]);
    sub.extend(12.5f64.to_be_bytes());
    sub.extend([0x42, 0x00, 0x01]);
    sub.extend(3.0f64.to_be_bytes());
    sub.extend(4.0f64.to_be_bytes());
    let mut framed = vec![(sub.len() + 1) as u8];
    framed.extend(sub);
    let mut count = 1i32.to_be_bytes().to_vec();
    count.extend(framed);
    let mut c = client(message(&[ok_status(0x02), count]));
    let subs = c.simulation_step(0.0).expect("step");
    assert_eq!(subs.len(), 1);
    assert_eq!(subs[0].object, "h1");
    assert_eq!(subs[0].get(0x40), Some(&Value::Double(12.5)));
    assert_eq!(subs[0].get(0x42), Some(&Value::Pos2D(3.0, 4.0)));
    assert_eq!(subs[0].get(0x43), None);
    let mut want = vec![0, 0, 0, 14, 10, 0x02];
    want.extend(0.0f64.to_be_bytes());
    assert_eq!(c.stream.sent, want);
}

#[test]
fn batch_and_step_travel_in_one_message() {
    // Request: [total][set speed of "av" to 2.0][simstep 0.0]; answer: the set's status, the
    // step's status, zero subscriptions.
    let mut b = Batch::default();
    b.set_vehicle(id::VAR_SPEED, "av", &Value::Double(2.0));
    let answer = message(&[ok_status(0xc4), ok_status(0x02), vec![0, 0, 0, 0]]);
    let mut c = client(answer);
    let subs = c.step_after(&b, 0.0).expect("step");
    assert!(subs.is_empty());
    // set: [len 19][0xc4][0x40]["av" = 0,0,0,2,a,v][0x0b][2.0] = 1+1+1+6+1+8 = 18.
    let mut set = vec![18, 0xc4, 0x40, 0, 0, 0, 2, b'a', b'v', 0x0b];
    set.extend(2.0f64.to_be_bytes());
    let mut step = vec![10, 0x02];
    step.extend(0.0f64.to_be_bytes());
    assert_eq!(c.stream.sent, message(&[set, step]));
    // An error status of the set is reported as that command's error.
    let mut st = vec![0, 0xc4, 0xff, 0, 0, 0, 3];
    st.extend(b"bad");
    st[0] = st.len() as u8;
    let mut c = client(message(&[st, ok_status(0x02), vec![0, 0, 0, 0]]));
    let e = c.step_after(&b, 0.0).expect_err("error status");
    assert!(matches!(e, SumoError::Command { command: 0xc4, .. }), "{e}");
}

#[test]
fn error_status_becomes_a_command_error() {
    let mut st = vec![0, 0xc4, 0xff, 0, 0, 0, 3];
    st.extend(b"bad");
    st[0] = st.len() as u8;
    let mut c = client(message(&[st]));
    let e = c
        .set_vehicle(id::VAR_SPEEDSETMODE, "av", &Value::Int(0))
        .expect_err("error status");
    match e {
        SumoError::Command { command, message } => {
            assert_eq!(command, 0xc4);
            assert_eq!(message, "bad");
        }
        other => panic!("{other}"),
    }
    // Request: [len][0xc4][0xb3]["av"][0x09][0i32] = 1+1+1+6+5 = 14.
    let want = vec![
        0, 0, 0, 18, 14, 0xc4, 0xb3, 0, 0, 0, 2, b'a', b'v', 0x09, 0, 0, 0, 0,
    ];
    assert_eq!(c.stream.sent, want);
}

#[test]
fn move_to_xy_encoding() {
    let mut b = Batch::default();
    b.set_vehicle(id::MOVE_TO_XY, "av", &move_to_xy(1.0, 2.0, 90.0, 1, 100.0));
    let m = b.message();
    // Command content: var, "av", compound(7): "" , int -1, 4 doubles, byte.
    let mut content = vec![0xb4, 0, 0, 0, 2, b'a', b'v', 0x0F, 0, 0, 0, 7];
    content.extend([0x0C, 0, 0, 0, 0]);
    content.extend([0x09, 0xff, 0xff, 0xff, 0xff]);
    for d in [1.0f64, 2.0, 90.0] {
        content.push(0x0B);
        content.extend(d.to_be_bytes());
    }
    content.extend([0x08, 1]);
    content.push(0x0B);
    content.extend(100.0f64.to_be_bytes());
    let mut want = ((content.len() + 2 + 4) as i32).to_be_bytes().to_vec();
    want.push((content.len() + 2) as u8);
    want.push(0xc4);
    want.extend(content);
    assert_eq!(m, want);
}

#[test]
fn subscribe_and_get_id_list() {
    // Subscription answer for the simulation (object ""): departed list ["a"].
    let mut sub = vec![
        0xeb, 0, 0, 0, 0, 1, 0x74, 0x00, 0x0E, 0, 0, 0, 1, 0, 0, 0, 1, b'a',
    ];
    sub.insert(0, (sub.len() + 1) as u8);
    // get ID list answer: [len][0xb4][0x00][""][0x0E][2]["x"]["y"].
    let mut get = vec![0xb4, 0x00, 0, 0, 0, 0, 0x0E, 0, 0, 0, 2];
    get.extend([0, 0, 0, 1, b'x', 0, 0, 0, 1, b'y']);
    get.insert(0, (get.len() + 1) as u8);
    let mut answers = message(&[ok_status(0xdb), sub]);
    answers.extend(message(&[ok_status(0xa4), get]));
    let mut c = client(answers);
    let s = c
        .subscribe(id::CMD_SUBSCRIBE_SIM_VARIABLE, "", &[0x74])
        .expect("subscribe");
    assert_eq!(s.get(0x74), Some(&Value::StrList(vec!["a".into()])));
    let ids = c.get_vehicle(id::ID_LIST, "").expect("ids");
    assert_eq!(ids, Value::StrList(vec!["x".into(), "y".into()]));
    // Subscribe request: [len][0xdb][begin][end][""][1][0x74].
    let sent = &c.stream.sent;
    assert_eq!(sent[4], 2 + 8 + 8 + 4 + 1 + 1);
    assert_eq!(sent[5], 0xdb);
    assert_eq!(&sent[6..14], &(-1073741824.0f64).to_be_bytes());
    assert_eq!(&sent[26..28], &[1, 0x74]);
}

#[test]
fn truncated_answer_is_an_error_not_a_panic() {
    let mut c = client(vec![0, 0, 0, 9, 7, 0x02, 0]);
    assert!(c.simulation_step(0.0).is_err());
    let mut c = client(vec![0, 0, 0, 2]);
    assert!(c.get_version().is_err());
}

#[test]
fn a_huge_message_length_is_refused_before_allocating() {
    // SUMO claiming a 2 GiB answer: a protocol error naming the limit, nothing allocated.
    let mut c = client(vec![0x7f, 0xff, 0xff, 0xff, 7]);
    let e = c.get_version();
    assert!(
        matches!(&e, Err(SumoError::Protocol(m)) if m.contains("above the limit")),
        "{e:?}"
    );
    // Within the limit but more than arrives: an I/O error, not a buffer of that size.
    let mut c = client(vec![0, 0x10, 0, 0, 7, 0x00, 0]);
    let e = c.get_version();
    assert!(matches!(&e, Err(SumoError::Io { .. })), "{e:?}");
}

#[test]
fn a_huge_subscription_count_is_an_error() {
    // A step answer claiming 2^31-1 subscription results in 4 bytes.
    let mut answer = ok_status(id::CMD_SIMSTEP);
    answer.extend([0x7f, 0xff, 0xff, 0xff]);
    let mut c = client(message(&[answer]));
    let e = c.simulation_step(0.0);
    assert!(
        matches!(&e, Err(SumoError::Protocol(m)) if m.contains("subscription count")),
        "{e:?}"
    );
}

#[test]
fn a_silent_sumo_times_out() {
    use std::net::{TcpListener, TcpStream};
    use std::time::{Duration, Instant};
    // A peer that accepts and never answers.
    let listener = TcpListener::bind(("127.0.0.1", 0)).unwrap();
    let addr = listener.local_addr().unwrap();
    let stream = TcpStream::connect(addr).unwrap();
    let _peer = listener.accept().unwrap();
    crate::sumo::process::set_io_timeouts(&stream, Duration::from_millis(200)).unwrap();
    let mut c = Traci::new(stream);
    let start = Instant::now();
    let e = c.get_version();
    let waited = start.elapsed();
    assert!(matches!(&e, Err(SumoError::Io { .. })), "{e:?}");
    assert!(
        waited >= Duration::from_millis(150) && waited < Duration::from_secs(5),
        "{waited:?}"
    );
}
