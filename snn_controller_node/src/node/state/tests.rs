//! Unit tests of `state.rs`.

use super::*;

fn genome_json(synapse: &str) -> String {
    format!(
        r#"{{"version":1,"synapse":"{synapse}","hidden":[{{"excitatory":true}}],
        "connections":[{{"from":"i0","to":"h0","weight":0.5}},{{"from":"h0","to":"o0","weight":0.5}}],
        "rates":{{"mu":0,"tau":0,"omega":0,"psi":0}}}}"#
    )
}

fn req(json: &str, synapse: &str) -> SetGenomeRequest {
    SetGenomeRequest {
        genome_json: json.to_owned(),
        synapse_type: synapse.to_owned(),
        low_low: String::new(),
        reading: String::new(),
        for_trial: false,
        trial_id: 0,
    }
}

fn answered(outcome: FrameOutcome) -> (Answer, Vec<&'static str>) {
    match outcome {
        FrameOutcome::Answered(a, clamped) => (a, clamped),
        other => panic!("not answered: {other:?}"),
    }
}

fn frame(step: u64, light0: f64) -> SensorFrame {
    SensorFrame {
        step,
        trial_id: 1,
        light: [light0, 0.0, 0.0],
        ..SensorFrame::default()
    }
}

fn in_trial(trial_id: u32, f: SensorFrame) -> SensorFrame {
    SensorFrame { trial_id, ..f }
}

/// The network doc example of MODEL.md §3–§4: light0 = 1 drives o0 high, o1 has no
/// input → Left: wheels (v_max/2, v_max), v_max = 2.85.
#[test]
fn a_frame_is_answered_with_wheels_twist_and_activity_of_that_step() {
    let mut c = NodeState::default();
    assert!(
        matches!(c.on_frame(&frame(0, 1.0)), FrameOutcome::NoGenome),
        "no genome yet"
    );
    assert!(
        c.set_genome(&req(&genome_json("unipolar"), "unipolar"))
            .accepted
    );
    let (a, clamped) = answered(c.on_frame(&frame(0, 1.0)));
    assert!(clamped.is_empty());
    assert_eq!(
        (a.wheel_cmd.step, a.wheel_cmd.left, a.wheel_cmd.right),
        (0, 1.425, 2.85)
    );
    assert_eq!(a.wheel_cmd.action, "left");
    // v = 0.0205 (1.425 + 2.85)/2, ω = 0.0205 (2.85 − 1.425)/0.052
    assert_eq!(a.cmd_vel.linear.x, 0.0205 * (1.425 + 2.85) / 2.0);
    assert_eq!(a.wheel_cmd.header.stamp, frame(0, 1.0).header.stamp);
    assert_eq!(a.cmd_vel.angular.z, 0.0205 * (2.85 - 1.425) / 0.052);
    assert!(a.network_activity.output_spikes[0] >= 11);
}

/// §4 readings over the wire: a silent network (no light) drives forward under
/// MODEL.md, stands still under `stop`; under `keep` a new trial starts stopped again
/// after a left turn; an unknown value is refused and the old genome stays.
#[test]
fn the_low_low_reading_comes_with_the_genome_and_a_new_trial_restarts_it() {
    let mut c = NodeState::default();
    let with = |low_low: &str| SetGenomeRequest {
        low_low: low_low.to_owned(),
        ..req(&genome_json("unipolar"), "unipolar")
    };
    let wheels = |a: Answer| (a.wheel_cmd.left, a.wheel_cmd.right);
    assert!(c.set_genome(&with("")).accepted);
    assert_eq!(wheels(answered(c.on_frame(&frame(0, 0.0))).0), (2.85, 2.85));
    let resp = c.set_genome(&with("stop"));
    assert!(resp.accepted && resp.message.contains("stop"), "{resp:?}");
    // Every run is a new trial with a new trial id (a repeat of trial 1's last frame
    // would be taken as a late re-send).
    assert_eq!(
        wheels(answered(c.on_frame(&in_trial(2, frame(0, 0.0)))).0),
        (0.0, 0.0)
    );
    assert!(c.set_genome(&with("keep")).accepted);
    let keep = |c: &mut NodeState, trial, step, light0| {
        wheels(answered(c.on_frame(&in_trial(trial, frame(step, light0)))).0)
    };
    assert_eq!(keep(&mut c, 3, 0, 1.0), (1.425, 2.85));
    assert_eq!(keep(&mut c, 3, 1, 0.0), (1.425, 2.85));
    assert_eq!(keep(&mut c, 4, 0, 0.0), (0.0, 0.0));
    let id = c.genome_id().unwrap().to_owned();
    let bad = c.set_genome(&with("halt"));
    assert!(
        !bad.accepted && bad.message.contains("forward, stop, keep"),
        "{bad:?}"
    );
    assert_eq!(c.genome_id(), Some(id.as_str()));
}

