//! Readings: the choices MODEL.md had to make where the paper is silent, as one typed value
//! (docs/model-notes/readings.md has each option's definition and the paper's sentence).
//!
//! A [`Reading`] combines the arena's options ([`ArenaReading`], §5–§7), the (low, low)
//! mapping ([`LowLow`], §4) and the evaluation-level options of this crate
//! ([`EvaluationReading`]: §7 retests and the T-maze fitness, §7/§9 "solved", §9 "gens to
//! solve", §9 roulette). The default,
//! `spec`, is MODEL.md: under it every result is bit for bit what it was before readings
//! existed.
//!
//! Text form (what `--reading` takes, and what outputs record): `spec`, or a comma-separated
//! list of `key=value` changes from `spec`, each key at most once, e.g.
//! `lowlow=stop,light=unoccluded`. [`Reading`]'s `Display` gives the canonical form: the
//! changed keys in the order of [`Reading::keys`], or `spec`. An unknown key or value is
//! refused with the list of valid ones. The network's device models
//! (`snn_network::reading::device`: `d2d=…`, `stuck-hrs=…`, `levels=…`, `sn=…`,
//! `device-seed=…`; numbers, not choices, so outside [`Reading::keys`]) are part of the
//! text too, after the keys, in their own canonical order.
//!
//! ```
//! use evolver::reading::Reading;
//! let r: Reading = "light=unoccluded,lowlow=stop".parse().unwrap();
//! assert_eq!(r.to_string(), "lowlow=stop,light=unoccluded");
//! assert!(Reading::spec().is_spec());
//! assert_eq!("spec".parse::<Reading>().unwrap(), Reading::spec());
//! let err = "lowlow=halt".parse::<Reading>().unwrap_err().to_string();
//! assert!(err.contains("forward, stop, keep, left, right"), "{err}");
//! ```

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};
use snn_arena::reading::{split_reading_text, ArenaReading, Choice};
use snn_arena::{reading_choice, Task};
use snn_network::action::LowLow;
use snn_network::reading::{
    CoincidenceRule, ControllerReading, DeviceReading, InputRule, NetworkReading, SiteRule,
};

use crate::EvolverError;

reading_choice! {
    /// §7: the network state at the start of a T-maze retest.
    RetestState {
        /// MODEL.md: a fresh trial with the network reset.
        Fresh = "fresh",
        /// A fresh trial (new start), the network's state kept from the previous run.
        KeptState = "kept-state",
        /// Each phase retested on its own: R1 by 5 phase-1 runs, then a phase-2 run, and
        /// R2 (if it reached it) by 5 more phase-2 runs, the network's state carried from
        /// run 0 throughout.
        PerPhase = "per-phase",
    }
}

reading_choice! {
    /// §7: how a T-maze controller's runs become its fitness.
    TMazeFitness {
        /// MODEL.md: the mean of the runs (per phase under `retests=per-phase`).
        Mean = "mean",
        /// The first run alone (the first run of each phase under `retests=per-phase`);
        /// the retests only decide "solved".
        Run0 = "run0",
        /// The mean, but R1 counts only if every run that seeks it reaches it: else 8000.
        Gate = "gate",
        /// The worst (largest) run fitness (per phase under `retests=per-phase`).
        Worst = "worst",
    }
}

reading_choice! {
    /// §7/§9: what "solved" means for a T-maze controller.
    SolvedRule {
        /// MODEL.md: all 6 runs (the first and its 5 retests) reach R2.
        AllRuns = "all-runs",
        /// The evaluated (first) run reaches R2; retests only score.
        FirstRun = "first-run",
    }
}

reading_choice! {
    /// §9: where a T-maze run's "gens to solve" is counted from.
    GensToSolve {
        /// MODEL.md: from generation 0.
        FromGen0 = "from-gen0",
        /// From the first generation whose population holds a controller that reached R1.
        FromFirstR1 = "from-first-r1",
    }
}

