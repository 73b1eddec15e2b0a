//! The report's text on generation 0: why phototaxis solves so much sooner here than in the
//! paper, and how the random generation-0 solvers drive.

use crate::gen0::{Gen0Sample, LowLowReading, OutputMix, OutputPair};
use snn_network::genome::SynapseType;

use super::percent::percent;

/// Why phototaxis solves so much sooner here than in the paper: `at_zero` of `n` repeats
/// already held a solver in generation 0; `gen0` is how those random solvers drive.
pub(super) fn phototaxis_difference(
    at_zero: usize,
    n: usize,
    population: usize,
    gen0: &[(SynapseType, Gen0Sample)],
) -> String {
    let mut all = Gen0Sample::default();
    for (_, g) in gen0 {
        all.merge(g);
    }
    let per_type: Vec<String> = gen0
        .iter()
        .map(|(s, g)| format!("{s} {}/{}", g.solvers, g.networks))
        .collect();
    let mut out = format!(
        "- **Phototaxis is solved at generation 0 in {at_zero} of {n} repeats**, so \"generations to solve\"
  is mostly 0, with little variance to test. The paper's own Table 1 does not say its first
  populations held few solvers: 30 integer generations to solve with mean 0.26 and SD 1.28 fit
  only 28 of 30 unipolar first populations holding one (13 to 21 under the text's 0.76),
  and 14.7 (32.5) and 77.6 (130) allow at most 24 bipolar and 21 constant ones
  (docs/model-notes/readings.md, \"The instrument\"): it is constant phototaxis, where at most
  21 of the paper's 30 first populations held one, that this study cannot match.
"
    );
    if all.networks == 0 {
        return out;
    }
    let low_low = all.solver_mix.share(OutputPair::LowLow);
    let forward = low_low + all.solver_mix.share(OutputPair::HighHigh);
    out.push_str(&format!(
        "  Re-created with the GA's own genomes and trial seeds, generation 0 of {} repeats holds {} solvers
  among {} random networks ({}): the first population nearly always holds one. Those solvers
  drive forward in {} of their robot steps, **with both outputs low, (low, low), in {}** ({} for
  the random networks that do not solve; section \"Generation 0\" below).
",
        all.repeats,
        all.solvers,
        all.networks,
        per_type.join(", "),
        percent(forward),
        percent(low_low),
        percent(all.other_mix.share(OutputPair::LowLow)),
    ));
    if all.solvers == 0 {
        return out;
    }
    let stop = all.still_solved(LowLowReading::Stop);
    let keep = all.still_solved(LowLowReading::KeepPrevious);
    // The chance that a first population of `population` random networks holds a solver,
    // when a share `solving / networks` of random networks solves.
    let chance = |solving: usize| {
        let p = solving as f64 / all.networks as f64;
        1.0 - (1.0 - p).powi(population as i32)
    };
    let (under_stop, under_keep) = (
        all.solved_under(LowLowReading::Stop),
        all.solved_under(LowLowReading::KeepPrevious),
    );
    out.push_str(&format!(
        "  Re-run with the same trial seeds but (low, low) read as \"stop\", **{stop} of the {} solvers
  still reach the goal**, and {under_stop} of the {} random networks in all; read as \"keep the
  previous action\", {keep} of the solvers and {under_keep} of all. A first population of
  {population} would then hold a solver with a chance of about {} (\"stop\") or {} (\"keep\"),
  against {} with §4's reading.
",
        all.solvers,
        all.networks,
        percent(chance(under_stop)),
        percent(chance(under_keep)),
        percent(chance(all.solvers)),
    ));
    let decisive = chance(under_stop) < 0.5 && chance(under_keep) < 0.5;
    if decisive {
        out.push_str(
            "  So the decision most likely responsible is **§4's (low, low) → forward**, the case the paper
  leaves unmapped: it makes straight ahead at v_max what a network whose outputs rarely spike
  does, and with §5's bump-and-reverse a robot that mostly drives straight ahead reaches the goal
  from the lower-left start zone.
",
        );
    } else if under_stop.max(under_keep) < all.solvers {
        out.push_str(
            "  So **§4's (low, low) → forward**, the case the paper leaves unmapped, accounts for part of
  it (it makes straight ahead at v_max what a quiet network does), but even without it most first
  populations would hold a solver: phototaxis is within reach of random networks here. The
  decisions that remain as causes are §5's bump-and-reverse (a robot that drives into a wall
  backs off 10 cm and drives on) and §6's generous goal (x + y > 1.6 within 8000 steps).
",
        );
    } else {
        out.push_str(
            "  The random solvers do not depend on §4's (low, low) → forward; the decisions that remain
  as causes are §5's bump-and-reverse and §6's generous goal (x + y > 1.6 within 8000 steps).
",
        );
    }
    out
}

/// The section on generation 0's random networks.
pub(super) fn gen0_section(gen0: &[(SynapseType, Gen0Sample)]) -> String {
    let mut md = String::from(
        "## Generation 0: what drives the random phototaxis solvers

",
    );
    md.push_str("Generation 0 of the first phototaxis repeats of each type, re-created from the run's seed (the GA's own random genomes and trial seeds; the re-run agrees with each run's record of whether generation 0 solved). Robot steps of each output pair (§4: high = at least 11 of the 21 processing steps spiked), for the networks that reach the goal and for the others; and how many solvers still reach the goal when re-run with the same trial seeds but another reading of (low, low) (\"keep the previous action\" starts stopped).\n\n");
    md.push_str("| type | repeats | random networks | solvers |");
    for p in OutputPair::ALL {
        md.push_str(&format!(" solvers: {} |", p.label()));
    }
    md.push_str(" others: (low, low) |");
    for r in LowLowReading::ALL {
        md.push_str(&format!(
            " with {}: solvers still solving, all solving |",
            r.label()
        ));
    }
    md.push_str("\n|---|---|---|---|");
    for _ in 0..OutputPair::ALL.len() + 1 + LowLowReading::ALL.len() {
        md.push_str("---|");
    }
    md.push('\n');
    for (s, g) in gen0 {
        md.push_str(&format!(
            "| {s} | {} | {} | {} |",
            g.repeats, g.networks, g.solvers
        ));
        for p in OutputPair::ALL {
            let cell = if g.solver_mix.total() == 0 {
                "—".to_string()
            } else {
                percent(g.solver_mix.share(p))
            };
            md.push_str(&format!(" {cell} |"));
        }
        md.push_str(&format!(
            " {} |",
            percent(g.other_mix.share(OutputPair::LowLow))
        ));
        for r in LowLowReading::ALL {
            md.push_str(&format!(
                " {}/{}, {}/{} |",
                g.still_solved(r),
                g.solvers,
                g.solved_under(r),
                g.networks
            ));
        }
        md.push('\n');
    }
    md.push('\n');
    md
}

/// summary.json's `phototaxis_gen0`.
pub(super) fn gen0_json(gen0: &[(SynapseType, Gen0Sample)]) -> serde_json::Value {
    let mix = |m: &OutputMix| {
        OutputPair::ALL
            .iter()
            .map(|&p| (p.key().to_string(), serde_json::Value::from(m.of(p))))
            .collect::<serde_json::Map<_, _>>()
    };
    gen0.iter()
        .map(|(s, g)| {
            (
                s.as_str().to_string(),
                serde_json::json!({
                    "repeats": g.repeats, "networks": g.networks, "solvers": g.solvers,
                    "solver_steps": mix(&g.solver_mix), "other_steps": mix(&g.other_mix),
                    "solvers_still_solving": LowLowReading::ALL.iter()
                        .map(|&r| (r.key().to_string(), serde_json::Value::from(g.still_solved(r))))
                        .collect::<serde_json::Map<_, _>>(),
                    "solving_under": LowLowReading::ALL.iter()
                        .map(|&r| (r.key().to_string(), serde_json::Value::from(g.solved_under(r))))
                        .collect::<serde_json::Map<_, _>>(),
                }),
            )
        })
        .collect::<serde_json::Map<_, _>>()
        .into()
}
