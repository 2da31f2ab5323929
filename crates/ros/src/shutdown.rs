//! SIGINT/SIGTERM handling: a flag and a future that node loops watch.
//!
//! The first SIGINT, SIGTERM or SIGHUP requests a clean shutdown (the node loop sees
//! [`Shutdown::is_requested`], leaves, and drops its node and participant so peers see it
//! leave). A second signal exits at once with status 130, so a stuck node can still be
//! stopped with a second Ctrl-C.

use std::future::Future;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::task::{Context, Poll, Waker};
use std::time::{Duration, Instant};

use thiserror::Error;

/// The signal handler could not be installed.
#[derive(Debug, Error)]
#[error("cannot install the SIGINT/SIGTERM handler: {0}")]
pub struct SignalError(String);

#[derive(Default)]
struct Inner {
    requested: AtomicBool,
    lock: Mutex<Vec<Waker>>,
    cv: Condvar,
}

/// A shutdown request shared by every clone.
#[derive(Clone, Default)]
pub struct Shutdown {
    inner: Arc<Inner>,
}

impl std::fmt::Debug for Shutdown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Shutdown")
            .field("requested", &self.is_requested())
            .finish()
    }
}

static PROCESS: Mutex<Option<Shutdown>> = Mutex::new(None);
static SIGNALS: AtomicU32 = AtomicU32::new(0);

impl Shutdown {
    /// A shutdown flag not tied to signals (tests, embedded use).
    pub fn new() -> Self {
        Self::default()
    }

    /// The process-wide flag, with the SIGINT/SIGTERM/SIGHUP handler installed on first call.
    pub fn install() -> Result<Self, SignalError> {
        let mut slot = PROCESS.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(s) = slot.as_ref() {
            return Ok(s.clone());
        }
        let shutdown = Self::new();
        let handler_copy = shutdown.clone();
        // `set_handler`, not `try_set_handler`: a background job starts with SIGINT ignored,
        // which `try_set_handler` would count as "already registered".
        ctrlc::set_handler(move || {
            if SIGNALS.fetch_add(1, Ordering::SeqCst) == 0 {
                handler_copy.request();
            } else {
                std::process::exit(130);
            }
        })
        .map_err(|e| SignalError(e.to_string()))?;
        *slot = Some(shutdown.clone());
        Ok(shutdown)
    }

    /// Requests shutdown and wakes every waiter.
    pub fn request(&self) {
        self.inner.requested.store(true, Ordering::SeqCst);
        let wakers = {
            let mut guard = self.inner.lock.lock().unwrap_or_else(|p| p.into_inner());
            std::mem::take(&mut *guard)
        };
        self.inner.cv.notify_all();
        for w in wakers {
            w.wake();
        }
    }

    /// True once shutdown was requested.
    pub fn is_requested(&self) -> bool {
        self.inner.requested.load(Ordering::SeqCst)
    }

    /// Sleeps up to `timeout`, returning early (with `true`) if shutdown is requested.
    pub fn wait_timeout(&self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        let mut guard = self.inner.lock.lock().unwrap_or_else(|p| p.into_inner());
        while !self.is_requested() {
            let now = Instant::now();
            if now >= deadline {
                return false;
            }
            guard = self
                .inner
                .cv
                .wait_timeout(guard, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
        true
    }

    /// A future that completes when shutdown is requested.
    pub fn requested(&self) -> ShutdownFuture {
        ShutdownFuture {
            shutdown: self.clone(),
        }
    }
}

/// Completes when shutdown is requested; see [`Shutdown::requested`].
#[derive(Debug)]
pub struct ShutdownFuture {
    shutdown: Shutdown,
}

impl Future for ShutdownFuture {
    type Output = ();

    fn poll(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<()> {
        if self.shutdown.is_requested() {
            return Poll::Ready(());
        }
        let mut wakers = self
            .shutdown
            .inner
            .lock
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        // Re-check under the lock: `request` sets the flag before taking the lock.
        if self.shutdown.is_requested() {
            return Poll::Ready(());
        }
        if !wakers.iter().any(|w| w.will_wake(cx.waker())) {
            wakers.push(cx.waker().clone());
        }
        Poll::Pending
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wait_timeout_returns_false_without_request() {
        let s = Shutdown::new();
        let t0 = Instant::now();
        assert!(!s.wait_timeout(Duration::from_millis(30)));
        assert!(t0.elapsed() >= Duration::from_millis(30));
    }

    #[test]
    fn request_wakes_a_waiting_thread_and_a_future() {
        let s = Shutdown::new();
        let waiter = {
            let s = s.clone();
            std::thread::spawn(move || s.wait_timeout(Duration::from_secs(10)))
        };
        let fut_waiter = {
            let s = s.clone();
            std::thread::spawn(move || futures::executor::block_on(s.requested()))
        };
        std::thread::sleep(Duration::from_millis(20));
        assert!(!s.is_requested());
        let t0 = Instant::now();
        s.request();
        assert!(waiter.join().unwrap());
        fut_waiter.join().unwrap();
        assert!(t0.elapsed() < Duration::from_secs(5));
        assert!(s.is_requested());
    }
}
