//! Range checks of [`ScenarioConfig`]; every error names the dotted field.

use crate::config::{ScenarioConfig, ScenarioKind, Spread};
use crate::error::ConfigError;
use crate::road::Road;

/// Shorthand to build a range error.
fn bad(field: &str, value: f64, expected: &str) -> ConfigError {
    ConfigError::OutOfRange {
        field: field.to_string(),
        value,
        expected: expected.to_string(),
    }
}

fn positive(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(field, v, "finite and > 0"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(field, v, "finite and >= 0"))
    }
}

fn spread(field: &str, s: &Spread, lo: f64) -> Result<(), ConfigError> {
    for (name, v) in [
        ("mean", s.mean),
        ("sd", s.sd),
        ("min", s.min),
        ("max", s.max),
    ] {
        if !v.is_finite() {
            return Err(bad(&format!("{field}.{name}"), v, "finite"));
        }
    }
    if s.sd < 0.0 {
        return Err(bad(&format!("{field}.sd"), s.sd, ">= 0"));
    }
    if s.min < lo {
        return Err(bad(&format!("{field}.min"), s.min, &format!(">= {lo}")));
    }
    if s.max < s.min {
        return Err(bad(&format!("{field}.max"), s.max, ">= min"));
    }
    Ok(())
}

impl ScenarioConfig {
    /// Check every field that does not depend on the road (see [`Self::validate_on`]);
    /// the error names the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive("dt", self.dt)?;
        positive("decision_interval_s", self.decision_interval_s)?;
        let ratio = self.decision_interval_s / self.dt;
        if (ratio - ratio.round()).abs() > 1e-6 || ratio.round() < 1.0 {
            return Err(bad(
                "decision_interval_s",
                self.decision_interval_s,
                "a positive multiple of dt",
            ));
        }
        positive("demand_veh_h_per_lane", self.demand_per_lane())?;
        non_negative("ramp_demand_veh_h", self.ramp_demand_veh_h)?;
        if !(0.0..=1.0).contains(&self.yielding_share) {
            return Err(bad("yielding_share", self.yielding_share, "in [0, 1]"));
        }
        non_negative("warm_up_s", self.warm_up_s)?;
        positive("max_run_s", self.max_run_s)?;
        self.validate_drivers()?;
        let i = &self.inflow;
        non_negative("inflow.min_headway_s", i.min_headway_s)?;
        let mean_headway = 3600.0 / self.demand_per_lane();
        if i.min_headway_s >= mean_headway {
            return Err(bad(
                "inflow.min_headway_s",
                i.min_headway_s,
                &format!("< the mean headway 3600/demand = {mean_headway:.3} s"),
            ));
        }
        positive("inflow.insertion_max_decel", i.insertion_max_decel)?;
        positive("inflow.insertion_lookahead", i.insertion_lookahead)?;
        positive("inflow.ramp_entry_speed", i.ramp_entry_speed)?;
        let y = &self.yielding;
        positive("yielding.max_decel", y.max_decel)?;
        non_negative("yielding.window_ahead", y.window_ahead)?;
        non_negative("yielding.move_left_bias", y.move_left_bias)?;
        non_negative("yielding.lookback_before_zone", y.lookback_before_zone)?;
        non_negative("yielding.signal_offset", y.signal_offset)?;
        self.validate_ego()
    }

    /// Check the fields that depend on the road (detectors on it, the AV's start
    /// positions on their lanes); the error names the first bad one.
    pub fn validate_on(&self, road: &Road) -> Result<(), ConfigError> {
        let (dets, name) = match self.kind {
            ScenarioKind::Merge => (&self.road.merge.detectors_x, "road.merge.detectors_x"),
            ScenarioKind::LaneChange => (
                &self.road.lane_change.detectors_x,
                "road.lane_change.detectors_x",
            ),
        };
        for (k, &x) in dets.iter().enumerate() {
            if !(x.is_finite() && x > 0.0 && x < road.length) {
                return Err(bad(&format!("{name}[{k}]"), x, "inside (0, map.length_m)"));
            }
        }
        let e = &self.ego;
        let len = e.bicycle.length;
        if let Some(m) = road.merge
            && !(e.merge_start_x > m.ramp_start_x + len && e.merge_start_x < m.merge_end_x - len)
        {
            return Err(bad(
                "ego.merge_start_x",
                e.merge_start_x,
                "on the merge lane (map.ramp_start_x_m + length, map.merge_end_x_m − length)",
            ));
        }
        if self.kind == ScenarioKind::LaneChange
            && !(e.lane_change_start_x > len && e.lane_change_start_x < road.length - 200.0)
        {
            return Err(bad(
                "ego.lane_change_start_x",
                e.lane_change_start_x,
                "inside (length, map.length_m − 200)",
            ));
        }
        Ok(())
    }

    fn validate_drivers(&self) -> Result<(), ConfigError> {
        let d = &self.drivers;
        spread("drivers.v0_factor", &d.v0_factor, 1e-3)?;
        spread("drivers.time_headway", &d.time_headway, 0.0)?;
        spread("drivers.s0", &d.s0, 0.0)?;
        spread("drivers.a_max", &d.a_max, 1e-3)?;
        spread("drivers.b_comf", &d.b_comf, 1e-3)?;
        positive("drivers.delta", d.delta)?;
        positive("drivers.b_max", d.b_max)?;
        spread("drivers.length", &d.length, 0.5)?;
        spread("drivers.width", &d.width, 0.5)?;
        spread("drivers.politeness", &d.politeness, 0.0)?;
        non_negative("drivers.lane_change_threshold", d.lane_change_threshold)?;
        positive("drivers.b_safe", d.b_safe)?;
        if !d.keep_right_bias.is_finite() {
            return Err(bad("drivers.keep_right_bias", d.keep_right_bias, "finite"));
        }
        non_negative("drivers.min_lane_change_speed", d.min_lane_change_speed)?;
        non_negative("drivers.lane_change_cooldown_s", d.lane_change_cooldown_s)?;
        spread(
            "drivers.lane_change_duration_s",
            &d.lane_change_duration_s,
            0.5,
        )?;
        positive("drivers.max_lane_change_heading", d.max_lane_change_heading)?;
        if d.max_lane_change_heading >= std::f64::consts::FRAC_PI_2 {
            return Err(bad(
                "drivers.max_lane_change_heading",
                d.max_lane_change_heading,
                "< π/2",
            ));
        }
        non_negative("drivers.lane_overlap_min", d.lane_overlap_min)?;
        spread("drivers.critical_lead_time", &d.critical_lead_time, 0.0)?;
        spread("drivers.critical_lag_time", &d.critical_lag_time, 0.0)?;
        positive("drivers.merge_b_safe", d.merge_b_safe)?;
        positive("drivers.merge_patience_s", d.merge_patience_s)?;
        non_negative("drivers.critical_gap_min", d.critical_gap_min)?;
        positive("drivers.lane_end_brake_decel", d.lane_end_brake_decel)
    }

    fn validate_ego(&self) -> Result<(), ConfigError> {
        let e = &self.ego;
        let b = &e.bicycle;
        for (name, v) in [
            ("ego.bicycle.lf", b.lf),
            ("ego.bicycle.lr", b.lr),
            ("ego.bicycle.length", b.length),
            ("ego.bicycle.width", b.width),
        ] {
            positive(name, v)?;
        }
        if let Some(reason) = e.idm.invalid_reason() {
            return Err(ConfigError::Invalid {
                field: "ego.idm".to_string(),
                reason,
            });
        }
        non_negative("ego.merge_initial_speed", e.merge_initial_speed)?;
        if !(1..=2).contains(&e.lane_change_lane) {
            return Err(bad(
                "ego.lane_change_lane",
                f64::from(e.lane_change_lane),
                "1 or 2 (the target is lane 3)",
            ));
        }
        positive("ego.slow_vehicle_speed", e.slow_vehicle_speed)?;
        positive("ego.slow_vehicle_gap", e.slow_vehicle_gap)?;
        non_negative("ego.clear_behind", e.clear_behind)?;
        non_negative("ego.clear_ahead", e.clear_ahead)?;
        positive("ego.max_steer", e.max_steer)?;
        if e.max_steer >= std::f64::consts::FRAC_PI_2 {
            return Err(bad("ego.max_steer", e.max_steer, "< π/2"));
        }
        positive("ego.max_accel", e.max_accel)?;
        positive("ego.max_brake", e.max_brake)?;
        non_negative("ego.finish_before_end", e.finish_before_end)
    }
}
