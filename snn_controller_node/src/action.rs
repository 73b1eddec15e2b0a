//! From output spikes to an action and wheel speeds (MODEL.md §4).

use std::fmt;

/// Wheel speed v_max in rad/s (MODEL.md §5 decision): 2.85 rad/s = 0.0584 m/s with the
/// 0.0205 m wheel radius. Calibrated so that the scripted reference pilot, driving with the
/// network's three actions, needs 700 robot steps on average from the phototaxis start zone to
/// the goal, the paper's optimum (`cargo run --release -p arena_sim_node --example calibrate`;
/// docs/model-notes/arena.md, "Calibration of v_max").
pub const WHEEL_SPEED_MAX: f64 = 2.85;

/// One of the three actions of MODEL.md §4.
///
/// ```
/// use snn_controller_node::action::Action;
/// assert_eq!(Action::from_outputs(true, false), Action::Left);
/// assert_eq!(Action::from_outputs(false, false), Action::Forward);
/// assert_eq!(Action::Left.wheel_speeds(2.0), (1.0, 2.0));
/// assert_eq!(Action::Right.as_str(), "right");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Action {
    /// Both wheels at v_max.
    Forward,
    /// Left wheel v_max/2, right wheel v_max.
    Left,
    /// Left wheel v_max, right wheel v_max/2.
    Right,
}

impl Action {
    /// §4: (high, high) → forward, (high, low) → left, (low, high) → right,
    /// (low, low) → forward [decision].
    pub fn from_outputs(high0: bool, high1: bool) -> Action {
        match (high0, high1) {
            (true, false) => Action::Left,
            (false, true) => Action::Right,
            (true, true) | (false, false) => Action::Forward,
        }
    }

    /// (left, right) wheel speeds in rad/s for the given v_max (§4).
    pub fn wheel_speeds(self, wheel_speed_max: f64) -> (f64, f64) {
        let half = wheel_speed_max / 2.0;
        match self {
            Action::Forward => (wheel_speed_max, wheel_speed_max),
            Action::Left => (half, wheel_speed_max),
            Action::Right => (wheel_speed_max, half),
        }
    }

    /// "forward", "left" or "right".
    pub fn as_str(self) -> &'static str {
        match self {
            Action::Forward => "forward",
            Action::Left => "left",
            Action::Right => "right",
        }
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// §4: all four output cases and their wheel speeds with v_max = 3.
    #[test]
    fn section4_all_four_output_cases() {
        assert_eq!(Action::from_outputs(true, true), Action::Forward);
        assert_eq!(Action::from_outputs(true, false), Action::Left);
        assert_eq!(Action::from_outputs(false, true), Action::Right);
        assert_eq!(Action::from_outputs(false, false), Action::Forward);
        assert_eq!(Action::Forward.wheel_speeds(3.0), (3.0, 3.0));
        assert_eq!(Action::Left.wheel_speeds(3.0), (1.5, 3.0));
        assert_eq!(Action::Right.wheel_speeds(3.0), (3.0, 1.5));
    }

    /// §5: v_max "about 0.06 m/s" at the 0.0205 m wheel radius (calibrated: 0.0584 m/s).
    #[test]
    fn section5_wheel_speed_max_is_about_6_cm_per_s() {
        let v = WHEEL_SPEED_MAX * 0.0205;
        assert!((0.058..0.059).contains(&v), "{v}");
    }
}