#[test]
fn a_repeated_frame_gets_the_cached_answer_without_stepping_again() {
    let mut c = NodeState::default();
    c.set_genome(&req(&genome_json("bipolar"), "bipolar"));
    let first = answered(c.on_frame(&frame(0, 1.0))).0;
    let again = answered(c.on_frame(&frame(0, 1.0))).0;
    assert_eq!(first, again);
    let mut fresh = NodeState::default();
    fresh.set_genome(&req(&genome_json("bipolar"), "bipolar"));
    fresh.on_frame(&frame(0, 1.0));
    // step 1 after a duplicate equals step 1 of a controller that never saw the duplicate
    assert_eq!(
        answered(c.on_frame(&frame(1, 0.5))).0,
        answered(fresh.on_frame(&frame(1, 0.5))).0
    );
}

/// The lock-step flake of graph_readings: a re-send of run r's last frame delivered after
/// run r+1's set_genome stepped the new network once before its step 0. Such a copy is
/// dropped; the next run is then step for step a fresh controller's. A second set_genome
/// with only dropped frames in between forgets the key (a client that reused the id).
#[test]
fn a_late_copy_of_the_last_frame_before_set_genome_does_not_step_the_new_network() {
    let genome = req(&genome_json("bipolar"), "bipolar");
    let mut c = NodeState::default();
    c.set_genome(&genome);
    answered(c.on_frame(&frame(0, 1.0)));
    answered(c.on_frame(&frame(1, 0.7)));
    c.set_genome(&genome);
    assert!(matches!(
        c.on_frame(&frame(1, 0.7)),
        FrameOutcome::LateDuplicate
    ));
    assert!(matches!(
        c.on_frame(&frame(1, 0.7)),
        FrameOutcome::LateDuplicate
    ));
    let mut fresh = NodeState::default();
    fresh.set_genome(&genome);
    for (step, light0) in [(0, 0.9), (1, 0.2), (2, 1.0)] {
        assert_eq!(
            answered(c.on_frame(&in_trial(2, frame(step, light0)))).0,
            answered(fresh.on_frame(&in_trial(2, frame(step, light0)))).0,
            "step {step}"
        );
    }
    // Retired again at the next set_genome, even after a run with drops in it.
    c.set_genome(&genome);
    assert!(matches!(
        c.on_frame(&in_trial(2, frame(2, 1.0))),
        FrameOutcome::LateDuplicate
    ));
    // A client that reuses the key: dropped until its next set_genome, then stepped.
    c.set_genome(&genome);
    answered(c.on_frame(&in_trial(2, frame(2, 1.0))));
    // `reset` retires the same way.
    c.reset().unwrap();
    assert!(matches!(
        c.on_frame(&in_trial(2, frame(2, 1.0))),
        FrameOutcome::LateDuplicate
    ));
}

