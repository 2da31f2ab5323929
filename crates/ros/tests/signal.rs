//! SIGTERM and SIGINT request a clean shutdown instead of killing the process.
//! (Its own test binary: the handler is process-wide.)

use std::process::Command;
use std::time::Duration;

use riskmerge_ros::Shutdown;

#[test]
fn sigterm_sets_the_flag_and_wakes_waiters() {
    let shutdown = Shutdown::install().unwrap();
    let again = Shutdown::install().unwrap();
    assert!(!shutdown.is_requested());
    let status = Command::new("kill")
        .args(["-TERM", &std::process::id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    assert!(shutdown.wait_timeout(Duration::from_secs(5)));
    assert!(again.is_requested(), "install() returns the same flag");
    futures::executor::block_on(again.requested());
}
