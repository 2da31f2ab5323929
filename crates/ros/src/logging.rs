//! A `log` backend that writes to stderr (through `env_logger`, so `RUST_LOG` works as usual)
//! and forwards the same records to `/rosout` once a node attaches a sink.
//!
//! Default filter when `RUST_LOG` is unset: [`DEFAULT_FILTER`] (`info`, with RustDDS held to
//! `error`: it warns about harmless loopback and interface details on every start).
//! Records from the DDS stack itself (`rustdds`, `ros2_client`, `mio`) never go to `/rosout`,
//! and a thread-local guard stops a record logged while publishing to `/rosout` from
//! recursing.

use std::cell::Cell;
use std::sync::{Arc, OnceLock, RwLock};

use crate::time::RosTime;

/// `RUST_LOG` default: info, RustDDS errors only.
pub const DEFAULT_FILTER: &str = "info,rustdds=error,rustdds::network::udp_listener=off,ros2_client=warn,ros2_client::distributions=error";

/// Targets that are not forwarded to `/rosout`.
const NOT_FORWARDED: [&str; 3] = ["rustdds", "ros2_client", "mio"];

/// One record for `/rosout` (`rcl_interfaces/msg/Log` fields).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosoutRecord {
    /// System time of the record.
    pub stamp: RosTime,
    /// `rcl_interfaces/msg/Log` level: 10 DEBUG, 20 INFO, 30 WARN, 40 ERROR, 50 FATAL.
    pub level: u8,
    /// The message text.
    pub msg: String,
    /// Source file.
    pub file: String,
    /// Module path (Rust has no function name at runtime).
    pub function: String,
    /// Source line.
    pub line: u32,
}

/// Where records go besides stderr.
pub type RosoutSink = Arc<dyn Fn(RosoutRecord) + Send + Sync>;

/// `log` level to `rcl_interfaces/msg/Log` level.
pub fn rosout_level(level: log::Level) -> u8 {
    match level {
        log::Level::Error => 40,
        log::Level::Warn => 30,
        log::Level::Info => 20,
        log::Level::Debug | log::Level::Trace => 10,
    }
}

struct RosLogger {
    stderr: env_logger::Logger,
    sink: RwLock<Option<RosoutSink>>,
}

thread_local! {
    static FORWARDING: Cell<bool> = const { Cell::new(false) };
}

impl log::Log for RosLogger {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        self.stderr.enabled(metadata)
    }

    fn log(&self, record: &log::Record<'_>) {
        if !self.stderr.matches(record) {
            return;
        }
        self.stderr.log(record);
        let target = record.target();
        if NOT_FORWARDED.iter().any(|t| target.starts_with(t)) || FORWARDING.get() {
            return;
        }
        let sink = match self.sink.read() {
            Ok(guard) => guard.clone(),
            Err(_) => None,
        };
        if let Some(sink) = sink {
            FORWARDING.set(true);
            sink(RosoutRecord {
                stamp: RosTime::system_now(),
                level: rosout_level(record.level()),
                msg: record.args().to_string(),
                file: record.file().unwrap_or("").to_owned(),
                function: record.module_path().unwrap_or("").to_owned(),
                line: record.line().unwrap_or(0),
            });
            FORWARDING.set(false);
        }
    }

    fn flush(&self) {
        self.stderr.flush();
    }
}

static LOGGER: OnceLock<&'static RosLogger> = OnceLock::new();

/// Installs the logger (once per process; later calls are no-ops). Returns `false` if some
/// other logger was installed first (then nothing is forwarded to `/rosout`).
pub fn init_logging() -> bool {
    init_logging_with(DEFAULT_FILTER)
}

