//! Finding the SUMO executables and running `sumo` as a child process that never outlives
//! us: it is killed (and reaped) on drop, and — Linux — it gets `PR_SET_PDEATHSIG = SIGKILL`,
//! so the kernel kills it when the process (thread) that started it dies, even by SIGKILL
//! or abort, when no destructor runs. It also gets its own process group, so a Ctrl-C on
//! the terminal reaches only us and we decide how it ends.
//!
//! Caveat of PDEATHSIG: it fires when the *thread* that spawned the child exits. Create a
//! `SumoSim` in the thread that uses it (the runner's worker threads do), not in a
//! short-lived helper thread that hands it over.

use std::net::{Ipv4Addr, SocketAddr, TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::sumo::error::SumoError;

/// The repository root this crate was built in (for `<repo>/.venv`).
fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `<venv>/lib/python3.*/site-packages/sumo/bin/<tool>` if present.
fn venv_tool(venv: &Path, tool: &str) -> Option<PathBuf> {
    let lib = std::fs::read_dir(venv.join("lib")).ok()?;
    let mut dirs: Vec<PathBuf> = lib.filter_map(|e| e.ok().map(|e| e.path())).collect();
    dirs.sort();
    dirs.into_iter()
        .map(|d| d.join("site-packages/sumo/bin").join(tool))
        .find(|p| p.is_file())
}

fn is_script(p: &Path) -> bool {
    std::fs::read(p).is_ok_and(|b| b.starts_with(b"#!"))
}

/// Locate `tool` (`sumo` or `netconvert`): the explicit path if given; else
/// `$SUMO_HOME/bin/<tool>`; else the `eclipse-sumo` wheel in `$VIRTUAL_ENV`, `./.venv` or
/// `<repo>/.venv`; else `<tool>` on `PATH` (a pip wrapper script there is resolved to the
/// real executable beside its venv, so that killing the child kills SUMO itself).
pub fn find_tool(tool: &'static str, explicit: Option<&Path>) -> Result<PathBuf, SumoError> {
    find_tool_relative(tool, explicit).map(|p| std::path::absolute(&p).unwrap_or(p))
}

fn find_tool_relative(tool: &'static str, explicit: Option<&Path>) -> Result<PathBuf, SumoError> {
    let mut looked = Vec::new();
    if let Some(p) = explicit {
        if p.is_file() {
            return Ok(p.to_path_buf());
        }
        return Err(SumoError::BinaryNotFound {
            tool,
            looked: format!("{} (configured)", p.display()),
        });
    }
    if let Some(home) = std::env::var_os("SUMO_HOME") {
        let p = Path::new(&home).join("bin").join(tool);
        if p.is_file() {
            return Ok(p);
        }
        looked.push(p.display().to_string());
    }
    let mut venvs: Vec<PathBuf> = std::env::var_os("VIRTUAL_ENV")
        .map(PathBuf::from)
        .into_iter()
        .collect();
    venvs.push(PathBuf::from(".venv"));
    venvs.push(repo_root().join(".venv"));
    for v in &venvs {
        if let Some(p) = venv_tool(v, tool) {
            return Ok(p);
        }
        looked.push(format!(
            "{}/lib/python3*/site-packages/sumo/bin",
            v.display()
        ));
    }
    if let Some(path) = std::env::var_os("PATH") {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(tool);
            if p.is_file() {
                if is_script(&p)
                    && let Some(real) = dir.parent().and_then(|v| venv_tool(v, tool))
                {
                    return Ok(real);
                }
                return Ok(p);
            }
        }
        looked.push("PATH".to_string());
    }
    Err(SumoError::BinaryNotFound {
        tool,
        looked: looked.join(", "),
    })
}

/// A free loopback TCP port (bound, read, released).
pub fn free_port() -> Result<u16, SumoError> {
    let l = TcpListener::bind((Ipv4Addr::LOCALHOST, 0))
        .map_err(|e| SumoError::io("finding a free loopback port", e))?;
    l.local_addr()
        .map(|a| a.port())
        .map_err(|e| SumoError::io("reading the bound port", e))
}

/// Read and write timeout of the TraCI socket: one step of the scenarios takes SUMO
/// milliseconds, so a minute without an answer means it hung.
pub const TRACI_IO_TIMEOUT: Duration = Duration::from_secs(60);

