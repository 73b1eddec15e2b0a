//! The arena node's reactions without DDS: lock-step frames, re-sends, start_trial (accepted,
//! refused, replacing a running trial), realtime ticks, and the status at a trial's end.

use std::time::{Duration, Instant};

use snn_arena::{ArenaReading, Task, Trial, TrialPhases, WheelSpeeds};
use snn_msgs::{StartTrialRequest, TrialStatus, WheelCommand};

use super::{Input, Message, Reaction, SimState, Stamped, FRAME_STATUS_EVERY, STEP_NS};
use crate::node::{Mode, SimSettings, TopicSet};

const RESEND: Duration = Duration::from_millis(200);

fn state(topics: TopicSet) -> SimState {
    SimState::new(SimSettings {
        default_mode: Mode::Lockstep,
        resend: RESEND,
        period: Duration::from_millis(64),
        topics,
    })
}

fn start(task: &str, seed: u64, trial_id: u32) -> Input {
    Input::StartTrial(StartTrialRequest {
        task: task.into(),
        seed,
        trial_id,
        ..StartTrialRequest::default()
    })
}

fn wheels(step: u64, w: WheelSpeeds) -> Input {
    Input::Wheels(WheelCommand {
        step,
        left: w.left,
        right: w.right,
        ..WheelCommand::default()
    })
}

fn frames(r: &Reaction) -> Vec<&snn_msgs::SensorFrame> {
    r.publish
        .iter()
        .filter_map(|s| match &s.message {
            Message::Frame(f) => Some(f),
            _ => None,
        })
        .collect()
}

fn statuses(r: &Reaction) -> Vec<&TrialStatus> {
    r.publish
        .iter()
        .filter_map(|s| match &s.message {
            Message::Status(t) => Some(t),
            _ => None,
        })
        .collect()
}

/// A fixed pattern of wheel speeds that turns now and then, so the robot bumps and turns.
fn pilot(step: u64) -> WheelSpeeds {
    if step % 40 < 30 {
        WheelSpeeds::new(2.8, 2.8)
    } else {
        WheelSpeeds::new(-1.0, 2.0)
    }
}

#[test]
fn start_trial_replies_with_the_start_pose_then_sends_step_0() {
    let mut s = state(TopicSet::All);
    let r = s.react(start("tmaze", 11, 3), Instant::now());
    let reply = r.reply.clone().expect("a reply");
    assert!(reply.accepted, "{}", reply.message);
    let pose = Trial::new(Task::TMaze, 11).observation().pose;
    assert_eq!(
        (reply.start_x, reply.start_y, reply.start_theta),
        (pose.x, pose.y, pose.heading)
    );
    let f = frames(&r);
    assert_eq!(f.len(), 1);
    assert_eq!((f[0].step, f[0].trial_id, f[0].phase), (0, 3, 1));
    let st = statuses(&r);
    assert_eq!(st.len(), 1);
    assert!(!st[0].done && st[0].step == 0 && st[0].task == "tmaze");
    // every topic of the set: six sensors, bumper, odom, clock and the live view too
    let ranges = r
        .publish
        .iter()
        .filter(|m| matches!(m.message, Message::Range(..)))
        .count();
    let lux = r
        .publish
        .iter()
        .filter(|m| matches!(m.message, Message::Illuminance(..)))
        .count();
    assert_eq!((ranges, lux), (3, 3));
    for kind in ["bumper", "odom", "clock", "tf", "tf_static", "markers"] {
        assert!(
            r.publish.iter().any(|m| kind_of(m) == kind),
            "no {kind} at step 0"
        );
    }
    assert!(
        matches!(r.publish.last().unwrap().message, Message::Status(_)),
        "status last"
    );
    assert!(r.publish.iter().all(|m| m.stamp_ns == 0));
    assert_eq!(r.lines.len(), 1);
    assert_eq!(r.lines[0]["trial_start"]["trial_id"], 3);
    assert_eq!(r.lines[0]["trial_start"]["mode"], "lockstep");
}

fn kind_of(m: &Stamped) -> &'static str {
    match m.message {
        Message::Range(..) => "range",
        Message::Illuminance(..) => "illuminance",
        Message::Bumper(_) => "bumper",
        Message::Frame(_) => "frame",
        Message::Odom(_) => "odom",
        Message::Clock(_) => "clock",
        Message::Status(_) => "status",
        Message::Tf(_) => "tf",
        Message::TfStatic(_) => "tf_static",
        Message::Markers(_) => "markers",
        Message::Path(_) => "path",
    }
}

