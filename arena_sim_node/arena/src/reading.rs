//! The arena's *readings*: the choices MODEL.md §5–§7 had to make where the paper is
//! silent, each as a typed option whose default is MODEL.md's choice (the reading `spec`).
//!
//! [`ArenaReading`] combines them; [`crate::Trial::with_reading`] runs a trial under one.
//! Under `ArenaReading::default()` every trial is bit for bit the trial of MODEL.md. What
//! each option reads in the paper is in docs/model-notes/readings.md; the text names
//! (`occluded`, `unoccluded`, …) are what `evolver_node --reading` accepts.
//!
//! ```
//! use snn_arena::reading::{ArenaReading, Occlusion};
//! let spec = ArenaReading::default();
//! assert_eq!(spec.light, Occlusion::Occluded);
//! let other = ArenaReading { light: Occlusion::Unoccluded, ..spec };
//! assert_ne!(other, spec);
//! ```

pub use snn_msgs::reading::{split_reading_text, Choice, ReadingTextError};
use snn_msgs::reading_choice;

reading_choice! {
    /// §5: whether the box and the walls block the bulb's direct light.
    Occlusion {
        /// MODEL.md: 0 direct light when a wall or the box lies between sensor and bulb.
        Occluded = "occluded",
        /// Nothing blocks the light (a simulator light sensor's default).
        Unoccluded = "unoccluded",
    }
}

reading_choice! {
    /// §5: how the sensor noise's ±2 % (IR) / ±10 % (light) is read.
    NoiseModel {
        /// MODEL.md: uniform ±0.02 / ±0.10 added to the scaled value.
        Additive = "additive",
        /// Uniform ±2 % / ±10 % of the scaled value (v · (1 + u)).
        Relative = "relative",
    }
}

reading_choice! {
    /// §5: how far the IR sensors see.
    IrRange {
        /// MODEL.md: 0.07 m, the e-puck table's end.
        Cm7 = "7cm",
        /// 0.04 m: the table up to 4 cm, rescaled so that 4 cm reads 0.
        Cm4 = "4cm",
    }
}

reading_choice! {
    /// §5: what a bump does ("immediately reverse 10cm (an effective penalty of 10 robot
    /// steps spent reversing)").
    BumpRule {
        /// MODEL.md: 10 robot steps reversing 0.01 m each, commands ignored.
        Reverse = "reverse",
        /// The 10 cm reversal made within the bumping step; the network drives again from
        /// the next step.
        ReverseAtOnce = "reverse-at-once",
        /// No reversal: the move is just refused (the bump sensor still fires).
        Refuse = "refuse",
    }
}

reading_choice! {
    /// §7: where the T-maze bulb is (the text says "top-centre of the arena (x=0.5, y=1)").
    TMazeBulb {
        /// MODEL.md: (0.5, 1), the coordinates the paper gives.
        Offset = "x0.5",
        /// (0, 1), the paper's words "top-centre".
        TopCentre = "top-centre",
    }
}

reading_choice! {
    /// §7: the T-maze cross-bar's width.
    CrossBar {
        /// MODEL.md: y ∈ [0.2, 1].
        Wide = "wide",
        /// y ∈ [0.6, 1]: arms as wide as half the stem.
        Narrow = "narrow",
    }
}

reading_choice! {
    /// §7: what happens when the robot enters R1 again in phase 2.
    R1InPhase2 {
        /// MODEL.md: nothing, the run goes on (R2 may still be reached after).
        GoesOn = "goes-on",
        /// The run ends there, with fitness 4000 + st₁ (as a trip ends at the chosen arm
        /// end in the dynamic T-maze).
        EndsRun = "ends-run",
    }
}

reading_choice! {
    /// §5: how a light sensor's irradiance E becomes its [0, 1] input (before noise).
    LightMap {
        /// MODEL.md: logarithmic from E at 2.9 m (→ 0) to E at 0.05 m (→ 1); no light 0.
        Log = "log",
        /// 1 − the logarithmic map: high in the dark, as the Webots e-puck light sensor.
        Inverted = "inverted",
        /// Linear (min–max) in E between the same two irradiances.
        Linear = "linear",
    }
}

reading_choice! {
    /// §5: how fast the robot reverses after a bump ("reverse 10cm").
    ReverseSpeed {
        /// MODEL.md: 0.01 m per robot step (10 cm over the 10 steps).
        Cm1 = "1cm",
        /// The drive's v_max: v_max · 64 ms (3.74 mm) per robot step.
        Vmax = "vmax",
    }
}

