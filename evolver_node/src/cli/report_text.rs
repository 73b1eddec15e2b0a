//! The text of REPORT.md and summary.json.

use arena_sim_node::Task;
use evolver::recorder::StepRecord;
use evolver_report::gen0::{Gen0Sample, LowLowReading, OutputMix, OutputPair};
use evolver_report::routes::{Phase2Route, RouteCounts};
use evolver_report::tables::{num, pval, test};
use evolver_report::{claim_verdicts, counts, render_table, tables_json, values, Metric, Sample};
use snn_controller_node::genome::SynapseType;

use super::{Inputs, Replayed};

/// The command that makes (or resumes) this replication.
pub fn command(inputs: &Inputs) -> String {
    let c = &inputs.config;
    let synapses: Vec<&str> = c.synapses.iter().map(|s| s.as_str()).collect();
    let reading = if c.reading.is_spec() {
        String::new()
    } else {
        format!(" --reading {}", c.reading)
    };
    format!(
        "evolver_node replicate --tasks {} --synapses {} --repeats {} --population {} --phototaxis-generations {} --tmaze-generations {} --node-rule {} --seed {}{reading} --out DIR",
        c.tasks.join(","),
        synapses.join(","),
        c.repeats,
        c.population,
        c.phototaxis_generations,
        c.tmaze_generations,
        c.node_rule.as_str(),
        c.seed
    )
}

fn headline(inputs: &Inputs, tasks: &[Task], synapses: &[SynapseType]) -> String {
    let runs = &inputs.runs;
    let mut out = String::new();
    let paper = |t: Task| {
        if t == Task::Phototaxis {
            "0.26 vs 14.7 vs 77.6"
        } else {
            "12.47 vs 47.93 vs 27.73"
        }
    };
    for &task in tasks {
        let mut parts = Vec::new();
        for &s in synapses {
            let (n, never) = counts(runs, task, s);
            let sample = Sample::of(&values(runs, task, s, Metric::GensToSolve));
            let mean = if sample.n == 0 {
                "—".into()
            } else {
                num(sample.mean)
            };
            parts.push(format!("{s} {mean} (solved in {}/{n})", n - never));
        }
        out.push_str(&format!(
            "- **{task}**: generations to solve {} — paper {}.",
            parts.join(", "),
            paper(task)
        ));
        let mut tests = Vec::new();
        let mut faster_than_all = true;
        for other in [SynapseType::Bipolar, SynapseType::Constant] {
            if !synapses.contains(&other) || !synapses.contains(&SynapseType::Unipolar) {
                continue;
            }
            match test(
                runs,
                task,
                Metric::GensToSolve,
                SynapseType::Unipolar,
                other,
            ) {
                Some(t) => {
                    let faster = t.t < 0.0 && t.significant(0.05);
                    faster_than_all &= faster;
                    tests.push(format!(
                        "unipolar vs {other}: t({:.0}) = {:.2}, p = {}",
                        t.df,
                        t.t,
                        pval(t.p_value)
                    ));
                }
                None => {
                    faster_than_all = false;
                    tests.push(format!("unipolar vs {other}: no t-test possible (too few solved repeats, or no variance)"));
                }
            }
        }
        let answer = if faster_than_all { "**Yes**" } else { "**No**" };
        out.push_str(&format!(
            " Does unipolar solve in significantly fewer generations than both others? {answer} ({}).\n",
            tests.join("; ")
        ));
    }
    out
}

