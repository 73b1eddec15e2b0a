//! Device models: the memristors of §2 as physical devices, with their imperfections, as
//! typed options of the network's reading ([`DeviceReading`], `NetworkReading::device`).
//! Every option is off by default, and a network with every model off is MODEL.md's bit
//! for bit (the general kernels run it); with any model on the network runs on the device
//! kernel (`network/device.rs`), which the reference kernel checks. What each option means
//! physically and its typical magnitude: docs/model-notes/devices.md.
//!
//! - `d2d=σ` device-to-device variation: each unipolar device's LRS and HRS conductances
//!   (0.9, 0.1) and each bipolar device's upper bound (1) and step Δw (0.001) are drawn
//!   once per network, lognormal with median the nominal value and σ of its logarithm.
//! - `c2c=σ` cycle-to-cycle variation: each unipolar switch lands at the device's state
//!   value times a lognormal factor, each bipolar step is Δw times one (σ of the log).
//! - `stuck-lrs=p`, `stuck-hrs=p` stuck-at faults: a share p of devices stuck in the LRS
//!   (bipolar: at its upper bound) or in the HRS (bipolar: at 0); they never change.
//! - `levels=L` limited bipolar levels: the weight is one of L levels from 0 to the
//!   device's upper bound, a step moves one level (L ≥ 2; off: Δw steps, 1001 levels).
//! - `sn=N` or `sn=A..B` the unipolar switch threshold S_n, fixed (MODEL.md: 4) or drawn
//!   per device uniformly from A..=B.
//! - `device-seed=N` the seed every draw comes from (a ChaCha8 stream per device site).
//!
//! ```
//! use snn_network::reading::device::{DeviceReading, SwitchThreshold};
//! let d: DeviceReading = "d2d=0.1,stuck-hrs=0.05,sn=2..6,device-seed=7".parse().unwrap();
//! assert_eq!(d.sn, SwitchThreshold::Drawn(2, 6));
//! assert_eq!(d.to_string(), "d2d=0.1,stuck-hrs=0.05,sn=2..6,device-seed=7");
//! assert!(DeviceReading::default().models_off());
//! let e = "levels=1".parse::<DeviceReading>().unwrap_err();
//! assert!(e.problem.contains("`levels`"), "{e}");
//! ```

use std::fmt;
use std::hash::{Hash, Hasher};
use std::str::FromStr;

use snn_msgs::reading::{split_reading_text, ReadingTextError};

use crate::network::S_N;

/// A non-negative finite number of a device option (a σ or a share), compared and hashed
/// by its bits (parsing never gives NaN or −0.0).
#[derive(Debug, Clone, Copy, Default)]
pub struct Magnitude(f64);

impl Magnitude {
    /// The value.
    pub fn get(self) -> f64 {
        self.0
    }

    /// Whether it is 0 (the option off).
    pub fn is_zero(self) -> bool {
        self.0 == 0.0
    }

    /// `x` if it is finite and ≥ 0 (−0.0 becomes +0.0).
    pub fn new(x: f64) -> Option<Magnitude> {
        (x.is_finite() && x >= 0.0).then_some(Magnitude(x + 0.0))
    }
}

impl PartialEq for Magnitude {
    fn eq(&self, other: &Magnitude) -> bool {
        self.0.to_bits() == other.0.to_bits()
    }
}

impl Eq for Magnitude {}

impl Hash for Magnitude {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.to_bits().hash(state);
    }
}