/// Issue 32's evolution under faults: the frames of the trial that ran before set_genome
/// that come after it are dropped, not only a copy of the last one answered: the sim, frozen
/// with an answer on its way, steps that trial once more when it is continued; and a
/// controller started in place of a killed one sees only the re-sends it cannot answer,
/// before the client's set_genome, and a re-send after it must not step the new network.
#[test]
fn later_frames_of_the_trial_before_set_genome_and_unanswered_ones_are_dropped() {
    let genome = req(&genome_json("bipolar"), "bipolar");
    let mut fresh = NodeState::default();
    fresh.set_genome(&genome);
    let reference: Vec<_> = [(0, 0.9), (1, 0.2)]
        .iter()
        .map(|&(step, light0)| answered(fresh.on_frame(&in_trial(2, frame(step, light0)))).0)
        .collect();
    // a frozen sim: trial 1 stepped once more after the new set_genome
    let mut c = NodeState::default();
    c.set_genome(&genome);
    answered(c.on_frame(&frame(0, 1.0)));
    c.set_genome(&genome);
    assert!(matches!(
        c.on_frame(&frame(1, 0.7)),
        FrameOutcome::LateDuplicate
    ));
    // a restarted controller: trial 1's re-sends before any genome, one more after it
    let mut r = NodeState::default();
    assert!(matches!(r.on_frame(&frame(5, 0.7)), FrameOutcome::NoGenome));
    r.set_genome(&genome);
    assert!(matches!(
        r.on_frame(&frame(5, 0.7)),
        FrameOutcome::LateDuplicate
    ));
    for node in [&mut c, &mut r] {
        for (k, &(step, light0)) in [(0, 0.9), (1, 0.2)].iter().enumerate() {
            assert_eq!(
                answered(node.on_frame(&in_trial(2, frame(step, light0)))).0,
                reference[k],
                "step {step}"
            );
        }
    }
    // a client that reuses a trial id after set_genome: its step 0 is stepped
    c.set_genome(&genome);
    answered(c.on_frame(&in_trial(2, frame(0, 0.9))));
}

#[test]
fn bad_genomes_are_refused_and_the_old_one_stays() {
    let mut c = NodeState::default();
    let ok = c.set_genome(&req(&genome_json("unipolar"), "unipolar"));
    let id = ok.genome_id.clone();
    let cases = [
        req("{not json", "unipolar"),
        req(&genome_json("unipolar"), "bipolar"),
        req(&genome_json("unipolar"), "memristor"),
        req(
            &genome_json("unipolar").replace("0.5}", "1e999}"),
            "unipolar",
        ),
        req(&" ".repeat(10 << 20), "unipolar"),
    ];
    for r in &cases {
        let resp = c.set_genome(r);
        assert!(!resp.accepted && !resp.message.is_empty(), "{resp:?}");
        assert_eq!(c.genome_id(), Some(id.as_str()));
    }
    assert!(c
        .set_genome(&cases[1])
        .message
        .contains("synapse type is unipolar"));
    assert!(c.set_genome(&cases[4]).message.contains("bytes"));
}

#[test]
fn nan_and_out_of_range_inputs_are_clamped_and_reported() {
    let mut c = NodeState::default();
    c.set_genome(&req(&genome_json("constant"), "constant"));
    let mut f = frame(0, f64::NAN);
    f.ir = [2.0, -1.0, 0.5];
    let (_, clamped) = answered(c.on_frame(&f));
    assert_eq!(clamped, ["ls0", "ps0", "ps2"]);
    for k in 0..6 {
        c.on_reading(k, if k == 0 { f64::NAN } else { 0.01 });
    }
    let (_, warnings) = c.on_tick(0).unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(
        warnings[0].to_string(),
        "ls0 reading NaN lux is out of range; using scaled 0"
    );
}

#[test]
fn standard_mode_steps_only_when_every_input_was_read() {
    let mut c = NodeState::default();
    c.set_genome(&req(&genome_json("unipolar"), "unipolar"));
    for k in 0..5 {
        c.on_reading(k, 0.0);
    }
    assert!(c.on_tick(0).is_none());
    c.on_reading(5, 0.07);
    let (a, warnings) = c.on_tick(0).unwrap();
    assert_eq!((a.network_activity.step, warnings.len()), (0, 0));
    assert_eq!(c.on_tick(64).unwrap().0.network_activity.step, 1);
    c.reset().unwrap();
    assert_eq!(c.on_tick(128).unwrap().0.network_activity.step, 0);
}