reading_choice! {
    /// §9: the T-maze's "fitness-proportionate selection" of a fitness where lower is
    /// better: each controller's roulette weight (phototaxis: the fitness, under every
    /// value).
    Roulette {
        /// MODEL.md: 8001 − f (1 for the worst, 8000).
        Base8001 = "8001-f",
        /// 1 / f.
        Inverse = "inverse",
        /// Linear rank: the worst 1, …, the best N (ties: the older is the worse, as
        /// deletion breaks them).
        Rank = "rank",
    }
}

/// This crate's part of a reading: how runs become an evaluation, how the GA selects, and
/// a study's figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct EvaluationReading {
    /// §7 retests' network state (and phases).
    pub retests: RetestState,
    /// §7 T-maze runs combined into a fitness.
    pub tmaze_fitness: TMazeFitness,
    /// §7/§9 "solved" in the T-maze.
    pub solved: SolvedRule,
    /// §9 T-maze "gens to solve".
    pub gens_to_solve: GensToSolve,
    /// §9 T-maze roulette weights.
    pub roulette: Roulette,
}

/// Which (task) cells of a screen an option can change at generation 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gen0Effect {
    /// Both tasks' trials.
    BothTasks,
    /// The T-maze's trials only.
    TMazeOnly,
    /// No generation-0 fitness (it changes what a study counts, not what a trial scores).
    None,
}

impl Gen0Effect {
    /// The tasks whose generation-0 fitness the option can change.
    pub fn tasks(self) -> &'static [Task] {
        match self {
            Gen0Effect::BothTasks => &[Task::Phototaxis, Task::TMaze],
            Gen0Effect::TMazeOnly => &[Task::TMaze],
            Gen0Effect::None => &[],
        }
    }
}

/// One option of a reading: its key, the section it reads, its values and how to get and
/// set it in a [`Reading`].
#[derive(Clone, Copy)]
pub struct Key {
    /// The key in the text form.
    pub name: &'static str,
    /// MODEL.md's section.
    pub section: &'static str,
    /// What it can change at generation 0.
    pub effect: Gen0Effect,
    values: fn() -> Vec<&'static str>,
    get: fn(&Reading) -> &'static str,
    set: fn(&mut Reading, &str) -> bool,
}

impl fmt::Debug for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name)
    }
}

impl Key {
    /// The option's values, MODEL.md's first.
    pub fn values(&self) -> Vec<&'static str> {
        (self.values)()
    }

    /// MODEL.md's value.
    pub fn spec_value(&self) -> &'static str {
        (self.get)(&Reading::spec())
    }

    /// The value in `reading`.
    pub fn value_in(&self, reading: &Reading) -> &'static str {
        (self.get)(reading)
    }

    /// `reading` with this option set to `value`; `None` if it is not one of the values.
    pub fn with(&self, reading: &Reading, value: &str) -> Option<Reading> {
        let mut r = *reading;
        (self.set)(&mut r, value).then_some(r)
    }
}

/// Builds the key table from (key, section, effect, type, field of `r`).
macro_rules! keys {
    ($($key:literal, $section:literal, $effect:expr, $ty:ty, |$r:ident| $field:expr;)+) => {
        const KEYS: &[Key] = &[$(Key {
            name: $key,
            section: $section,
            effect: $effect,
            values: || <$ty>::ALL.iter().map(|v| v.name()).collect(),
            get: |$r| $field.name(),
            set: |$r, text| match <$ty>::ALL.iter().find(|v| v.name() == text) {
                Some(v) => {
                    $field = *v;
                    true
                }
                None => false,
            },
        }),+];
    };
}