impl fmt::Display for Magnitude {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The unipolar switch threshold S_n of §3.5, per device.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SwitchThreshold {
    /// Every device the same (MODEL.md: [`S_N`] = 4).
    Fixed(u8),
    /// Each device's drawn uniformly from `lo..=hi`.
    Drawn(u8, u8),
}

impl Default for SwitchThreshold {
    fn default() -> SwitchThreshold {
        SwitchThreshold::Fixed(S_N)
    }
}

/// The largest S_n an option may give.
pub const MAX_SN: u8 = 100;
/// The most bipolar levels an option may give.
pub const MAX_LEVELS: u32 = 1_000_000;

/// The device models of a network; `Default` is every model off (MODEL.md's ideal devices).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct DeviceReading {
    /// σ of the log of each device's drawn conductances / bound / step (0: off).
    pub d2d: Magnitude,
    /// σ of the log of each switch's landing value / each step's size (0: off).
    pub c2c: Magnitude,
    /// Share of devices stuck in the LRS (bipolar: at the upper bound).
    pub stuck_lrs: Magnitude,
    /// Share of devices stuck in the HRS (bipolar: at 0).
    pub stuck_hrs: Magnitude,
    /// Bipolar conductance levels (`None`: Δw steps).
    pub levels: Option<u32>,
    /// Unipolar S_n.
    pub sn: SwitchThreshold,
    /// The seed of every draw.
    pub seed: u64,
}

impl DeviceReading {
    /// The options' keys in the text form, in canonical order.
    pub const KEYS: [&'static str; 7] = [
        "d2d",
        "c2c",
        "stuck-lrs",
        "stuck-hrs",
        "levels",
        "sn",
        "device-seed",
    ];

    /// Whether every device model is off (the seed alone changes nothing): then the
    /// network is MODEL.md's.
    pub fn models_off(&self) -> bool {
        DeviceReading { seed: 0, ..*self } == DeviceReading::default()
    }

    /// The options that differ from the default, as (key, value) in canonical order.
    pub fn parts(&self) -> Vec<(&'static str, String)> {
        let off = DeviceReading::default();
        let mut parts = Vec::new();
        let mut push = |key, changed: bool, value: String| {
            if changed {
                parts.push((key, value));
            }
        };
        push("d2d", self.d2d != off.d2d, self.d2d.to_string());
        push("c2c", self.c2c != off.c2c, self.c2c.to_string());
        push(
            "stuck-lrs",
            self.stuck_lrs != off.stuck_lrs,
            self.stuck_lrs.to_string(),
        );
        push(
            "stuck-hrs",
            self.stuck_hrs != off.stuck_hrs,
            self.stuck_hrs.to_string(),
        );
        if let Some(levels) = self.levels {
            push("levels", true, levels.to_string());
        }
        let sn = match self.sn {
            SwitchThreshold::Fixed(n) => n.to_string(),
            SwitchThreshold::Drawn(lo, hi) => format!("{lo}..{hi}"),
        };
        push("sn", self.sn != off.sn, sn);
        push("device-seed", self.seed != off.seed, self.seed.to_string());
        parts
    }

    /// Sets option `key` (one of [`DeviceReading::KEYS`]) from its text; the error says
    /// what the key takes.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let magnitude = |what: &str| {
            value
                .parse::<f64>()
                .ok()
                .and_then(Magnitude::new)
                .ok_or_else(|| format!("`{key}` takes {what}, not `{value}`"))
        };
        let share = |what: &str| {
            magnitude(what).and_then(|m| match m.get() <= 1.0 {
                true => Ok(m),
                false => Err(format!("`{key}` takes {what}, not `{value}`")),
            })
        };
        let threshold = |text: &str| match text.trim().parse::<u8>() {
            Ok(n @ 1..=MAX_SN) => Ok(n),
            _ => Err(format!(
                "`sn` takes N or A..B with 1 ≤ A ≤ B ≤ {MAX_SN}, not `{value}`"
            )),
        };
        match key {
            "d2d" => self.d2d = magnitude("a σ ≥ 0")?,
            "c2c" => self.c2c = magnitude("a σ ≥ 0")?,
            "stuck-lrs" => self.stuck_lrs = share("a share in [0, 1]")?,
            "stuck-hrs" => self.stuck_hrs = share("a share in [0, 1]")?,
            "levels" => match value.parse::<u32>() {
                Ok(n @ 2..=MAX_LEVELS) => self.levels = Some(n),
                _ => {
                    return Err(format!(
                        "`levels` takes a count of levels from 2 to {MAX_LEVELS}, not `{value}`"
                    ))
                }
            },
            "sn" => {
                self.sn = match value.split_once("..") {
                    None => SwitchThreshold::Fixed(threshold(value)?),
                    Some((lo, hi)) => {
                        let (lo, hi) = (threshold(lo)?, threshold(hi)?);
                        if lo > hi {
                            return Err(format!("`sn` range `{value}` runs backwards"));
                        }
                        SwitchThreshold::Drawn(lo, hi)
                    }
                }
            }
            "device-seed" => {
                self.seed = value.parse().map_err(|_| {
                    format!("`device-seed` takes an unsigned integer, not `{value}`")
                })?
            }
            _ => return Err(format!("unknown device key `{key}`")),
        }
        Ok(())
    }

    /// Refuses a reading whose stuck shares add up to more than every device.
    pub fn check(&self) -> Result<(), String> {
        if self.stuck_lrs.get() + self.stuck_hrs.get() > 1.0 {
            return Err(format!(
                "`stuck-lrs` + `stuck-hrs` = {} + {} is more than every device",
                self.stuck_lrs, self.stuck_hrs
            ));
        }
        Ok(())
    }
}