reading_choice! {
    /// §7: how big the T-maze's reward zones at the arm ends are.
    RewardZones {
        /// MODEL.md: the arm's last 0.2 m, R1 x < −0.8 and R2 x > 0.8 in the cross-bar.
        ArmEnd = "arm-end",
        /// The arm's last 0.1 m: R1 x < −0.9 and R2 x > 0.9 in the cross-bar.
        Small = "small",
    }
}

/// The arena's part of a reading: every §5–§7 option a trial depends on.
///
/// `Default` is MODEL.md (the reading `spec`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct ArenaReading {
    /// §5 light occlusion.
    pub light: Occlusion,
    /// §5 sensor noise.
    pub noise: NoiseModel,
    /// §5 IR range.
    pub ir_range: IrRange,
    /// §5 bump rule.
    pub bump: BumpRule,
    /// §7 bulb position.
    pub bulb: TMazeBulb,
    /// §7 cross-bar width.
    pub crossbar: CrossBar,
    /// §7 R1 entered in phase 2.
    pub r1_in_phase2: R1InPhase2,
    /// §5 light sensor map.
    pub light_map: LightMap,
    /// §5 bump reversal speed.
    pub reverse: ReverseSpeed,
    /// §7 reward zone size.
    pub zones: RewardZones,
}

impl ArenaReading {
    /// MODEL.md's reading.
    pub fn spec() -> ArenaReading {
        ArenaReading::default()
    }

    /// The T-maze's cross-bar lower edge, m: 0.2 (MODEL.md) or 0.6 (narrow).
    pub fn crossbar_floor(&self) -> f64 {
        match self.crossbar {
            CrossBar::Wide => 0.2,
            CrossBar::Narrow => 0.6,
        }
    }

    /// The T-maze bulb's x, m: 0.5 (MODEL.md) or 0 (top-centre).
    pub fn tmaze_bulb_x(&self) -> f64 {
        match self.bulb {
            TMazeBulb::Offset => 0.5,
            TMazeBulb::TopCentre => 0.0,
        }
    }

    /// The distance reversed per robot step after a bump, m:
    /// [`crate::robot::REVERSE_PER_STEP`] (MODEL.md, 0.01) or
    /// [`crate::robot::REVERSE_PER_STEP_VMAX`] (v_max · 64 ms).
    pub fn reverse_per_step(&self) -> f64 {
        match self.reverse {
            ReverseSpeed::Cm1 => crate::robot::REVERSE_PER_STEP,
            ReverseSpeed::Vmax => crate::robot::REVERSE_PER_STEP_VMAX,
        }
    }

    /// |x| beyond which the robot's centre is in a T-maze reward zone (R1 left, R2
    /// right, in the cross-bar), m: 0.8 (MODEL.md) or 0.9 (small).
    pub fn reward_zone_edge(&self) -> f64 {
        match self.zones {
            RewardZones::ArmEnd => 0.8,
            RewardZones::Small => 0.9,
        }
    }
}

/// One option of [`ArenaReading`] seen through its text names (any [`Choice`]).
trait Slot {
    fn value(&self) -> &'static str;
    fn values(&self) -> Vec<&'static str>;
    fn set(&mut self, text: &str) -> bool;
}

impl<C: Choice> Slot for C {
    fn value(&self) -> &'static str {
        self.name()
    }
    fn values(&self) -> Vec<&'static str> {
        C::names()
    }
    fn set(&mut self, text: &str) -> bool {
        self.set_named(text)
    }
}

impl ArenaReading {
    /// The options' keys in the text form, in canonical order (the evolver's
    /// `--reading` uses the same names).
    pub const KEYS: [&'static str; 10] = [
        "light",
        "noise",
        "ir",
        "bump",
        "bulb",
        "crossbar",
        "r1-in-phase2",
        "light-map",
        "reverse",
        "zones",
    ];

    fn slot(&self, key: &str) -> Option<&dyn Slot> {
        Some(match key {
            "light" => &self.light,
            "noise" => &self.noise,
            "ir" => &self.ir_range,
            "bump" => &self.bump,
            "bulb" => &self.bulb,
            "crossbar" => &self.crossbar,
            "r1-in-phase2" => &self.r1_in_phase2,
            "light-map" => &self.light_map,
            "reverse" => &self.reverse,
            "zones" => &self.zones,
            _ => return None,
        })
    }

