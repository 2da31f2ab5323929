//! sim_bridge's real-time command watchdog, as a vehicle's drive-by-wire does: the newest
//! `/control/command` is applied (zero-order hold) only while it is recent by sim_bridge's
//! own clock (the simulation time, which sim_bridge owns); a command stamped more than
//! `run.command_timeout_s` before now — the controller gone, or answering data that came
//! late — is replaced by the hold command (straight wheels, braking at
//! `run.hold_decel_mps2`), and a command stamped beyond now + `suite.max_future_s` is
//! rejected, so neither a dead controller nor one far-future stamp makes the AV drive on
//! the last command for ever. A controller that never sends a command is treated alike:
//! the AV coasts (zero acceleration, straight) only for the timeout after the run starts,
//! then holds. Lockstep does not use it (each step waits for the command of
//! its own stamp).

use riskmerge_sim_bridge::EgoCommand;

/// What the watchdog made of a received command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Received {
    /// Taken as the newest command.
    Taken,
    /// A non-finite acceleration or steering angle: rejected.
    NonFinite,
    /// Stamped this far (s) beyond now + the future bound: rejected.
    Future(f64),
}

/// The real-time command watchdog (see the module docs).
#[derive(Debug, Clone)]
pub struct CommandWatch {
    timeout_s: f64,
    max_future_s: f64,
    hold: EgoCommand,
    last: Option<(f64, EgoCommand)>,
    start_s: f64,
}

impl CommandWatch {
    /// A watchdog holding after `timeout_s`, rejecting stamps beyond `max_future_s`, with
    /// the hold command braking at `hold_decel_mps2` (positive), for a run starting at
    /// `start_s` (sim time).
    pub fn new(timeout_s: f64, max_future_s: f64, hold_decel_mps2: f64, start_s: f64) -> Self {
        CommandWatch {
            timeout_s,
            max_future_s,
            hold: EgoCommand {
                accel: -hold_decel_mps2,
                steer: 0.0,
            },
            last: None,
            start_s,
        }
    }

    /// A command stamped `stamp_s` arrived when sim_bridge's clock read `now_s`.
    pub fn received(&mut self, now_s: f64, stamp_s: f64, c: EgoCommand) -> Received {
        if !(c.accel.is_finite() && c.steer.is_finite() && stamp_s.is_finite()) {
            return Received::NonFinite;
        }
        let ahead = stamp_s - now_s;
        if ahead > self.max_future_s {
            return Received::Future(ahead - self.max_future_s);
        }
        if self.last.is_none_or(|(s, _)| stamp_s >= s) {
            self.last = Some((stamp_s, c));
        }
        Received::Taken
    }

    /// The command to apply at `now_s`, and whether it is the hold command because the
    /// newest one is older than the timeout. Before any command: zero acceleration and
    /// steering (the AV's initial state is the scenario's), not held, for the timeout after
    /// the start; later, the hold command (no controller has answered).
    pub fn command(&self, now_s: f64) -> (EgoCommand, bool) {
        match self.last {
            None if now_s - self.start_s > self.timeout_s => (self.hold, true),
            None => (
                EgoCommand {
                    accel: 0.0,
                    steer: 0.0,
                },
                false,
            ),
            Some((stamp, _)) if now_s - stamp > self.timeout_s => (self.hold, true),
            Some((_, c)) => (c, false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(accel: f64) -> EgoCommand {
        EgoCommand { accel, steer: 0.01 }
    }

    #[test]
    fn the_newest_command_holds_until_it_is_older_than_the_timeout() {
        let mut w = CommandWatch::new(0.5, 0.5, 1.7, 10.0);
        let zero = EgoCommand {
            accel: 0.0,
            steer: 0.0,
        };
        assert_eq!(w.command(10.0), (zero, false));
        assert_eq!(w.received(10.0, 10.0, cmd(1.0)), Received::Taken);
        assert_eq!(
            w.command(10.5),
            (cmd(1.0), false),
            "exactly the timeout: still applied"
        );
        let (c, held) = w.command(10.51);
        assert!(held);
        assert_eq!((c.accel, c.steer), (-1.7, 0.0));
        // A late command (stamped long ago) is stale at once.
        assert_eq!(w.received(12.0, 11.0, cmd(2.0)), Received::Taken);
        assert!(w.command(12.0).1);
        // An older stamp than the newest does not replace it.
        assert_eq!(w.received(12.0, 10.5, cmd(3.0)), Received::Taken);
        assert!(w.command(11.2).0.accel == 2.0);
    }

    #[test]
    fn no_command_at_all_is_held_once_the_timeout_after_the_start_has_passed() {
        let w = CommandWatch::new(1.0, 0.5, 4.0, 20.0);
        let zero = EgoCommand {
            accel: 0.0,
            steer: 0.0,
        };
        assert_eq!(w.command(20.0), (zero, false));
        assert_eq!(
            w.command(21.0),
            (zero, false),
            "exactly the timeout: still coasting"
        );
        let (c, held) = w.command(21.02);
        assert!(held, "no controller answered within the timeout");
        assert_eq!((c.accel, c.steer), (-4.0, 0.0));
    }

    #[test]
    fn far_future_and_non_finite_commands_are_rejected() {
        let mut w = CommandWatch::new(0.5, 0.5, 1.7, 10.0);
        assert_eq!(w.received(10.0, 10.0, cmd(1.0)), Received::Taken);
        assert!(matches!(w.received(10.0, 1e6, cmd(4.0)), Received::Future(a) if a > 9e5));
        assert_eq!(
            w.received(10.0, 10.5, cmd(2.0)),
            Received::Taken,
            "at the bound"
        );
        assert_eq!(w.received(10.6, 10.6, cmd(f64::NAN)), Received::NonFinite);
        // The far-future command latched nothing: a normal one later is applied.
        assert_eq!(w.received(10.7, 10.7, cmd(0.5)), Received::Taken);
        assert_eq!(w.command(10.8), (cmd(0.5), false));
    }
}