/// Sets the read and write timeouts of a TraCI socket: a SUMO that stops answering (hung,
/// stopped) becomes an I/O error instead of a hang.
pub fn set_io_timeouts(s: &TcpStream, timeout: Duration) -> Result<(), SumoError> {
    s.set_read_timeout(Some(timeout))
        .and_then(|()| s.set_write_timeout(Some(timeout)))
        .map_err(|e| SumoError::io("setting the TraCI socket timeouts", e))
}

/// A running `sumo`; killed and reaped on drop.
#[derive(Debug)]
pub struct SumoProcess {
    child: Child,
    log: PathBuf,
    /// The TraCI port.
    pub port: u16,
}

impl SumoProcess {
    /// Start `binary` with `args` plus `--remote-port <free port>`; its output goes to a
    /// log file in the temp directory (shown in errors, removed on drop).
    pub fn spawn(binary: &Path, args: &[String]) -> Result<SumoProcess, SumoError> {
        let port = free_port()?;
        let log =
            std::env::temp_dir().join(format!("riskmerge-sumo-{}-{port}.log", std::process::id()));
        let out = std::fs::File::create(&log)
            .map_err(|e| SumoError::io(format!("creating {}", log.display()), e))?;
        let err = out
            .try_clone()
            .map_err(|e| SumoError::io("duplicating the log handle", e))?;
        let mut cmd = Command::new(binary);
        // The eclipse-sumo wheel is a SUMO_HOME (bin/, data/); without it sumo warns and
        // skips XML validation.
        if std::env::var_os("SUMO_HOME").is_none()
            && let Some(home) = binary.parent().and_then(Path::parent)
            && home.join("data").is_dir()
        {
            cmd.env("SUMO_HOME", home);
        }
        cmd.args(args)
            .arg("--remote-port")
            .arg(port.to_string())
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .process_group(0);
        // SAFETY: the closure runs in the forked child before exec and only calls
        // async-signal-safe functions (prctl, getppid, _exit).
        unsafe {
            let parent = libc::getpid();
            cmd.pre_exec(move || {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                // The parent may already have died between fork and prctl.
                if libc::getppid() != parent {
                    libc::_exit(1);
                }
                Ok(())
            });
        }
        let child = cmd
            .spawn()
            .map_err(|e| SumoError::io(format!("starting {}", binary.display()), e))?;
        Ok(SumoProcess { child, log, port })
    }

    /// The child's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// The tail of SUMO's output (for error messages).
    pub fn log_tail(&self) -> String {
        let text = std::fs::read_to_string(&self.log).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        let tail = lines[lines.len().saturating_sub(12)..].join("\n");
        if tail.is_empty() {
            String::new()
        } else {
            format!("; sumo said:\n{tail}")
        }
    }

    /// Connect to the TraCI port, retrying until SUMO listens or `timeout` passes (or SUMO
    /// exits, whose output is then reported).
    pub fn connect(&mut self, timeout: Duration) -> Result<TcpStream, SumoError> {
        let addr = SocketAddr::from((Ipv4Addr::LOCALHOST, self.port));
        let start = Instant::now();
        loop {
            if let Ok(s) = TcpStream::connect_timeout(&addr, Duration::from_millis(200)) {
                s.set_nodelay(true)
                    .map_err(|e| SumoError::io("setting TCP_NODELAY", e))?;
                set_io_timeouts(&s, TRACI_IO_TIMEOUT)?;
                return Ok(s);
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                return Err(SumoError::ToolFailed {
                    tool: "sumo",
                    status: status.to_string(),
                    stderr: self.log_tail(),
                });
            }
            if start.elapsed() >= timeout {
                return Err(SumoError::ConnectTimeout {
                    port: self.port,
                    waited_s: timeout.as_secs_f64(),
                    stderr: self.log_tail(),
                });
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Wait up to `timeout` for SUMO to exit on its own (after a TraCI close).
    pub fn wait_exit(&mut self, timeout: Duration) -> bool {
        let start = Instant::now();
        while start.elapsed() < timeout {
            if let Ok(Some(_)) = self.child.try_wait() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        false
    }
}

impl Drop for SumoProcess {
    fn drop(&mut self) {
        if !matches!(self.child.try_wait(), Ok(Some(_))) {
            // Ignored: the child may exit between the check and the kill.
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
        let _ = std::fs::remove_file(&self.log);
    }
}