    fn slot_mut(&mut self, key: &str) -> Option<&mut dyn Slot> {
        Some(match key {
            "light" => &mut self.light,
            "noise" => &mut self.noise,
            "ir" => &mut self.ir_range,
            "bump" => &mut self.bump,
            "bulb" => &mut self.bulb,
            "crossbar" => &mut self.crossbar,
            "r1-in-phase2" => &mut self.r1_in_phase2,
            "light-map" => &mut self.light_map,
            "reverse" => &mut self.reverse,
            "zones" => &mut self.zones,
            _ => return None,
        })
    }
}

/// The text form: `spec`, or the changed options as `key=value` in [`ArenaReading::KEYS`]
/// order (what `StartTrial.reading` carries).
impl std::fmt::Display for ArenaReading {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let spec = ArenaReading::spec();
        let changed: Vec<String> = ArenaReading::KEYS
            .iter()
            .filter_map(|key| {
                let (value, base) = (self.slot(key)?.value(), spec.slot(key)?.value());
                (value != base).then(|| format!("{key}={value}"))
            })
            .collect();
        if changed.is_empty() {
            f.write_str("spec")
        } else {
            f.write_str(&changed.join(","))
        }
    }
}

impl std::str::FromStr for ArenaReading {
    type Err = ReadingTextError;
    fn from_str(text: &str) -> Result<ArenaReading, ReadingTextError> {
        let mut reading = ArenaReading::spec();
        for (key, value) in split_reading_text(text, &ArenaReading::KEYS)? {
            let Some(slot) = reading.slot_mut(key) else {
                unreachable!("split_reading_text passes only ArenaReading::KEYS");
            };
            if !slot.set(value) {
                return Err(ReadingTextError {
                    text: text.trim().to_owned(),
                    problem: format!(
                        "unknown value `{value}` for `{key}`: expected one of {}",
                        slot.values().join(", ")
                    ),
                });
            }
        }
        Ok(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text form round-trips for every one-change reading, and bad text is refused
    /// with what would be valid.
    #[test]
    fn the_text_form_round_trips_and_refuses_what_is_not_an_arena_option() {
        assert_eq!(ArenaReading::spec().to_string(), "spec");
        assert_eq!("".parse::<ArenaReading>().unwrap(), ArenaReading::spec());
        for key in ArenaReading::KEYS {
            let values = ArenaReading::spec().slot(key).unwrap().values();
            for value in values.iter().skip(1) {
                let text = format!("{key}={value}");
                let r: ArenaReading = text.parse().unwrap();
                assert_ne!(r, ArenaReading::spec(), "{text}");
                assert_eq!(r.to_string(), text);
            }
        }
        let r: ArenaReading = "crossbar=narrow, light=unoccluded".parse().unwrap();
        assert_eq!(r.to_string(), "light=unoccluded,crossbar=narrow");
        let err = |t: &str| t.parse::<ArenaReading>().unwrap_err().to_string();
        assert!(
            err("lowlow=stop").contains("unknown key `lowlow`"),
            "{}",
            err("lowlow=stop")
        );
        assert!(err("bump=jump").contains("reverse, reverse-at-once, refuse"));
        assert!(err("light").contains("not key=value"));
        assert!(err("ir=4cm,ir=7cm").contains("given twice"));
    }

    #[test]
    fn the_default_of_every_option_is_model_md() {
        let spec = ArenaReading::spec();
        assert_eq!(spec.light, Occlusion::Occluded);
        assert_eq!(spec.noise, NoiseModel::Additive);
        assert_eq!(spec.ir_range, IrRange::Cm7);
        assert_eq!(spec.bump, BumpRule::Reverse);
        assert_eq!(spec.bulb, TMazeBulb::Offset);
        assert_eq!(spec.crossbar, CrossBar::Wide);
        assert_eq!(spec.r1_in_phase2, R1InPhase2::GoesOn);
        assert_eq!(spec.light_map, LightMap::Log);
        assert_eq!(spec.reverse, ReverseSpeed::Cm1);
        assert_eq!(spec.zones, RewardZones::ArmEnd);
        assert_eq!(BumpRule::ALL.len(), 3);
        assert_eq!(BumpRule::ReverseAtOnce.to_string(), "reverse-at-once");
    }
}
