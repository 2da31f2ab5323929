//! Blocking waits on one or two subscriptions that also wake on a periodic tick (for
//! timeouts, resends and diagnostics) and on shutdown. Message arrival wakes the waiter at
//! once (no polling), which is what makes lockstep fast.

use std::time::Duration;

use futures::channel::mpsc;
use futures::{FutureExt, StreamExt};
use riskmerge_ros::{MessageInfo, RosError, RosSubscription, Shutdown};
use serde::de::DeserializeOwned;

/// A background thread sending a tick every period until dropped.
pub struct Ticker {
    rx: mpsc::UnboundedReceiver<()>,
}

impl Ticker {
    /// Ticks every `period` (at least 1 ms).
    pub fn new(period: Duration) -> Self {
        let (tx, rx) = mpsc::unbounded();
        let period = period.max(Duration::from_millis(1));
        std::thread::spawn(move || {
            // Ends when the receiver is gone.
            while tx.unbounded_send(()).is_ok() {
                std::thread::sleep(period);
            }
        });
        Ticker { rx }
    }

    /// Discards ticks already queued (so one wait sees at most one stale tick).
    fn drain(&mut self) {
        while self.rx.try_recv().is_ok() {}
    }
}

/// What woke a wait.
#[derive(Debug)]
pub enum Woke<A, B> {
    /// A sample (or a read error) on the first subscription.
    First(Result<(A, MessageInfo), RosError>),
    /// A sample on the second subscription.
    Second(Result<(B, MessageInfo), RosError>),
    /// The tick.
    Tick,
    /// Shutdown was requested.
    Shutdown,
}

/// Waits for a sample of `a`, a tick or shutdown.
pub fn wait_one<A>(a: &RosSubscription<A>, ticker: &mut Ticker, shutdown: &Shutdown) -> Woke<A, ()>
where
    A: DeserializeOwned + 'static,
{
    if shutdown.is_requested() {
        return Woke::Shutdown;
    }
    ticker.drain();
    futures::executor::block_on(async {
        let mut stop = shutdown.requested().fuse();
        let mut ra = std::pin::pin!(a.recv().fuse());
        let mut tick = ticker.rx.next();
        futures::select! {
            r = ra => Woke::First(r),
            _ = tick => Woke::Tick,
            () = stop => Woke::Shutdown,
        }
    })
}

/// Waits for a sample of `a` or `b`, a tick or shutdown.
pub fn wait_two<A, B>(
    a: &RosSubscription<A>,
    b: &RosSubscription<B>,
    ticker: &mut Ticker,
    shutdown: &Shutdown,
) -> Woke<A, B>
where
    A: DeserializeOwned + 'static,
    B: DeserializeOwned + 'static,
{
    if shutdown.is_requested() {
        return Woke::Shutdown;
    }
    ticker.drain();
    futures::executor::block_on(async {
        let mut stop = shutdown.requested().fuse();
        let mut ra = std::pin::pin!(a.recv().fuse());
        let mut rb = std::pin::pin!(b.recv().fuse());
        let mut tick = ticker.rx.next();
        futures::select! {
            r = ra => Woke::First(r),
            r = rb => Woke::Second(r),
            _ = tick => Woke::Tick,
            () = stop => Woke::Shutdown,
        }
    })
}
