//! The network part of the study bench in lanes: the recorded evaluations replayed four at
//! a time by the lane kernel (`snn_network::network::lanes`), one recording per
//! lane, run by run (a fresh run resets its lane), a lane refilled with the next recording
//! as its own ends, as the lane evaluator refills lanes. Recordings of one bucket share a
//! lane set.

use std::hint::black_box;

use evolver::evaluation::NetworkStart;
use snn_network::network::lanes::{bucket, LaneNetworks, LANES};

use crate::network::Recorded;

/// A lane's place in its recording: run, robot step.
struct Place<'a> {
    rec: &'a Recorded,
    run: usize,
    step: usize,
}

/// Replays every recording in lanes; `check` compares every answer with the recorded one.
/// Returns a sum of the answers (so the loop cannot be optimised away).
pub fn replay(recs: &[Recorded], check: bool) -> u64 {
    let mut sum = 0;
    let mut buckets: Vec<usize> = recs.iter().map(capacity).collect();
    buckets.sort_unstable();
    buckets.dedup();
    for b in buckets {
        let group: Vec<&Recorded> = recs.iter().filter(|r| capacity(r) == b).collect();
        sum += replay_group(&group, b, check);
    }
    sum
}

fn capacity(r: &Recorded) -> usize {
    bucket(r.subject.genome.hidden.len()).expect("the study's genomes fit a bucket")
}

fn replay_group(group: &[&Recorded], capacity: usize, check: bool) -> u64 {
    let first = &group[0].subject;
    let reading = first.plan.reading.controller().network;
    let mut nets = LaneNetworks::<LANES>::new(first.genome.synapse, capacity, reading);
    let mut queue = group.iter();
    let mut lanes: [Option<Place>; LANES] = std::array::from_fn(|_| None);
    let mut take = |nets: &mut LaneNetworks<LANES>, l: usize| {
        let next = queue.next().map(|rec| {
            nets.load(l, &rec.subject.genome)
                .expect("a genome of the group");
            Place {
                rec,
                run: 0,
                step: 0,
            }
        });
        if next.is_none() {
            nets.clear(l);
        }
        next
    };
    for (l, lane) in lanes.iter_mut().enumerate() {
        *lane = take(&mut nets, l);
    }
    let mut sum = 0u64;
    let mut inputs = [[0.0; 6]; LANES];
    while lanes.iter().any(Option::is_some) {
        for (input, lane) in inputs.iter_mut().zip(&lanes) {
            *input = lane
                .as_ref()
                .map_or([0.0; 6], |p| p.rec.runs[p.run].inputs[p.step]);
        }
        let answers = nets.robot_step(black_box(&inputs));
        for (l, lane) in lanes.iter_mut().enumerate() {
            let Some(p) = lane.as_mut() else { continue };
            let run = &p.rec.runs[p.run];
            if check {
                assert_eq!(
                    answers[l], run.answers[p.step],
                    "{}: run {} robot step {} replayed differently in lane {l}",
                    p.rec.subject.label, p.run, p.step
                );
            }
            sum += u64::from(answers[l].output_spikes[0]) + u64::from(answers[l].weight_changes);
            p.step += 1;
            while p.step == p.rec.runs[p.run].inputs.len() {
                p.step = 0;
                p.run += 1;
                if p.run == p.rec.runs.len() {
                    break;
                }
                if p.rec.runs[p.run].start == NetworkStart::Fresh {
                    nets.reset(l);
                }
            }
            if p.run == p.rec.runs.len() {
                *lane = take(&mut nets, l);
            }
        }
    }
    sum
}
