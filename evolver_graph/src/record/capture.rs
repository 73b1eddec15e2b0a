//! What a graph recording received in one run, and the checks that make it a bag's run: a
//! [`Capture`] holds each topic's messages in arrival order; [`Capture::assemble`] drops
//! lock-step re-sends, checks that every topic holds one message per step stamped with its
//! step (and the live view's sparse topics one at each step their schedule names), and
//! orders the run step by step as [`RunMessages`] (the parent module's docs say why).

use std::collections::BTreeMap;

use evolver::runner::ROBOT_STEP_NS;
use evolver_record::bag_recorder::{sim_topics, CONTROLLER_TOPICS, LIVE_VIEW_TOPICS};
use snn_arena::live_view::live_view_due;
use snn_msgs::topics;
use snn_msgs::AnyMessage;

/// A run's messages by topic, in arrival order.
#[derive(Default)]
pub(super) struct Capture {
    by_topic: BTreeMap<&'static str, Vec<AnyMessage>>,
}

/// The step a message answers or observes, for spotting lock-step re-sends.
fn step_of(m: &AnyMessage) -> Option<u64> {
    match m {
        AnyMessage::SensorFrame(f) => Some(f.step),
        AnyMessage::WheelCommand(w) => Some(w.step),
        AnyMessage::NetworkActivity(a) => Some(a.step),
        _ => None,
    }
}

/// Indices of messages that repeat the step of the message before them.
pub(super) fn repeats(msgs: &[AnyMessage]) -> Vec<usize> {
    (1..msgs.len())
        .filter(|&i| step_of(&msgs[i]).is_some() && step_of(&msgs[i]) == step_of(&msgs[i - 1]))
        .collect()
}

pub(super) fn without(msgs: &[AnyMessage], drop: &[usize]) -> Vec<AnyMessage> {
    msgs.iter()
        .enumerate()
        .filter(|(i, _)| !drop.contains(i))
        .map(|(_, m)| m.clone())
        .collect()
}