impl fmt::Display for DeviceReading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = (self.parts().into_iter())
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        if parts.is_empty() {
            return f.write_str("off");
        }
        f.write_str(&parts.join(","))
    }
}

impl FromStr for DeviceReading {
    type Err = ReadingTextError;
    /// `off` (or empty) is every model off; else `key=value,…` of [`DeviceReading::KEYS`].
    fn from_str(text: &str) -> Result<DeviceReading, ReadingTextError> {
        let mut reading = DeviceReading::default();
        let text = text.trim();
        if text == "off" {
            return Ok(reading);
        }
        let refuse = |problem| ReadingTextError {
            text: text.to_owned(),
            problem,
        };
        for (key, value) in split_reading_text(text, &DeviceReading::KEYS)? {
            reading.set(key, value).map_err(refuse)?;
        }
        reading.check().map_err(refuse)?;
        Ok(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_round_trip_and_bad_values_name_their_key() {
        for text in [
            "d2d=0.3",
            "c2c=0.05",
            "stuck-lrs=0.1,stuck-hrs=0.2",
            "levels=16",
            "sn=2",
            "sn=2..6",
            "device-seed=18446744073709551615",
            "d2d=0.1,c2c=0.2,stuck-lrs=0.01,stuck-hrs=0.02,levels=64,sn=3..5,device-seed=9",
        ] {
            let d: DeviceReading = text.parse().unwrap();
            assert_eq!(d.to_string(), text);
            assert_eq!(d.to_string().parse::<DeviceReading>().unwrap(), d);
        }
        assert_eq!("off".parse::<DeviceReading>().unwrap().to_string(), "off");
        assert!("device-seed=5"
            .parse::<DeviceReading>()
            .unwrap()
            .models_off());
        assert!(!"sn=2".parse::<DeviceReading>().unwrap().models_off());
        // MODEL.md's S_n given explicitly is the default.
        assert!("sn=4".parse::<DeviceReading>().unwrap().models_off());
        for (text, key) in [
            ("d2d=-0.1", "`d2d`"),
            ("c2c=nan", "`c2c`"),
            ("stuck-lrs=1.5", "`stuck-lrs`"),
            ("stuck-hrs=x", "`stuck-hrs`"),
            ("levels=1", "`levels`"),
            ("levels=16.5", "`levels`"),
            ("sn=0", "`sn`"),
            ("sn=6..2", "`sn`"),
            ("sn=2..101", "`sn`"),
            ("device-seed=-1", "`device-seed`"),
            ("stuck-lrs=0.6,stuck-hrs=0.6", "`stuck-lrs` + `stuck-hrs`"),
            ("drift=1", "d2d, c2c"),
        ] {
            let e = text.parse::<DeviceReading>().unwrap_err();
            assert!(e.problem.contains(key), "{text}: {e}");
        }
        // −0 is 0: equal and hashed alike.
        assert_eq!(
            "d2d=-0".parse::<DeviceReading>().unwrap(),
            DeviceReading::default()
        );
    }
}
