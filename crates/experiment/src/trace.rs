//! Words for run traces (the `trace_run` and `soak_trace` examples): where the other vehicle
//! of a collision was, relative to the AV.

use riskmerge_sim_bridge::{Collision, EGO_ID, Sim};

/// `# hit vehicle …` for collision `c` of `sim`: the other vehicle's id, lane and target
/// lane, its offset from the AV (dx > 0: ahead; dy > 0: to the left), speed and
/// acceleration, and the AV's speed, lateral position, heading and lane. `None` when the AV
/// or the other vehicle is no longer in the simulation.
pub fn collision_line(sim: &Sim, c: &Collision) -> Option<String> {
    let ego = sim.ego()?;
    let other = if c.a == EGO_ID { c.b } else { c.a };
    let v = sim.vehicle(other)?;
    Some(format!(
        "# hit vehicle {} (lane {:?}, target {:?}): dx = {:.2} m, dy = {:.2} m, v = {:.2}, a = {:.2}; AV v = {:.2}, y = {:.2}, psi = {:.3}, lane {:?}",
        v.id,
        v.lane,
        v.target_lane,
        v.x - ego.x,
        v.y - ego.y,
        v.speed,
        v.accel,
        ego.speed,
        ego.y,
        ego.heading,
        ego.lane
    ))
}

/// The AV stack of a run, stepped one cycle at a time (the runner's own chain).
pub use crate::run::{Cycle, Stack};