/// §1 over the wire: a genome with an input→output connection is accepted when its
/// `SetGenome.reading` is `sites=io` (the network has the synapse) and refused, naming the
/// reading, when it is MODEL.md's; the old genome stays.
#[test]
fn input_to_output_genomes_need_the_sites_io_reading() {
    let json = genome_json("unipolar").replace(
        r#"{"from":"h0","to":"o0","weight":0.5}"#,
        r#"{"from":"h0","to":"o0","weight":0.5},{"from":"i1","to":"o1","weight":0.9}"#,
    );
    let mut s = NodeState::default();
    let plain = s.set_genome(&req(&genome_json("unipolar"), "unipolar"));
    assert!(plain.accepted, "{}", plain.message);
    let refused = s.set_genome(&req(&json, "unipolar"));
    assert!(!refused.accepted);
    assert!(refused.message.contains("sites=io"), "{}", refused.message);
    assert_eq!(s.genome_id(), Some(plain.genome_id.as_str()));
    let io = s.set_genome(&SetGenomeRequest {
        reading: "sites=io".to_owned(),
        for_trial: false,
        trial_id: 0,
        ..req(&json, "unipolar")
    });
    assert!(io.accepted, "{}", io.message);
    assert!(
        io.message.contains("3 synapses") && io.message.contains("reading sites=io"),
        "{}",
        io.message
    );
}

/// `req` for trial `trial_id` (`SetGenome.for_trial`).
fn for_trial(genome: &SetGenomeRequest, trial_id: u32) -> SetGenomeRequest {
    SetGenomeRequest {
        for_trial: true,
        trial_id,
        ..genome.clone()
    }
}

/// The answers of a controller that got only `set_genome` for `trial_id` and then the
/// frames of `steps` in that trial.
fn reference(genome: &SetGenomeRequest, trial_id: u32, steps: &[(u64, f64)]) -> Vec<Answer> {
    let mut fresh = NodeState::default();
    assert!(fresh.set_genome(&for_trial(genome, trial_id)).accepted);
    steps
        .iter()
        .map(|&(step, light0)| answered(fresh.on_frame(&in_trial(trial_id, frame(step, light0)))).0)
        .collect()
}

/// Issue 32's soak: attempt 2 loaded the network for trial 9 and its start_trial timed out
/// at a frozen sim; attempt 3 loaded it again for trial 10 and asked for trial 10. The sim,
/// continued, served trial 9's request first and its step-0 frame (and a re-send of it)
/// reached the controller after attempt 3's set_genome. Named trials: that frame is dropped
/// and trial 10 is step for step a fresh controller's. A client that names no trial keeps
/// the old reaction (the frame of a new trial id is stepped).
#[test]
fn a_frame_of_a_trial_given_up_never_steps_the_network_loaded_for_the_next() {
    let genome = req(&genome_json("bipolar"), "bipolar");
    let steps = [(0, 0.9), (1, 0.2), (2, 1.0)];
    let want = reference(&genome, 10, &steps);
    let mut c = NodeState::default();
    assert!(c.set_genome(&for_trial(&genome, 9)).accepted);
    assert!(c.set_genome(&for_trial(&genome, 10)).accepted);
    for _ in 0..2 {
        assert!(matches!(
            c.on_frame(&in_trial(9, frame(0, 1.0))),
            FrameOutcome::NotItsTrial
        ));
    }
    for (k, &(step, light0)) in steps.iter().enumerate() {
        assert_eq!(
            answered(c.on_frame(&in_trial(10, frame(step, light0)))).0,
            want[k],
            "step {step}"
        );
    }
    // a late frame of trial 9 after trial 10 began: dropped too
    assert!(matches!(
        c.on_frame(&in_trial(9, frame(1, 0.4))),
        FrameOutcome::NotItsTrial
    ));
    // no trial named: trial 9's frame steps the network, as before issue 32
    let mut old = NodeState::default();
    assert!(old.set_genome(&genome).accepted);
    assert!(old.set_genome(&genome).accepted);
    answered(old.on_frame(&in_trial(9, frame(0, 1.0))));
}

