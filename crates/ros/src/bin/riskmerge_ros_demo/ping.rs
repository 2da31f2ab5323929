//! `ping` / `pong`: round-trip latency of one reliable topic pair between two processes.
//!
//! `pong` echoes every `std_msgs/Header` from `/demo/ping` to `/demo/pong`. `ping` waits until
//! both directions are matched, sends `--count` pings one at a time (each after the previous
//! pong) and prints `{"count":N,"p50_us":..,"p99_us":..,"max_us":..}` on stdout.

use std::time::{Duration, Instant};

use futures::FutureExt;
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_ros::{NodeHandle, RosError, Shutdown, qos};

/// Echoes pings until shutdown.
pub fn pong(node: &mut NodeHandle, shutdown: &Shutdown) -> Result<bool, RosError> {
    let sub = node.subscription::<Header>("/demo/ping", qos::state())?;
    let publisher = node.publisher::<Header>("/demo/pong", qos::state())?;
    futures::executor::block_on(async {
        let mut stop = shutdown.requested().fuse();
        loop {
            let mut next = std::pin::pin!(sub.recv().fuse());
            futures::select! {
                r = next => match r {
                    Ok((h, _)) => publisher.publish(h)?,
                    Err(e) => log::warn!("{e}"),
                },
                () = stop => return Ok(true),
            }
        }
    })
}

/// Runs `count` round trips; `false` if the peer did not answer within `timeout`.
pub fn ping(
    node: &mut NodeHandle,
    count: u64,
    timeout: Duration,
    shutdown: &Shutdown,
) -> Result<bool, RosError> {
    let publisher = node.publisher::<Header>("/demo/ping", qos::state())?;
    let sub = node.subscription::<Header>("/demo/pong", qos::state())?;
    let matched = node.wait_until(|n| n.subscription_count("/demo/ping"), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count("/demo/pong"), 1, timeout, shutdown);
    if !matched {
        return Ok(false);
    }
    // Discovery is symmetric but not simultaneous: repeat a first ping until it comes back.
    let deadline = Instant::now() + timeout;
    let warm = Header {
        frame_id: "warmup".to_owned(),
        ..Header::default()
    };
    loop {
        publisher.publish(warm.clone())?;
        if shutdown.wait_timeout(Duration::from_millis(50)) || Instant::now() > deadline {
            return Ok(false);
        }
        if sub.take_latest().is_some() {
            break;
        }
    }
    let mut rtts = Vec::new();
    for i in 0..count {
        let h = Header {
            frame_id: i.to_string(),
            ..Header::default()
        };
        let t0 = Instant::now();
        publisher.publish(h.clone())?;
        let answered = futures::executor::block_on(async {
            let mut stop = shutdown.requested().fuse();
            loop {
                let mut next = std::pin::pin!(sub.recv().fuse());
                futures::select! {
                    r = next => if let Ok((got, _)) = r && got.frame_id == h.frame_id {
                        return true;
                    },
                    () = stop => return false,
                }
            }
        });
        if !answered {
            return Ok(false);
        }
        rtts.push(t0.elapsed());
    }
    rtts.sort();
    let pct = |p: f64| -> u128 {
        if rtts.is_empty() {
            return 0;
        }
        // Nearest-rank percentile.
        let rank = ((p * rtts.len() as f64).ceil() as usize).clamp(1, rtts.len());
        rtts[rank - 1].as_micros()
    };
    let max = rtts.last().map_or(0, Duration::as_micros);
    println!(
        "{}",
        serde_json::json!({"count": rtts.len(), "p50_us": pct(0.5), "p99_us": pct(0.99), "max_us": max})
    );
    Ok(true)
}