#[test]
fn refused_starts_say_why_and_start_nothing() {
    let mut s = state(TopicSet::Frame);
    let bad = [
        (
            StartTrialRequest {
                task: "maze".into(),
                ..StartTrialRequest::default()
            },
            "maze",
        ),
        (
            StartTrialRequest {
                task: "tmaze".into(),
                mode: "fast".into(),
                ..StartTrialRequest::default()
            },
            "fast",
        ),
        (
            StartTrialRequest {
                task: "phototaxis".into(),
                phases: "phase1".into(),
                ..StartTrialRequest::default()
            },
            "whole phases",
        ),
        (
            StartTrialRequest {
                task: "tmaze".into(),
                reading: "no-such-option=1".into(),
                ..StartTrialRequest::default()
            },
            "no-such-option",
        ),
    ];
    for (req, says) in bad {
        let r = s.react(Input::StartTrial(req), Instant::now());
        let reply = r.reply.unwrap();
        assert!(!reply.accepted);
        assert!(reply.message.contains(says), "{}", reply.message);
        assert!(r.publish.is_empty() && r.lines.is_empty());
    }
    // nothing runs: a wheel_cmd steps nothing
    assert!(s
        .react(wheels(0, pilot(0)), Instant::now())
        .publish
        .is_empty());
}

#[test]
fn lockstep_frames_follow_the_in_process_trial_bit_for_bit() {
    let mut s = state(TopicSet::Frame);
    let now = Instant::now();
    let mut trial = Trial::with_phases(Task::TMaze, 5, ArenaReading::spec(), TrialPhases::Whole);
    s.react(start("tmaze", 5, 9), now);
    let mut phase = 1;
    for step in 0..300 {
        // a command for another step is ignored
        let stray = s.react(wheels(step + 1, pilot(step)), now);
        assert!(
            stray.publish.is_empty(),
            "step {step}: a stray wheel_cmd stepped the trial"
        );
        let r = s.react(wheels(step, pilot(step)), now);
        trial.step(pilot(step));
        if trial.is_done() {
            assert!(frames(&r).is_empty());
            break;
        }
        let f = frames(&r);
        assert_eq!(f.len(), 1, "one frame per step");
        let obs = trial.observation();
        assert_eq!((f[0].step, f[0].phase), (obs.step, obs.phase));
        assert_eq!(f[0].light, obs.sensors.light);
        assert_eq!(f[0].ir, obs.sensors.ir);
        assert_eq!(
            (f[0].bump_left, f[0].bump_right),
            (obs.sensors.bump_left, obs.sensors.bump_right)
        );
        assert!(r.publish.iter().all(|m| m.stamp_ns == obs.step * STEP_NS));
        // the frame set: a status only at a phase switch and every FRAME_STATUS_EVERY steps
        let st = statuses(&r);
        let wanted = obs.step.is_multiple_of(FRAME_STATUS_EVERY) || obs.phase != phase;
        assert_eq!(st.len(), usize::from(wanted), "step {}", obs.step);
        phase = obs.phase;
    }
}

#[test]
fn an_overdue_frame_is_sent_again_and_nothing_steps() {
    let mut s = state(TopicSet::All);
    let t0 = Instant::now();
    s.react(start("phototaxis", 2, 1), t0);
    assert!(s
        .react(Input::ResendCheck, t0 + RESEND / 2)
        .publish
        .is_empty());
    let r = s.react(Input::ResendCheck, t0 + RESEND);
    assert_eq!(r.publish.len(), 1, "the frame alone");
    assert_eq!(frames(&r)[0].step, 0);
    // the re-send restarts the wait
    assert!(s
        .react(Input::ResendCheck, t0 + RESEND + RESEND / 2)
        .publish
        .is_empty());
    assert_eq!(
        frames(&s.react(Input::ResendCheck, t0 + RESEND * 2)).len(),
        1
    );
    // the answer still steps step 0
    let r = s.react(wheels(0, pilot(0)), t0 + RESEND * 2);
    assert_eq!(frames(&r)[0].step, 1);
    assert_eq!(s.summary(0)["summary"]["resends"], 2);
}

#[test]
fn a_new_start_trial_replaces_the_running_one_from_its_step_0() {
    let mut s = state(TopicSet::Frame);
    let now = Instant::now();
    s.react(start("tmaze", 5, 1), now);
    for step in 0..10 {
        s.react(wheels(step, pilot(step)), now);
    }
    let r = s.react(start("phototaxis", 8, 2), now);
    assert!(r.reply.as_ref().unwrap().accepted);
    let f = frames(&r);
    assert_eq!((f[0].step, f[0].trial_id), (0, 2));
    assert_eq!(statuses(&r)[0].task, "phototaxis");
    // the old trial's answer to its step 10 steps nothing; the new trial's step 0 does
    assert!(s.react(wheels(10, pilot(10)), now).publish.is_empty());
    let r = s.react(wheels(0, pilot(0)), now);
    let mut fresh = Trial::new(Task::Phototaxis, 8);
    fresh.step(pilot(0));
    assert_eq!(frames(&r)[0].light, fresh.observation().sensors.light);
}