/// The filter for `--ros-args --log-level L`: `L` (`debug`, `info`, `warn`, `error`; `fatal`
/// counts as `error`, `unset` as the default) for everything but the DDS stack. Logger-specific
/// levels (`--log-level name:=debug`) are ignored: Rust targets are module paths, not ROS
/// logger names.
pub fn filter_for_log_level(args: &riskmerge_params::RosArgs) -> String {
    let level = args
        .log_levels
        .iter()
        .rev()
        .find(|l| l.logger.is_none())
        .map(|l| l.level.as_str());
    let base = match level {
        Some("fatal") => "error",
        Some(l @ ("debug" | "info" | "warn" | "error")) => l,
        _ => return DEFAULT_FILTER.to_owned(),
    };
    DEFAULT_FILTER.replacen("info", base, 1)
}

/// Installs the logger with `default_filter` (used when `RUST_LOG` is unset).
pub fn init_logging_with(default_filter: &str) -> bool {
    if LOGGER.get().is_some() {
        return true;
    }
    let stderr =
        env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(default_filter))
            .build();
    let max = stderr.filter();
    let logger: &'static RosLogger = Box::leak(Box::new(RosLogger {
        stderr,
        sink: RwLock::new(None),
    }));
    match log::set_logger(logger) {
        Ok(()) => {
            log::set_max_level(max);
            // A concurrent winner would have failed `set_logger`, so this is the only one.
            let _ = LOGGER.set(logger);
            true
        }
        Err(_) => false,
    }
}

/// Sets (or with `None` removes) the `/rosout` sink. Returns `false` if this crate's logger
/// is not the installed one.
pub fn set_rosout_sink(sink: Option<RosoutSink>) -> bool {
    match LOGGER.get() {
        Some(logger) => {
            if let Ok(mut guard) = logger.sink.write() {
                *guard = sink;
            }
            true
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;

    #[test]
    fn records_reach_the_sink_but_dds_records_do_not() {
        assert!(init_logging());
        assert!(init_logging(), "second call is a no-op");
        let seen: Arc<Mutex<Vec<RosoutRecord>>> = Arc::default();
        let seen2 = Arc::clone(&seen);
        assert!(set_rosout_sink(Some(Arc::new(move |r: RosoutRecord| {
            // Logging from inside the sink must not recurse.
            log::warn!("inside sink");
            if let Ok(mut v) = seen2.lock() {
                v.push(r);
            }
        }))));
        log::warn!("marker-warn-1");
        log::error!(target: "rustdds::network", "marker-dds");
        log::debug!("marker-debug");
        set_rosout_sink(None);
        log::warn!("marker-after");
        let seen = seen.lock().unwrap();
        let mine: Vec<&RosoutRecord> = seen
            .iter()
            .filter(|r| r.msg.starts_with("marker"))
            .collect();
        assert_eq!(mine.len(), 1, "{mine:?}");
        assert_eq!(mine[0].msg, "marker-warn-1");
        assert_eq!(mine[0].level, 30);
        assert!(mine[0].file.ends_with("logging.rs"));
        assert!(mine[0].line > 0);
        assert!(!seen.iter().any(|r| r.msg == "inside sink"));
    }

    #[test]
    fn log_level_argument_sets_the_default_filter() {
        let parse = |args: &[&str]| {
            riskmerge_params::RosArgs::parse(args.iter().copied())
                .unwrap()
                .0
        };
        assert_eq!(filter_for_log_level(&parse(&[])), DEFAULT_FILTER);
        let f = filter_for_log_level(&parse(&["--ros-args", "--log-level", "debug"]));
        assert!(f.starts_with("debug,rustdds=error"), "{f}");
        let f = filter_for_log_level(&parse(&["--ros-args", "--log-level", "FATAL"]));
        assert!(f.starts_with("error,"), "{f}");
        let f = filter_for_log_level(&parse(&["--ros-args", "--log-level", "rcl:=debug"]));
        assert_eq!(f, DEFAULT_FILTER);
    }

    #[test]
    fn level_mapping() {
        assert_eq!(rosout_level(log::Level::Error), 40);
        assert_eq!(rosout_level(log::Level::Warn), 30);
        assert_eq!(rosout_level(log::Level::Info), 20);
        assert_eq!(rosout_level(log::Level::Debug), 10);
        assert_eq!(rosout_level(log::Level::Trace), 10);
    }
}