fn percent(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

/// Why phototaxis solves so much sooner here than in the paper: `at_zero` of `n` repeats
/// already held a solver in generation 0; `gen0` is how those random solvers drive.
fn phototaxis_difference(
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
        "- **Phototaxis is solved at generation 0 in {at_zero} of {n} repeats** (the paper: a mean of 0.26 /
  14.7 / 77.6 generations), so \"generations to solve\" is mostly 0, with little variance to test.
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
fn gen0_section(gen0: &[(SynapseType, Gen0Sample)]) -> String {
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
fn gen0_json(gen0: &[(SynapseType, Gen0Sample)]) -> serde_json::Value {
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

/// Per synapse type, the phase-2 routes of the final best T-maze controllers.
pub type Routes = [(SynapseType, RouteCounts)];

/// What the report re-ran to explain its results.
pub struct Analyses<'a> {
    /// The best T-maze controller of each type (Figures 9 and 10).
    pub replayed: &'a [Replayed],
    /// Their run 0 steps.
    pub run0: &'a [Vec<StepRecord>],
    /// Phase-2 routes of every T-maze repeat's final best controller.
    pub routes: &'a Routes,
    /// The re-created generation 0 of the first phototaxis repeats.
    pub gen0: &'a [(SynapseType, Gen0Sample)],
}

/// `part` of `whole` as a percentage ("—" of nothing).
fn share(part: usize, whole: usize) -> String {
    if whole == 0 {
        "—".into()
    } else {
        percent(part as f64 / whole as f64)
    }
}

/// Why the T-maze is solved so much later here than in the paper (when some repeats never
/// solve), from how the final best controllers reach R2 in phase 2.
fn tmaze_difference(solved: usize, n: usize, routes: &Routes) -> String {
    let how_often = if solved == 0 {
        "**The T-maze is never solved**".to_string()
    } else {
        format!(
            "**The T-maze is solved in only {solved} of {n} repeats** within the generations run"
        )
    };
    let mut all = RouteCounts::default();
    for (_, c) in routes {
        all.merge(c);
    }
    let direct = all.of(Phase2Route::Direct);
    let via = all.of(Phase2Route::ViaR1);
    let per_type: Vec<String> = routes
        .iter()
        .map(|(s, c)| {
            format!(
                "{s} {} ({} straight)",
                share(c.reached_r2(), c.reached_r1()),
                c.of(Phase2Route::Direct)
            )
        })
        .collect();
    let mut out = format!(
        "- {how_often} (the paper: a mean of 12.47 / 47.93 / 27.73 generations). Re-run with their own
  trial seeds, the final best controllers of the {n} repeats made {} runs: {} reached R1, and {} of
  those went on to reach R2 in phase 2 — **{via} by going back into R1 first** and then along the
  cross-bar, {direct} straight to R2 (section \"How phase 2 was solved\" below). Phase-2 runs
  reaching R2: {}.
",
        all.runs(),
        all.reached_r1(),
        all.reached_r2(),
        per_type.join(", ")
    );
    if via > direct {
        out.push_str(
            "  So the controllers that reach R2 mostly do it without adapting: their phase-2 path is
  their phase-1 path, continued after a bump against R1's end wall. The decision most likely
  responsible is **§7 letting phase 2 run on when the robot re-enters R1**. The paper does not say
  what happens then; in the dynamic T-maze it cites, a trip ends at the arm end the agent chooses,
  and under that reading only a changed behaviour could reach R2. Here a fixed, reactive route
  scores, so online plasticity brings no advantage, and the networks whose weights the GA tunes
  directly (constant) find and polish that route most often. §7's retest rule then makes
  \"solved\" strict: all 6 runs, each from a fresh start with a reset network, must reach R2, so a
  controller that reaches R2 in a share q of its runs is solved with a chance of about q⁶.
",
        );
    } else {
        out.push_str(
            "  The decision most likely responsible is **§7's retest rule**: \"solved\" = all 6 runs
  (the first and 5 retests, each from a fresh random start with a reset network) reach R2. The
  paper only says a controller reaching R1 is retested 5 times \"to ensure that the pathfinding
  is stable\"; if its \"success\" counted a controller whose first run reached R2, or averaged the
  retests, it would be reached far sooner.
",
        );
    }
    out
}

/// The section on how the final best T-maze controllers reach R2.
fn routes_section(routes: &Routes) -> String {
    let mut md = String::from(
        "## How phase 2 was solved (the final best T-maze controllers, re-run)

",
    );
    md.push_str("Every repeat's final best T-maze controller, re-run in process with its own trial seeds (each re-run reproduced the GA's fitness exactly). Each of its runs (1, or 6 with the retests) is counted by what it did after phase 1: whether it reached R2, and whether it first went back into R1 (§7 lets phase 2 go on there).

");
    md.push_str("| type | controllers | runs |");
    for r in Phase2Route::ALL {
        md.push_str(&format!(" {} |", r.label()));
    }
    md.push_str(
        " R2 per phase-2 run |
|---|---|---|",
    );
    for _ in Phase2Route::ALL {
        md.push_str("---|");
    }
    md.push_str(
        "---|
",
    );
    for (s, c) in routes {
        md.push_str(&format!("| {s} | {} | {} |", c.controllers, c.runs()));
        for r in Phase2Route::ALL {
            md.push_str(&format!(" {} |", c.of(r)));
        }
        md.push_str(&format!(
            " {} |
",
            share(c.reached_r2(), c.reached_r1())
        ));
    }
    md.push('\n');
    md
}

/// summary.json's `tmaze_routes`.
fn routes_json(routes: &Routes) -> serde_json::Value {
    routes
        .iter()
        .map(|(s, c)| {
            let mut m = serde_json::Map::new();
            m.insert("controllers".into(), c.controllers.into());
            m.insert("runs".into(), c.runs().into());
            for r in Phase2Route::ALL {
                m.insert(r.key().into(), c.of(r).into());
            }
            (s.as_str().to_string(), serde_json::Value::Object(m))
        })
        .collect::<serde_json::Map<_, _>>()
        .into()
}

/// REPORT.md.
pub fn report_markdown(
    inputs: &Inputs,
    tasks: &[Task],
    synapses: &[SynapseType],
    analyses: &Analyses<'_>,
) -> String {
    let &Analyses {
        replayed,
        run0,
        routes,
        gen0,
    } = analyses;
    let runs = &inputs.runs;
    let c = &inputs.config;
    let mut md = String::from(
        "# Replication report: \"Evolving Unipolar Memristor Spiking Neural Networks\"\n\n",
    );
    md.push_str(
        "Written by `evolver_node report DIR` from the runs of `evolver_node replicate`.\n\n",
    );
    md.push_str(&format!("- Command: `{}`\n", command(inputs)));
    if !c.reading.is_spec() {
        md.push_str(&format!(
            "- Reading: `{}` (docs/model-notes/readings.md; every re-run below is under it too).\n",
            c.reading
        ));
    }
    let paper_size = c.repeats == 30
        && c.population == 100
        && c.phototaxis_generations == 1000
        && c.tmaze_generations == 500;
    md.push_str(&format!(
        "- Size: {} of {} planned runs complete{}; repeats {}, population {}, generations {} (phototaxis) / {} (T-maze), node rule {}, seed {}.{}\n",
        runs.len(),
        inputs.planned,
        if runs.len() < inputs.planned { " (**partial**: tables and figures use the complete runs only; n per row below)" } else { "" },
        c.repeats,
        c.population,
        c.phototaxis_generations,
        c.tmaze_generations,
        c.node_rule.as_str(),
        c.seed,
        if paper_size { " This is the paper's size (§9)." } else { " **Smaller than the paper's study** (30 repeats, population 100, 1000 / 500 generations)." }
    ));
    let rate = |steps: u64, secs: f64| {
        if secs > 0.0 {
            format!("{:.0}", steps as f64 / secs)
        } else {
            "—".into()
        }
    };
    if inputs.wall_seconds <= 0.0 {
        md.push_str(&format!(
            "- Wall time: not logged (no `replicate` session has logged a finished run). Robot steps of the complete runs: {}; {} steps/s per run-thread.\n\n",
            inputs.robot_steps,
            rate(inputs.robot_steps, inputs.run_seconds)
        ));
    } else {
        md.push_str(&format!(
        "- Wall time (all finished `replicate` sessions): {:.0} s ({:.1} min). Robot steps of the complete runs: {}; {} steps/s over the replication's wall time, {} steps/s per run-thread.\n\n",
        inputs.wall_seconds,
        inputs.wall_seconds / 60.0,
        inputs.robot_steps,
        rate(inputs.robot_steps, inputs.wall_seconds),
        rate(inputs.robot_steps, inputs.run_seconds)
    ));
    }
    md.push_str("## Headline\n\n");
    md.push_str(&headline(inputs, tasks, synapses));
    md.push('\n');
    md.push_str("Where this replication differs from the paper, the MODEL.md decision most likely responsible:\n\n");
    let solved_share = |task: Task| {
        let (n, never) = synapses
            .iter()
            .map(|&s| counts(runs, task, s))
            .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        let gens: Vec<f64> = synapses
            .iter()
            .flat_map(|&s| values(runs, task, s, Metric::GensToSolve))
            .collect();
        let at_zero = gens.iter().filter(|&&g| g == 0.0).count();
        (n, n - never, Sample::of(&gens).mean, at_zero)
    };
    let (n, solved, mean, at_zero) = solved_share(Task::Phototaxis);
    if tasks.contains(&Task::Phototaxis) && n > 0 && 2 * at_zero >= n {
        md.push_str(&phototaxis_difference(at_zero, n, c.population, gen0));
    } else if tasks.contains(&Task::Phototaxis) {
        md.push_str(&format!(
            "- Phototaxis: {solved}/{n} repeats solved, mean {} generations over those.\n",
            num(mean)
        ));
    }
    let (n, solved, _, _) = solved_share(Task::TMaze);
    if tasks.contains(&Task::TMaze) && solved < n {
        md.push_str(&tmaze_difference(solved, n, routes));
    }
    md.push('\n');
    let verdicts = claim_verdicts(runs, synapses);
    let titles = [
        "Table 1: phototaxis controllers",
        "Table 2: phototaxis mutation rates",
        "Table 3: T-maze controllers",
        "Table 4: T-maze mutation rates",
    ];
    for table in 1..=4u8 {
        let task = if table <= 2 {
            Task::Phototaxis
        } else {
            Task::TMaze
        };
        if !tasks.contains(&task) {
            continue;
        }
        md.push_str(&format!("## {}\n\n", titles[table as usize - 1]));
        md.push_str(&render_table(table, runs, synapses));
        md.push_str(if table % 2 == 1 {
            "\nMean (sd) over repeats of the final population's figures. Markers: the value is significantly (two-tailed Student t-test, p < 0.05) better than ° unipolar, † bipolar, \\* constant (fitness by the task's direction, generations fewer; for nodes and connectivity, which the paper leaves unmarked, \"higher\"). Gens. to solve: over the repeats that solved; [never] counts those that did not.\n\n"
        } else {
            "\nMean (sd) over repeats of the final population's mean rates; markers: significantly higher (p < 0.05) than ° unipolar, † bipolar, \\* constant. μ only acts in constant networks (NA for memristive ones, as in the paper).\n\n"
        });
        let mine: Vec<_> = verdicts.iter().filter(|v| v.claim.table == table).collect();
        let held = mine.iter().filter(|v| v.holds == Some(true)).count();
        md.push_str(&format!(
            "**The paper's claims on this table: {held} of {} hold here.**\n\n",
            mine.len()
        ));
        for v in mine {
            md.push_str(&format!("- {}\n", v.text));
        }
        md.push('\n');
    }
    if !gen0.is_empty() {
        md.push_str(&gen0_section(gen0));
    }
    if !routes.is_empty() {
        md.push_str(&routes_section(routes));
    }
    md.push_str("## Figures\n\n");
    for &task in tasks {
        let (a, b) = if task == Task::Phototaxis {
            (5, 6)
        } else {
            (7, 8)
        };
        md.push_str(&format!("![Figure {a}](figures/fig{a}_{task}.png)\n\n![Figure {b}](figures/fig{b}_{task}.png)\n\n"));
    }
    if !replayed.is_empty() {
        md.push_str("### Figures 9 and 10: the best T-maze controllers, re-run in process\n\n");
        md.push_str("The final best controller of the best repeat of each type, re-run with its own trial seeds (the re-run reproduced the GA's fitness exactly). Figure 9 shows run 0: phase 1 (to R1) and, after the switch, phase 2 (to R2). Figure 10 shows the first 900 robot steps of the same run (the vertical line marks the switch to phase 2).\n\n");
        md.push_str("| type | repeat | fitness | runs reaching R1 | runs reaching R2 | run 0 steps (phase 1 + 2) | mean weight, first 900 steps | weight changes, first 900 steps |\n|---|---|---|---|---|---|---|---|\n");
        for (r, steps) in replayed.iter().zip(run0) {
            let shown = &steps[..steps.len().min(900)];
            let w =
                shown.iter().map(|s| s.report.mean_weight).sum::<f64>() / shown.len().max(1) as f64;
            let changes: u64 = shown
                .iter()
                .map(|s| u64::from(s.report.weight_changes))
                .sum();
            let e = &r.evaluation;
            let r0 = &e.runs[0];
            md.push_str(&format!(
                "| {} | {} | {} | {}/{} | {}/{} | {} + {} | {:.3} | {} |\n",
                r.run.synapse,
                r.run.repeat,
                num(e.fitness),
                e.runs.iter().filter(|x| x.reached_r1).count(),
                e.runs.len(),
                e.runs.iter().filter(|x| x.reached_goal).count(),
                e.runs.len(),
                r0.steps_phase1,
                r0.steps_phase2,
                w,
                changes
            ));
        }
        md.push_str("\nThe paper (Figure 10): mean weight 0.629 unipolar, 0.528 bipolar; 67968 / 75478 total weight changes in 900 steps.\n\n");
        md.push_str("![Figure 9](figures/fig9_tmaze_paths.png)\n\n![Figure 10](figures/fig10_tmaze_weights.png)\n");
    }
    md
}

/// summary.json: sizes, timing, tables with the paper's values, claim verdicts.
pub fn summary_json(
    inputs: &Inputs,
    synapses: &[SynapseType],
    analyses: &Analyses<'_>,
) -> serde_json::Value {
    let replayed = analyses.replayed;
    let verdicts: Vec<serde_json::Value> = claim_verdicts(&inputs.runs, synapses)
        .into_iter()
        .map(|v| {
            serde_json::json!({
                "table": v.claim.table, "metric": v.claim.metric.label(), "a": v.claim.a, "b": v.claim.b,
                "relation": format!("{:?}", v.claim.relation), "holds": v.holds,
                "t": v.test.map(|t| t.t), "df": v.test.map(|t| t.df), "p": v.test.map(|t| t.p_value),
                "text": v.text,
            })
        })
        .collect();
    serde_json::json!({
        "config": inputs.config,
        "command": command(inputs),
        "runs_complete": inputs.runs.len(),
        "runs_planned": inputs.planned,
        "wall_seconds": inputs.wall_seconds,
        "robot_steps": inputs.robot_steps,
        "run_seconds": inputs.run_seconds,
        "tables": tables_json(&inputs.runs, synapses),
        "claims": verdicts,
        "tmaze_routes": routes_json(analyses.routes),
        "phototaxis_gen0": gen0_json(analyses.gen0),
        "best_tmaze": replayed.iter().map(|r| serde_json::json!({
            "synapse": r.run.synapse, "repeat": r.run.repeat, "seed": r.run.seed, "id": r.run.best_id,
            "fitness": r.evaluation.fitness, "runs": r.evaluation.runs,
        })).collect::<Vec<_>>(),
    })
}
