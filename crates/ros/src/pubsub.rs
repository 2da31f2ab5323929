//! Typed publishers and subscriptions that remember their topic, so every error names it.

use std::sync::atomic::{AtomicU64, Ordering};

use futures::StreamExt;
use futures::stream::FusedStream;
use ros2_client::{MessageInfo, ReadError};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::RosError;

/// A publisher on one topic (created by [`crate::NodeHandle::publisher`]).
pub struct RosPublisher<T: Serialize> {
    inner: ros2_client::Publisher<T>,
    topic: String,
    published: AtomicU64,
}

impl<T: Serialize> RosPublisher<T> {
    pub(crate) fn new(inner: ros2_client::Publisher<T>, topic: String) -> Self {
        Self {
            inner,
            topic,
            published: AtomicU64::new(0),
        }
    }

    /// Writes one sample.
    pub fn publish(&self, msg: T) -> Result<(), RosError> {
        self.inner.publish(msg).map_err(|e| RosError::Publish {
            topic: self.topic.clone(),
            reason: e.to_string(),
        })?;
        self.published.fetch_add(1, Ordering::Relaxed);
        Ok(())
    }

    /// Writes one sample, waiting for buffer space on a reliable topic.
    pub async fn async_publish(&self, msg: T) -> Result<(), RosError> {
        self.inner
            .async_publish(msg)
            .await
            .map_err(|e| RosError::Publish {
                topic: self.topic.clone(),
                reason: e.to_string(),
            })?;
        self.published.fetch_add(1, Ordering::Relaxed);
        Ok(())
    }

    /// Fully qualified topic name (after remapping).
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Samples written successfully so far.
    pub fn published_count(&self) -> u64 {
        self.published.load(Ordering::Relaxed)
    }

    /// DDS GUID of the writer.
    pub fn guid(&self) -> rustdds::GUID {
        self.inner.guid()
    }

    /// The `ros2-client` publisher.
    pub fn inner(&self) -> &ros2_client::Publisher<T> {
        &self.inner
    }
}

/// A subscription on one topic (created by [`crate::NodeHandle::subscription`]).
///
/// Malformed samples (bad CDR, wrong type) come back as [`RosError::Malformed`], are
/// counted, and do not stop the subscription.
pub struct RosSubscription<T> {
    inner: ros2_client::Subscription<T>,
    topic: String,
    malformed: AtomicU64,
}

impl<T: DeserializeOwned + 'static> RosSubscription<T> {
    pub(crate) fn new(inner: ros2_client::Subscription<T>, topic: String) -> Self {
        Self {
            inner,
            topic,
            malformed: AtomicU64::new(0),
        }
    }

    fn map_err(&self, e: ReadError) -> RosError {
        match e {
            ReadError::Deserialization { reason } => {
                self.malformed.fetch_add(1, Ordering::Relaxed);
                RosError::Malformed {
                    topic: self.topic.clone(),
                    reason,
                }
            }
            other => RosError::Receive {
                topic: self.topic.clone(),
                reason: other.to_string(),
            },
        }
    }

    /// Takes the oldest unread sample, if any (never blocks).
    pub fn take(&self) -> Result<Option<(T, MessageInfo)>, RosError> {
        self.inner.take().map_err(|e| self.map_err(e))
    }

    /// Takes every unread sample and returns the newest good one; malformed samples are
    /// skipped (and counted). Never blocks.
    pub fn take_latest(&self) -> Option<(T, MessageInfo)> {
        let mut latest = None;
        loop {
            match self.take() {
                Ok(Some(sample)) => latest = Some(sample),
                Ok(None) => return latest,
                Err(e) => log::debug!("{e}"),
            }
        }
    }

    /// Waits for the next sample.
    pub async fn recv(&self) -> Result<(T, MessageInfo), RosError> {
        self.inner.async_take().await.map_err(|e| self.map_err(e))
    }

    /// The samples as an async stream (it never ends; fused, so usable in `select!` once
    /// pinned with `std::pin::pin!`).
    pub fn stream(&self) -> impl FusedStream<Item = Result<(T, MessageInfo), RosError>> + '_ {
        self.inner
            .async_stream()
            .map(move |r| r.map_err(|e| self.map_err(e)))
    }

    /// Fully qualified topic name (after remapping).
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Malformed samples seen so far.
    pub fn malformed_count(&self) -> u64 {
        self.malformed.load(Ordering::Relaxed)
    }

    /// DDS GUID of the reader.
    pub fn guid(&self) -> rustdds::GUID {
        self.inner.guid()
    }

    /// The `ros2-client` subscription.
    pub fn inner(&self) -> &ros2_client::Subscription<T> {
        &self.inner
    }
}