keys! {
    "lowlow", "§4", Gen0Effect::BothTasks, LowLow, |r| r.low_low;
    "input", "§3.1", Gen0Effect::BothTasks, InputRule, |r| r.network.input;
    "coincidence", "§3.5", Gen0Effect::BothTasks, CoincidenceRule, |r| r.network.coincidence;
    "light", "§5", Gen0Effect::BothTasks, snn_arena::reading::Occlusion, |r| r.arena.light;
    "noise", "§5", Gen0Effect::BothTasks, snn_arena::reading::NoiseModel, |r| r.arena.noise;
    "ir", "§5", Gen0Effect::BothTasks, snn_arena::reading::IrRange, |r| r.arena.ir_range;
    "bump", "§5", Gen0Effect::BothTasks, snn_arena::reading::BumpRule, |r| r.arena.bump;
    "bulb", "§7", Gen0Effect::TMazeOnly, snn_arena::reading::TMazeBulb, |r| r.arena.bulb;
    "crossbar", "§7", Gen0Effect::TMazeOnly, snn_arena::reading::CrossBar, |r| r.arena.crossbar;
    "r1-in-phase2", "§7", Gen0Effect::TMazeOnly, snn_arena::reading::R1InPhase2, |r| r.arena.r1_in_phase2;
    "retests", "§7", Gen0Effect::TMazeOnly, RetestState, |r| r.evaluation.retests;
    "solved", "§7, §9", Gen0Effect::None, SolvedRule, |r| r.evaluation.solved;
    "gens-to-solve", "§9", Gen0Effect::None, GensToSolve, |r| r.evaluation.gens_to_solve;
    "light-map", "§5", Gen0Effect::BothTasks, snn_arena::reading::LightMap, |r| r.arena.light_map;
    "reverse", "§5", Gen0Effect::BothTasks, snn_arena::reading::ReverseSpeed, |r| r.arena.reverse;
    "zones", "§7", Gen0Effect::TMazeOnly, snn_arena::reading::RewardZones, |r| r.arena.zones;
    "roulette", "§9", Gen0Effect::None, Roulette, |r| r.evaluation.roulette;
    "tmaze-fitness", "§7", Gen0Effect::TMazeOnly, TMazeFitness, |r| r.evaluation.tmaze_fitness;
    "sites", "§1", Gen0Effect::BothTasks, SiteRule, |r| r.network.sites;
}

/// A reading of the paper: every open choice, MODEL.md's by default.
///
/// Serialised as its text form (`"spec"`, `"lowlow=stop"`, …).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Reading {
    /// §5–§7, in the arena.
    pub arena: ArenaReading,
    /// §4 (low, low).
    pub low_low: LowLow,
    /// §1, §3.1, §3.5, in the network (`sites` also in the genomes the GA makes).
    pub network: NetworkReading,
    /// §7, §9, in the evaluation and the study.
    pub evaluation: EvaluationReading,
}

impl Reading {
    /// MODEL.md's reading, `spec`.
    pub fn spec() -> Reading {
        Reading::default()
    }

    /// Whether this is `spec`.
    pub fn is_spec(&self) -> bool {
        *self == Reading::spec()
    }

    /// The controller's part: what travels with the genome to the network and its wheel
    /// mapping.
    pub fn controller(&self) -> ControllerReading {
        ControllerReading {
            low_low: self.low_low,
            network: self.network,
        }
    }

    /// Every option, in the canonical order.
    pub fn keys() -> &'static [Key] {
        KEYS
    }

    /// The options whose value differs from `spec`'s.
    pub fn changed_keys(&self) -> Vec<&'static Key> {
        KEYS.iter()
            .filter(|k| k.value_in(self) != k.spec_value())
            .collect()
    }

    /// Every reading one change away from `spec`, in key then value order.
    pub fn one_change_alternatives() -> Vec<Reading> {
        let mut out = Vec::new();
        for key in KEYS {
            for value in key.values().into_iter().skip(1) {
                let mut r = Reading::spec();
                (key.set)(&mut r, value);
                out.push(r);
            }
        }
        out
    }

    /// The tasks whose generation-0 fitness this reading can change (`spec`: both, as
    /// the baseline; a reading of only study-level options: none).
    pub fn gen0_tasks(&self) -> Vec<Task> {
        if self.is_spec() || !self.network.device.models_off() {
            return Gen0Effect::BothTasks.tasks().to_vec();
        }
        [Task::Phototaxis, Task::TMaze]
            .into_iter()
            .filter(|t| {
                self.changed_keys()
                    .iter()
                    .any(|k| k.effect.tasks().contains(t))
            })
            .collect()
    }

    /// Refuses `other` unless it is this reading (a resume, a node, a bag made under
    /// another reading): `what` names where `other` comes from.
    pub fn check_same(&self, other: &Reading, what: &str) -> Result<(), EvolverError> {
        if self == other {
            return Ok(());
        }
        Err(EvolverError::ReadingMismatch {
            wanted: self.to_string(),
            found: other.to_string(),
            what: what.to_owned(),
        })
    }
}

