//! The study bench: the work the paper-size study does, measured on the genomes it evolved
//! (`results/runs`: each cell's final bests and generation-0 individuals, see `subjects.rs`),
//! each figure beside the reference kernel's, run in the same invocation.
//!
//! ```text
//! cargo bench -p evolver --bench study
//! SNN_BENCH_KERNEL=wide cargo bench -p evolver --bench study
//! ```
//!
//! Two parts (`SNN_BENCH_PART=trials|network|all`, default all):
//! - **trials**: whole evaluations as the GA makes them (every run, the arena, the
//!   network), robot steps per CPU second of this thread, per cell;
//! - **network**: the network alone on the inputs those trials fed it, recorded in the
//!   set-up, with the weight changes and output spikes per robot step the trials saw.
//!
//! The reference is always today's kernel (`kernel.rs`, [`kernel::Kernel::Today`]); the
//! candidate is `SNN_BENCH_KERNEL` (`today`, the default, which measures the spread of two
//! identical runs; `wide`; `small`; `lanes`, the lane kernel and evaluator; `device`, the
//! device kernel with every model off). They run
//! alternately, their order swapped every round, and every candidate evaluation and replayed
//! step is checked equal to the reference's. Sizes: `SNN_BENCH_BESTS` final bests per cell
//! (repeats 00, 01, …; default 3), `SNN_BENCH_GEN0` generation-0 individuals of repeat 00
//! (default 3), `SNN_BENCH_ROUNDS` (default 4), `SNN_BENCH_PASSES` replays per round of the
//! network part (default 3). The load average is printed before and after: on a shared host
//! only the ratios are comparable between invocations.

mod clock;
mod kernel;
mod lane_replay;
mod network;
mod subjects;
mod trials;

use kernel::Kernel;
use subjects::Choice;

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    match std::env::var(name) {
        Ok(v) => v
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v}: not a number")),
        Err(_) => default,
    }
}

fn ratio(tally: &clock::Tally) -> String {
    let (pooled, lo, hi) = tally.ratio();
    format!("{pooled:.3} ({lo:.3}–{hi:.3})")
}

fn main() {
    let candidate = Kernel::parse(&std::env::var("SNN_BENCH_KERNEL").unwrap_or_default());
    let part = std::env::var("SNN_BENCH_PART").unwrap_or_else(|_| "all".into());
    let choice = Choice {
        bests: env("SNN_BENCH_BESTS", 3),
        gen0: env("SNN_BENCH_GEN0", 3),
    };
    let rounds = env("SNN_BENCH_ROUNDS", 4);
    let passes = env("SNN_BENCH_PASSES", 3);
    let cells = subjects::cells(choice);
    println!(
        "study bench: reference today, candidate {}; {} bests + {} generation-0 genomes a cell, {rounds} rounds; load {}",
        candidate.name(),
        choice.bests,
        choice.gen0,
        clock::load()
    );
    if part == "all" || part == "trials" {
        println!("\nTrials (whole evaluations), robot steps per CPU second:\n");
        println!(
            "| cell | genomes | robot steps a pass | today | {} | {0} / today (rounds) |",
            candidate.name()
        );
        println!("|---|---|---|---|---|---|");
        for f in trials::measure(&cells, candidate, rounds) {
            let t = &f.tally;
            println!(
                "| {} | {} | {} | {:.0} k | {:.0} k | {} |",
                f.cell,
                f.genomes,
                t.units,
                t.reference_rate() / 1e3,
                t.candidate_rate() / 1e3,
                ratio(t)
            );
        }
        println!("\nload {}", clock::load());
    }
    if part == "all" || part == "network" {
        println!("\nNetwork alone on the trials' recorded inputs, robot steps per CPU second ({passes} passes a round):\n");
        println!(
            "| group | genomes | robot steps a pass | weight changes / robot step | output spikes / robot step (of 42) | today | {} | {0} / today (rounds) |",
            candidate.name()
        );
        println!("|---|---|---|---|---|---|---|---|");
        for f in network::measure(&cells, candidate, rounds, passes) {
            let t = &f.tally;
            println!(
                "| {} | {} | {} | {:.1} | {:.1} | {:.0} k | {:.0} k | {} |",
                f.group,
                f.genomes,
                t.units,
                f.changes_per_step,
                f.spikes_per_step,
                t.reference_rate() / 1e3,
                t.candidate_rate() / 1e3,
                ratio(t)
            );
        }
        println!("\nload {}", clock::load());
    }
}
