//! The bounded queue between the DDS readers and the WebSocket server.
//!
//! The DDS side must never wait for a client: it takes every sample as it arrives (a
//! reliable writer's history would otherwise fill, and in lockstep the whole suite would
//! slow to the slowest viewer). So the queue is bounded in messages and in bytes, and a push
//! into a full queue drops the *oldest* samples (a live view wants the newest), counting
//! them. [`Backlog`] is the policy; [`SharedBacklog`] the same behind a mutex and condition
//! variable for one producer and one consumer thread.

use std::collections::VecDeque;
use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::Duration;

/// How much the queue holds at most.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Samples (at least 1).
    pub messages: usize,
    /// Bytes of sample payload.
    pub bytes: usize,
}

/// What a push did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Pushed {
    /// Older samples dropped to make room.
    pub dropped_oldest: usize,
    /// The sample itself was dropped: it alone is larger than [`Limits::bytes`].
    pub rejected: bool,
}

/// A FIFO bounded by [`Limits`], dropping the oldest entries when full.
#[derive(Debug)]
pub struct Backlog<T> {
    limits: Limits,
    items: VecDeque<(T, usize)>,
    bytes: usize,
    dropped: u64,
    pushed: u64,
    high_water: usize,
}

impl<T> Backlog<T> {
    /// An empty queue holding at most `limits`.
    pub fn new(limits: Limits) -> Self {
        Self {
            limits: Limits {
                messages: limits.messages.max(1),
                bytes: limits.bytes,
            },
            items: VecDeque::new(),
            bytes: 0,
            dropped: 0,
            pushed: 0,
            high_water: 0,
        }
    }

    /// Appends `item` of `size` bytes, first dropping the oldest entries until it fits. An
    /// item larger than the byte limit on its own is dropped (and counted) instead.
    pub fn push(&mut self, item: T, size: usize) -> Pushed {
        self.pushed += 1;
        if size > self.limits.bytes {
            self.dropped += 1;
            return Pushed {
                dropped_oldest: 0,
                rejected: true,
            };
        }
        let mut dropped_oldest = 0;
        while self.items.len() >= self.limits.messages
            || self.bytes.saturating_add(size) > self.limits.bytes
        {
            match self.items.pop_front() {
                Some((_, s)) => {
                    self.bytes -= s;
                    dropped_oldest += 1;
                }
                None => break,
            }
        }
        self.dropped += dropped_oldest as u64;
        self.items.push_back((item, size));
        self.bytes += size;
        self.high_water = self.high_water.max(self.items.len());
        Pushed {
            dropped_oldest,
            rejected: false,
        }
    }

    /// Takes the oldest entry.
    pub fn pop(&mut self) -> Option<T> {
        let (item, size) = self.items.pop_front()?;
        self.bytes -= size;
        Some(item)
    }

    /// Entries held.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Payload bytes held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// Entries dropped since the start (oldest dropped for room, and rejected ones).
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Entries pushed since the start.
    pub fn pushed(&self) -> u64 {
        self.pushed
    }

    /// Most entries held at once.
    pub fn high_water(&self) -> usize {
        self.high_water
    }
}

/// Counters of a [`SharedBacklog`] at one moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Entries pushed.
    pub pushed: u64,
    /// Entries dropped (queue full).
    pub dropped: u64,
    /// Entries held now.
    pub held: usize,
    /// Most entries held at once.
    pub high_water: usize,
}

/// A [`Backlog`] shared by a producer and a consumer thread; closing it wakes the consumer.
#[derive(Debug)]
pub struct SharedBacklog<T> {
    inner: Mutex<(Backlog<T>, bool)>,
    ready: Condvar,
}