impl fmt::Display for Reading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = (self.changed_keys().iter())
            .map(|k| format!("{}={}", k.name, k.value_in(self)))
            .chain((self.network.device.parts().into_iter()).map(|(k, v)| format!("{k}={v}")))
            .collect();
        if parts.is_empty() {
            return f.write_str("spec");
        }
        f.write_str(&parts.join(","))
    }
}

fn reading_error(text: &str, problem: String) -> EvolverError {
    EvolverError::Reading {
        text: text.to_owned(),
        problem,
    }
}

impl FromStr for Reading {
    type Err = EvolverError;
    fn from_str(text: &str) -> Result<Reading, EvolverError> {
        if text.trim().is_empty() {
            return Err(reading_error(
                text,
                "empty: write `spec`, or key=value[,key=value…]".to_owned(),
            ));
        }
        let names: Vec<&str> = (KEYS.iter().map(|k| k.name))
            .chain(DeviceReading::KEYS)
            .collect();
        let parts =
            split_reading_text(text, &names).map_err(|e| reading_error(&e.text, e.problem))?;
        let mut reading = Reading::spec();
        for (name, value) in parts {
            if DeviceReading::KEYS.contains(&name) {
                (reading.network.device.set(name, value))
                    .map_err(|problem| reading_error(text.trim(), problem))?;
                continue;
            }
            let Some(key) = KEYS.iter().find(|k| k.name == name) else {
                unreachable!("split_reading_text passes only the keys it was given");
            };
            if !(key.set)(&mut reading, value) {
                return Err(reading_error(
                    text.trim(),
                    format!(
                        "unknown value `{value}` for `{name}`: expected one of {}",
                        key.values().join(", ")
                    ),
                ));
            }
        }
        (reading.network.device.check()).map_err(|problem| reading_error(text.trim(), problem))?;
        Ok(reading)
    }
}

impl Serialize for Reading {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Reading {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Reading, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_one_change_alternative_round_trips_through_its_text() {
        let all = Reading::one_change_alternatives();
        assert_eq!(
            all.len(),
            4 + 2 + 1 + 1 + 1 + 1 + 2 + 1 + 1 + 1 + 2 + 1 + 1 + 2 + 1 + 1 + 2 + 3 + 1
        );
        for r in all {
            assert!(!r.is_spec());
            assert_eq!(r.changed_keys().len(), 1);
            assert_eq!(r.to_string().parse::<Reading>().unwrap(), r);
        }
    }

    #[test]
    fn bad_readings_are_refused_with_the_valid_ones() {
        let e = "colour=red".parse::<Reading>().unwrap_err().to_string();
        assert!(
            e.contains("lowlow, input, coincidence, light, noise, ir, bump"),
            "{e}"
        );
        let e = "bump=jump".parse::<Reading>().unwrap_err().to_string();
        assert!(e.contains("reverse, reverse-at-once, refuse"), "{e}");
        let e = "bump=refuse,bump=reverse".parse::<Reading>().unwrap_err();
        assert!(e.to_string().contains("twice"));
        assert!("stop".parse::<Reading>().is_err());
        assert!("".parse::<Reading>().is_err());
    }

