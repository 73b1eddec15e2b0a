//! From output spikes to an action and wheel speeds (MODEL.md §4), and the readings of the
//! case §4 leaves open, both outputs low ([`LowLow`], applied by [`Drive`]).

use std::fmt;

/// An output is high if it spiked at least this often in a robot step (§4: more than half of 21).
pub const HIGH_SPIKES: u32 = 11;

/// Wheel speed v_max in rad/s (MODEL.md §5 decision, calibrated: 2.85 rad/s = 0.0584 m/s).
/// Defined in `snn_msgs::units`, since the simulator also reverses at it under the reading
/// `reverse=vmax`.
pub use snn_msgs::units::WHEEL_SPEED_MAX;

/// One of the three actions of MODEL.md §4.
///
/// ```
/// use snn_network::action::Action;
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
    /// (low, low) → forward \[decision\].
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

/// What (low, low), the output pair the paper does not map, drives (a reading of §4).
///
/// ```
/// use snn_network::action::LowLow;
/// assert_eq!(LowLow::default(), LowLow::Forward);
/// assert_eq!("stop".parse::<LowLow>().unwrap(), LowLow::Stop);
/// assert!("halt".parse::<LowLow>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LowLow {
    /// MODEL.md: forward (the action set stays at three).
    #[default]
    Forward,
    /// Both wheels stop.
    Stop,
    /// The previous robot step's wheel speeds again (stopped before the first step).
    Keep,
    /// Left (the "else" branch of a cascade whose last test is for right).
    Left,
    /// Right (the "else" branch of a cascade whose last test is for left).
    Right,
}

impl LowLow {
    /// Every reading, MODEL.md's first.
    pub const ALL: [LowLow; 5] = [
        LowLow::Forward,
        LowLow::Stop,
        LowLow::Keep,
        LowLow::Left,
        LowLow::Right,
    ];

    /// The reading's text name.
    pub fn name(self) -> &'static str {
        match self {
            LowLow::Forward => "forward",
            LowLow::Stop => "stop",
            LowLow::Keep => "keep",
            LowLow::Left => "left",
            LowLow::Right => "right",
        }
    }
}

impl fmt::Display for LowLow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A (low, low) reading's name that is none of [`LowLow::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown (low, low) reading `{given}`: expected one of forward, stop, keep, left, right")]
pub struct UnknownLowLow {
    /// The text that was given.
    pub given: String,
}

impl std::str::FromStr for LowLow {
    type Err = UnknownLowLow;
    fn from_str(s: &str) -> Result<LowLow, UnknownLowLow> {
        LowLow::ALL
            .into_iter()
            .find(|r| r.name() == s)
            .ok_or_else(|| UnknownLowLow {
                given: s.to_owned(),
            })
    }
}

/// Output spikes → wheel speeds under a [`LowLow`] reading, for one trial: it remembers
/// the previous step's wheel speeds for [`LowLow::Keep`]. Under [`LowLow::Forward`] it
/// gives exactly `action.wheel_speeds(v_max)`.
///
/// ```
/// use snn_network::action::{Action, Drive, LowLow};
/// let mut drive = Drive::new(LowLow::Keep, 2.0);
/// assert_eq!(drive.wheels(Action::Forward, [0, 0]), (0.0, 0.0)); // stopped at the start
/// assert_eq!(drive.wheels(Action::Left, [11, 0]), (1.0, 2.0));
/// assert_eq!(drive.wheels(Action::Forward, [3, 10]), (1.0, 2.0)); // kept
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    low_low: LowLow,
    wheel_speed_max: f64,
    previous: (f64, f64),
}

impl Drive {
    /// A new trial's mapping (nothing driven yet: "keep" keeps the robot stopped).
    pub fn new(low_low: LowLow, wheel_speed_max: f64) -> Drive {
        Drive {
            low_low,
            wheel_speed_max,
            previous: (0.0, 0.0),
        }
    }

    /// The (left, right) wheel speeds, rad/s, of a robot step whose §4 action is
    /// `action` and whose outputs spiked `output_spikes` times.
    pub fn wheels(&mut self, action: Action, output_spikes: [u32; 2]) -> (f64, f64) {
        let low_low = output_spikes.iter().all(|&s| s < HIGH_SPIKES);
        let wheels = match (low_low, self.low_low) {
            (false, _) | (true, LowLow::Forward) => action.wheel_speeds(self.wheel_speed_max),
            (true, LowLow::Stop) => (0.0, 0.0),
            (true, LowLow::Keep) => self.previous,
            (true, LowLow::Left) => Action::Left.wheel_speeds(self.wheel_speed_max),
            (true, LowLow::Right) => Action::Right.wheel_speeds(self.wheel_speed_max),
        };
        self.previous = wheels;
        wheels
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The (low, low) readings on a silent step after a left step: forward (MODEL.md),
    /// stop, keep (left again), left, right; a step with a high output is §4's under all.
    #[test]
    fn low_low_readings_on_a_silent_step() {
        let expect = [
            (LowLow::Forward, (3.0, 3.0)),
            (LowLow::Stop, (0.0, 0.0)),
            (LowLow::Keep, (1.5, 3.0)),
            (LowLow::Left, (1.5, 3.0)),
            (LowLow::Right, (3.0, 1.5)),
        ];
        for (reading, wheels) in expect {
            let mut drive = Drive::new(reading, 3.0);
            assert_eq!(drive.wheels(Action::Left, [15, 2]), (1.5, 3.0));
            assert_eq!(drive.wheels(Action::Forward, [10, 0]), wheels, "{reading}");
            assert_eq!(drive.wheels(Action::Right, [0, 11]), (3.0, 1.5));
            assert_eq!(reading.name().parse::<LowLow>().unwrap(), reading);
        }
        assert!("halt"
            .parse::<LowLow>()
            .unwrap_err()
            .to_string()
            .contains("keep"));
    }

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