impl<T> SharedBacklog<T> {
    /// An open, empty queue.
    pub fn new(limits: Limits) -> Self {
        Self {
            inner: Mutex::new((Backlog::new(limits), false)),
            ready: Condvar::new(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, (Backlog<T>, bool)> {
        // A consumer that panicked while holding the lock left a consistent queue (every
        // mutation completes before the guard is released): keep using it.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Pushes (never waits); see [`Backlog::push`]. Nothing is pushed once closed.
    pub fn push(&self, item: T, size: usize) -> Pushed {
        let mut g = self.lock();
        if g.1 {
            return Pushed::default();
        }
        let r = g.0.push(item, size);
        drop(g);
        self.ready.notify_one();
        r
    }

    /// The oldest entry, waiting up to `timeout` for one; `None` on timeout or once closed
    /// and empty.
    pub fn pop_timeout(&self, timeout: Duration) -> Option<T> {
        let mut g = self.lock();
        if let Some(x) = g.0.pop() {
            return Some(x);
        }
        if g.1 {
            return None;
        }
        let (mut g, _) = self
            .ready
            .wait_timeout_while(g, timeout, |(b, closed)| b.is_empty() && !*closed)
            .unwrap_or_else(|e| e.into_inner());
        g.0.pop()
    }

    /// Stops taking entries and wakes the consumer (what is held can still be popped).
    pub fn close(&self) {
        self.lock().1 = true;
        self.ready.notify_all();
    }

    /// Whether [`SharedBacklog::close`] was called.
    pub fn is_closed(&self) -> bool {
        self.lock().1
    }

    /// The counters now.
    pub fn stats(&self) -> Stats {
        let g = self.lock();
        Stats {
            pushed: g.0.pushed(),
            dropped: g.0.dropped(),
            held: g.0.len(),
            high_water: g.0.high_water(),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;

    #[test]
    fn a_full_queue_drops_the_oldest_and_counts_them() {
        let mut b = Backlog::new(Limits {
            messages: 3,
            bytes: 1000,
        });
        for i in 0..5 {
            let r = b.push(i, 10);
            assert_eq!(r.dropped_oldest, usize::from(i >= 3), "{i}");
        }
        assert_eq!((b.len(), b.dropped(), b.pushed(), b.bytes()), (3, 2, 5, 30));
        assert_eq!(
            std::iter::from_fn(|| b.pop()).collect::<Vec<_>>(),
            [2, 3, 4]
        );
        assert_eq!(b.bytes(), 0);
        assert_eq!(b.high_water(), 3);
    }

    #[test]
    fn the_byte_limit_holds_and_an_oversized_sample_is_rejected() {
        let mut b = Backlog::new(Limits {
            messages: 100,
            bytes: 100,
        });
        b.push('a', 40);
        b.push('b', 40);
        let r = b.push('c', 40); // 120 > 100: 'a' goes
        assert_eq!(r.dropped_oldest, 1);
        assert_eq!(b.bytes(), 80);
        let r = b.push('d', 101);
        assert!(r.rejected);
        assert_eq!((b.len(), b.dropped()), (2, 2));
        let r = b.push('e', 100); // needs the whole queue
        assert_eq!(r.dropped_oldest, 2);
        assert_eq!(b.pop(), Some('e'));
        assert!(b.is_empty());
        // A zero message limit is taken as 1.
        let mut one = Backlog::new(Limits {
            messages: 0,
            bytes: 10,
        });
        one.push(1, 1);
        one.push(2, 1);
        assert_eq!((one.len(), one.pop()), (1, Some(2)));
    }

    #[test]
    fn a_producer_never_waits_for_a_stalled_consumer() {
        let q = Arc::new(SharedBacklog::new(Limits {
            messages: 8,
            bytes: 1 << 20,
        }));
        // Nobody pops: every push returns at once, the queue stays bounded.
        for i in 0..10_000u32 {
            q.push(i, 4);
        }
        let s = q.stats();
        assert_eq!((s.pushed, s.dropped, s.held), (10_000, 9_992, 8));
        // The consumer gets the newest eight, in order.
        let got: Vec<u32> =
            std::iter::from_fn(|| q.pop_timeout(Duration::from_millis(1))).collect();
        assert_eq!(got, (9_992..10_000).collect::<Vec<_>>());
        // Close wakes a waiting consumer.
        let q2 = Arc::clone(&q);
        let t = std::thread::spawn(move || q2.pop_timeout(Duration::from_secs(30)));
        std::thread::sleep(Duration::from_millis(20));
        q.close();
        assert_eq!(t.join().unwrap(), None);
        assert!(q.is_closed());
        assert_eq!(q.push(1, 1), Pushed::default());
    }
}