    #[test]
    fn gen0_cells_follow_the_changed_options() {
        let tm: Reading = "bulb=top-centre,retests=kept-state".parse().unwrap();
        assert_eq!(tm.gen0_tasks(), vec![Task::TMaze]);
        let phases: Reading = "retests=per-phase,tmaze-fitness=gate".parse().unwrap();
        assert_eq!(phases.gen0_tasks(), vec![Task::TMaze]);
        assert_eq!(phases.to_string(), "retests=per-phase,tmaze-fitness=gate");
        let none: Reading = "solved=first-run,roulette=rank".parse().unwrap();
        assert!(none.gen0_tasks().is_empty());
        let zones: Reading = "zones=small".parse().unwrap();
        assert_eq!(zones.gen0_tasks(), vec![Task::TMaze]);
        let photo: Reading = "light-map=inverted,reverse=vmax".parse().unwrap();
        assert_eq!(photo.gen0_tasks(), vec![Task::Phototaxis, Task::TMaze]);
        let both: Reading = "lowlow=keep,crossbar=narrow".parse().unwrap();
        assert_eq!(both.gen0_tasks(), vec![Task::Phototaxis, Task::TMaze]);
        assert_eq!(Reading::spec().gen0_tasks().len(), 2);
    }

    /// The arena's keys are the nodes' (`StartTrial.reading`) in the same order, so the
    /// arena part of a reading travels as its text and reads back the same.
    #[test]
    fn the_arena_part_travels_as_the_arenas_own_text() {
        let ours: Vec<&str> = KEYS
            .iter()
            .map(|k| k.name)
            .filter(|n| ArenaReading::KEYS.contains(n))
            .collect();
        assert_eq!(ours, ArenaReading::KEYS);
        for r in Reading::one_change_alternatives() {
            let wire = r.arena.to_string();
            assert_eq!(wire.parse::<ArenaReading>().unwrap(), r.arena, "{r}");
            if r.arena != ArenaReading::spec() {
                assert_eq!(wire, r.to_string());
            }
        }
    }

    /// The device models travel in the reading's text, after the keys, and in the
    /// controller's part of it (the network reading the node gets with the genome).
    #[test]
    fn device_models_are_part_of_the_text() {
        let text = "lowlow=stop,d2d=0.1,stuck-hrs=0.05,device-seed=2";
        let r: Reading = text.parse().unwrap();
        assert_eq!(r.to_string(), text);
        assert_eq!(r.network.device.seed, 2);
        let wire = r.controller().network.to_string();
        assert_eq!(wire, "d2d=0.1,stuck-hrs=0.05,device-seed=2");
        assert_eq!(wire.parse::<NetworkReading>().unwrap(), r.network);
        let only: Reading = "levels=16".parse().unwrap();
        assert!(!only.is_spec());
        assert_eq!(only.to_string(), "levels=16");
        assert_eq!(only.gen0_tasks(), vec![Task::Phototaxis, Task::TMaze]);
        let e = "levels=x".parse::<Reading>().unwrap_err().to_string();
        assert!(e.contains("`levels`"), "{e}");
        let e = "stuck-lrs=1,stuck-hrs=0.5"
            .parse::<Reading>()
            .unwrap_err()
            .to_string();
        assert!(e.contains("`stuck-lrs` + `stuck-hrs`"), "{e}");
    }

    #[test]
    fn serde_uses_the_text_form() {
        let r: Reading = "ir=4cm".parse().unwrap();
        assert_eq!(serde_json::to_string(&r).unwrap(), "\"ir=4cm\"");
        let back: Reading = serde_json::from_str("\"ir=4cm\"").unwrap();
        assert_eq!(back, r);
        assert!(serde_json::from_str::<Reading>("\"ir=5cm\"").is_err());
        let e = Reading::spec().check_same(&r, "the manifest").unwrap_err();
        assert!(e.to_string().contains("ir=4cm"));
    }
}