/// One run's messages, complete and in step order: `sim[k]` the observation of step k
/// (k = 0..=steps), `controller[k]` the answer to it (k < steps).
pub(super) struct RunMessages {
    pub(super) sim: Vec<Vec<(&'static str, AnyMessage)>>,
    pub(super) controller: Vec<Vec<(&'static str, AnyMessage)>>,
}

impl Capture {
    pub(super) fn push(&mut self, topic: &'static str, m: AnyMessage) {
        self.by_topic.entry(topic).or_default().push(m);
    }

    /// Topics of a lock-step trial that sent nothing at all this run (a node started with
    /// `--topics frame` has their publishers but never publishes on them).
    pub(super) fn silent_topics(&self) -> Vec<&'static str> {
        sim_topics(false)
            .iter()
            .chain(CONTROLLER_TOPICS.iter())
            .copied()
            .filter(|name| self.topic(name).is_empty())
            .collect()
    }

    pub(super) fn topic(&self, name: &str) -> &[AnyMessage] {
        self.by_topic.get(name).map(Vec::as_slice).unwrap_or(&[])
    }

    /// Whether every topic has at least as many messages as a complete run of `steps`
    /// steps needs (cheap: [`Capture::assemble`] is only worth trying then).
    pub(super) fn may_be_complete(&self, steps: u64) -> bool {
        let n = steps as usize;
        sim_topics(false)
            .iter()
            .all(|name| self.topic(name).len() >= n)
            && sim_topics(true)
                .iter()
                .all(|name| self.topic(name).len() > n)
            && CONTROLLER_TOPICS
                .iter()
                .all(|name| self.topic(name).len() >= n)
    }

    /// The run's messages when every topic is complete for a run of `steps` steps with
    /// trial id `trial_id`; `Err` says what is missing or wrong.
    pub(super) fn assemble(&self, steps: u64, trial_id: u32) -> Result<RunMessages, String> {
        let mut clean: BTreeMap<&'static str, Vec<AnyMessage>> = BTreeMap::new();
        for (&name, msgs) in &self.by_topic {
            clean.insert(name, without(msgs, &repeats(msgs)));
        }
        // cmd_vel goes out with each wheel_cmd, repeats included: drop the same ones.
        let wheel = self.topic(topics::WHEEL_CMD.name());
        let cmd_vel = self.topic(topics::CMD_VEL.name());
        if cmd_vel.len() != wheel.len() {
            return Err(format!(
                "{} cmd_vel for {} wheel_cmd",
                cmd_vel.len(),
                wheel.len()
            ));
        }
        clean.insert(topics::CMD_VEL.name(), without(cmd_vel, &repeats(wheel)));
        let n = steps as usize;
        let mut want: BTreeMap<&'static str, usize> = BTreeMap::new();
        for name in sim_topics(false) {
            want.insert(name, n);
        }
        for name in sim_topics(true) {
            want.insert(name, n + 1);
        }
        for name in CONTROLLER_TOPICS {
            want.insert(name, n);
        }
        for (name, count) in &want {
            let got = clean.get(name).map_or(0, Vec::len);
            if got != *count {
                return Err(format!("{name}: {got} messages, {count} expected"));
            }
        }
        let live = live_view_at(&clean, n)?;
        for (name, msgs) in &clean {
            if LIVE_VIEW_TOPICS.contains(name) {
                continue;
            }
            if !want.contains_key(name) {
                return Err(format!("unexpected topic {name}"));
            }
            for (k, m) in msgs.iter().enumerate() {
                let stamp_ok = m.stamp_ns().is_none_or(|t| t == k as u64 * ROBOT_STEP_NS);
                let step_ok = step_of(m).is_none_or(|s| s == k as u64);
                let id_ok = match m {
                    AnyMessage::SensorFrame(f) => f.trial_id == trial_id,
                    AnyMessage::TrialStatus(s) => s.trial_id == trial_id,
                    _ => true,
                };
                if !(stamp_ok && step_ok && id_ok) {
                    return Err(format!(
                        "{name} message {k} is not of step {k} of trial {trial_id}"
                    ));
                }
            }
        }
        let at = |name: &'static str, k: usize| (name, clean[name][k].clone());
        let sim = (0..=n)
            .map(|k| {
                let due = LIVE_VIEW_TOPICS
                    .iter()
                    .filter_map(|name| Some((*name, live[name].get(&k)?.clone())));
                sim_topics(k == n)
                    .iter()
                    .map(|name| at(name, k))
                    .chain(due)
                    .collect()
            })
            .collect();
        let controller = (0..n)
            .map(|k| CONTROLLER_TOPICS.iter().map(|name| at(name, k)).collect())
            .collect();
        Ok(RunMessages { sim, controller })
    }
}

/// The live view's sparse topics of a run of `n` steps by step: `tf_static` at step 0,
/// `arena_markers` and `path` where `live_view_due` says, by the run's (complete) statuses;
/// `Err` when a topic's messages are not stamped at exactly those steps.
fn live_view_at(
    clean: &BTreeMap<&'static str, Vec<AnyMessage>>,
    n: usize,
) -> Result<BTreeMap<&'static str, BTreeMap<usize, AnyMessage>>, String> {
    let phases: Vec<(u8, bool)> = clean[topics::TRIAL_STATUS.name()]
        .iter()
        .map(|m| match m {
            AnyMessage::TrialStatus(s) => (s.phase, s.done),
            _ => (0, false),
        })
        .collect();
    let due: Vec<usize> = (0..=n)
        .filter(|&k| live_view_due(k as u64, k > 0 && phases[k].0 != phases[k - 1].0, k == n))
        .collect();
    let mut out = BTreeMap::new();
    for name in LIVE_VIEW_TOPICS {
        let steps = if name == topics::TF_STATIC.name() {
            vec![0]
        } else {
            due.clone()
        };
        let msgs = clean.get(name).map_or(&[][..], Vec::as_slice);
        let stamps: Vec<Option<u64>> = msgs.iter().map(AnyMessage::stamp_ns).collect();
        let wanted: Vec<Option<u64>> = steps
            .iter()
            .map(|&k| Some(k as u64 * ROBOT_STEP_NS))
            .collect();
        if stamps != wanted {
            return Err(format!(
                "{name}: {} messages, {} expected at their steps",
                msgs.len(),
                steps.len()
            ));
        }
        out.insert(name, steps.into_iter().zip(msgs.iter().cloned()).collect());
    }
    Ok(out)
}