/// The named trial steps from step 0, each step once and in order; its frames from before
/// (a later step of an attempt given up with the same trial id, as the recorder's attempts
/// have) and a second start of it (a late start_trial served after the trial began) are
/// dropped; the repeat of the last frame gets its cached answer.
#[test]
fn the_named_trial_steps_from_step_0_in_order_and_a_second_start_of_it_is_dropped() {
    let genome = req(&genome_json("bipolar"), "bipolar");
    let want = reference(&genome, 4, &[(0, 0.9), (1, 0.2), (2, 1.0)]);
    let mut c = NodeState::default();
    assert!(c.set_genome(&for_trial(&genome, 4)).accepted);
    assert!(matches!(
        c.on_frame(&in_trial(4, frame(3, 0.5))),
        FrameOutcome::NotItsTrial
    ));
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(0, 0.9)))).0, want[0]);
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(0, 0.9)))).0, want[0]);
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(1, 0.2)))).0, want[1]);
    assert!(matches!(
        c.on_frame(&in_trial(4, frame(0, 0.9))),
        FrameOutcome::NotItsTrial
    ));
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(1, 0.2)))).0, want[1]);
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(2, 1.0)))).0, want[2]);
}

/// A retest under `retests=kept-state` (no set_genome) goes on with the next trial id, from
/// its step 0, once the named trial has stepped; no other id, and the named trial no more
/// once its retest began. The ids wrap as the evolver's do.
#[test]
fn a_retest_goes_on_with_the_next_trial_id_only() {
    let genome = req(&genome_json("bipolar"), "bipolar");
    let mut kept = NodeState::default();
    assert!(kept.set_genome(&genome).accepted);
    let mut want = Vec::new();
    for (trial, step, light0) in [(4, 0, 0.9), (4, 1, 0.2), (5, 0, 1.0), (5, 1, 0.3)] {
        want.push(answered(kept.on_frame(&in_trial(trial, frame(step, light0)))).0);
    }
    let mut c = NodeState::default();
    assert!(c.set_genome(&for_trial(&genome, 4)).accepted);
    assert!(matches!(
        c.on_frame(&in_trial(5, frame(0, 1.0))),
        FrameOutcome::NotItsTrial
    ));
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(0, 0.9)))).0, want[0]);
    assert_eq!(answered(c.on_frame(&in_trial(4, frame(1, 0.2)))).0, want[1]);
    for (trial, step) in [(6, 0), (3, 0), (5, 1)] {
        assert!(
            matches!(
                c.on_frame(&in_trial(trial, frame(step, 1.0))),
                FrameOutcome::NotItsTrial
            ),
            "trial {trial} step {step}"
        );
    }
    assert_eq!(answered(c.on_frame(&in_trial(5, frame(0, 1.0)))).0, want[2]);
    assert!(matches!(
        c.on_frame(&in_trial(4, frame(2, 0.5))),
        FrameOutcome::NotItsTrial
    ));
    assert_eq!(answered(c.on_frame(&in_trial(5, frame(1, 0.3)))).0, want[3]);
    let mut w = NodeState::default();
    assert!(w.set_genome(&for_trial(&genome, u32::MAX)).accepted);
    answered(w.on_frame(&in_trial(u32::MAX, frame(0, 0.9))));
    answered(w.on_frame(&in_trial(0, frame(0, 0.9))));
}

/// `reset` names no trial: after it, frames of any trial are stepped again; a refused
/// set_genome keeps the genome and the trial named before.
#[test]
fn reset_forgets_the_named_trial_and_a_refused_set_genome_keeps_it() {
    let genome = req(&genome_json("bipolar"), "bipolar");
    let mut c = NodeState::default();
    assert!(c.set_genome(&for_trial(&genome, 4)).accepted);
    let refused = for_trial(&req(&genome_json("bipolar"), "unipolar"), 8);
    assert!(!c.set_genome(&refused).accepted);
    assert!(matches!(
        c.on_frame(&in_trial(8, frame(0, 0.9))),
        FrameOutcome::NotItsTrial
    ));
    c.reset().unwrap();
    answered(c.on_frame(&in_trial(8, frame(0, 0.9))));
}