#[test]
fn the_last_step_sends_a_done_status_and_no_frame() {
    let mut s = state(TopicSet::Frame);
    let now = Instant::now();
    s.react(start("phototaxis", 4, 7), now);
    let mut trial = Trial::new(Task::Phototaxis, 4);
    let mut step = 0;
    let last = loop {
        let r = s.react(wheels(step, pilot(step)), now);
        trial.step(pilot(step));
        step += 1;
        if trial.is_done() {
            break r;
        }
        assert!(statuses(&r).iter().all(|t| !t.done));
    };
    assert!(frames(&last).is_empty(), "no frame after the end");
    let st = statuses(&last);
    assert_eq!(st.len(), 1);
    let status = trial.status();
    assert!(st[0].done);
    assert_eq!((st[0].step, st[0].fitness), (status.step, status.fitness));
    assert_eq!(last.lines.len(), 1);
    let end = &last.lines[0]["trial_end"];
    assert_eq!(end["trial_id"], 7);
    assert_eq!(end["steps"], status.step);
    assert_eq!(end["fitness"].as_f64(), Some(status.fitness));
    // the trial is over: nothing steps, nothing is re-sent
    assert!(s.react(wheels(step, pilot(step)), now).publish.is_empty());
    assert!(s
        .react(Input::ResendCheck, now + RESEND * 3)
        .publish
        .is_empty());
    assert_eq!(s.summary(0)["summary"]["steps"], status.step);
}

#[test]
fn realtime_ticks_step_with_the_latest_command_and_count_the_missed() {
    let mut s = state(TopicSet::Frame);
    let t0 = Instant::now();
    let req = StartTrialRequest {
        task: "phototaxis".into(),
        seed: 3,
        trial_id: 1,
        mode: "realtime".into(),
        ..StartTrialRequest::default()
    };
    s.react(Input::StartTrial(req), t0);
    // a wheel_cmd steps nothing in realtime: the tick does, with the latest command
    let w = WheelSpeeds::new(2.0, 1.0);
    assert!(s.react(wheels(0, w), t0).publish.is_empty());
    let r = s.react(Input::Period, t0 + Duration::from_millis(64));
    let mut trial = Trial::new(Task::Phototaxis, 3);
    trial.step(w);
    assert_eq!(frames(&r)[0].light, trial.observation().sensors.light);
    // no answer to step 1 before the next tick: a missed step, with the same command
    let r = s.react(Input::Period, t0 + Duration::from_millis(128));
    trial.step(w);
    assert_eq!(frames(&r)[0].light, trial.observation().sensors.light);
    let summary = s.summary(0);
    assert_eq!(summary["summary"]["realtime"]["steps"], 2);
    assert_eq!(summary["summary"]["realtime"]["missed_steps"], 1);
    assert_eq!(summary["summary"]["realtime"]["step_period_us"]["n"], 1);
}

/// A lock-step trial started with a cutoff ends, cut short, after the first step that does
/// not end it whose fitness bound is worse than the threshold, as an in-process `Trial`
/// stepped with the same wheels: no frame after it, the last status `done` with the bound in
/// its frame id, and a `trial_end` line that says so. A bad cutoff is refused.
#[test]
fn a_trial_with_a_cutoff_ends_where_its_bound_passes_it() {
    for (task, threshold) in [("phototaxis", 9_990.0), ("tmaze", 300.0)] {
        let mut s = state(TopicSet::Frame);
        let request = StartTrialRequest {
            task: task.into(),
            seed: 5,
            trial_id: 2,
            cutoff: threshold.to_string(),
            ..StartTrialRequest::default()
        };
        assert!(
            s.react(Input::StartTrial(request), Instant::now())
                .reply
                .unwrap()
                .accepted
        );
        let mut twin = Trial::new(task.parse().unwrap(), 5);
        let mut step = 0;
        let last = loop {
            let r = s.react(wheels(step, pilot(step)), Instant::now());
            twin.step(pilot(step));
            step += 1;
            let cut = !twin.is_done() && twin.bound_is_worse(threshold);
            if cut || twin.is_done() {
                assert!(cut, "{task}: the cutoff stopped it before its end");
                assert!(frames(&r).is_empty(), "no frame after the cut");
                assert_eq!(
                    r.lines[0]["trial_end"]["cut_at_bound"],
                    twin.fitness_bound()
                );
                break statuses(&r)[0].clone();
            }
            assert_eq!(frames(&r)[0].step, step, "{task}");
        };
        assert!(last.done && last.step == step && last.fitness == twin.fitness());
        let bound = last
            .header
            .frame_id
            .strip_prefix(snn_msgs::TRIAL_CUT_FRAME)
            .unwrap();
        assert_eq!(
            bound.parse::<f64>().unwrap().to_bits(),
            twin.fitness_bound().to_bits()
        );
        assert!(s
            .react(wheels(step, pilot(step)), Instant::now())
            .publish
            .is_empty());
    }
    let mut s = state(TopicSet::Frame);
    let bad = StartTrialRequest {
        task: "tmaze".into(),
        cutoff: "soon".into(),
        ..StartTrialRequest::default()
    };
    let reply = s
        .react(Input::StartTrial(bad), Instant::now())
        .reply
        .unwrap();
    assert!(
        !reply.accepted && reply.message.contains("cutoff"),
        "{}",
        reply.message
    );
}
