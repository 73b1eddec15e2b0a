//! Reading a study folder into the report's [`Inputs`] (complete runs only).

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use anyhow::{bail, Context};
use evolver::replicate::ReplicationConfig;
use evolver_report::{parse_generations_csv, RunData};

use evolver::run_folder::{RunSummary, RunTiming, StudyFolder};

use evolver_report::text::Inputs;

pub(super) fn read_json(path: &Path) -> anyhow::Result<serde_json::Value> {
    let text =
        fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))
}

/// Reads the manifest and every complete run of `dir`.
pub fn load(dir: &Path) -> anyhow::Result<Inputs> {
    let study = StudyFolder::new(dir);
    let manifest = study.manifest();
    let config: ReplicationConfig = serde_json::from_value(read_json(&manifest)?)
        .with_context(|| format!("{} is not a replication manifest", manifest.display()))?;
    let plan = config.plan();
    let mut runs = Vec::new();
    for spec in &plan {
        let run_dir = study.run(&spec.name());
        if !run_dir.is_complete() {
            continue;
        }
        let path = run_dir.summary();
        let text =
            fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let summary = RunSummary::from_json(&text)
            .with_context(|| format!("{} is not a run summary", path.display()))?;
        let csv = fs::read_to_string(run_dir.generations())?;
        let curve =
            parse_generations_csv(&csv).with_context(|| format!("{}", run_dir.path().display()))?;
        let timing = fs::read_to_string(run_dir.timing())
            .ok()
            .and_then(|t| RunTiming::from_json(&t).ok());
        runs.push(RunData {
            task: spec.task,
            synapse: spec.synapse,
            repeat: spec.repeat,
            seed: spec.ga.seed,
            // §9 "gens to solve" as the reading counts it (MODEL.md: the first solved
            // generation; `gens-to-solve=from-first-r1` runs record theirs).
            first_solved: summary.gens_to_solve(config.reading.evaluation.gens_to_solve),
            final_stats: summary.final_stats,
            curve,
            best_id: summary.best.id,
            robot_steps: timing.as_ref().map(|t| t.robot_steps),
            wall_seconds: timing.as_ref().map(|t| t.wall_seconds),
        });
    }
    if runs.is_empty() {
        bail!("{} holds no complete run yet", dir.display());
    }
    let sessions = fs::read_to_string(study.sessions()).unwrap_or_default();
    let wall_seconds = session_wall_seconds(&sessions);
    let robot_steps = runs.iter().filter_map(|r| r.robot_steps).sum();
    let run_seconds = runs.iter().filter_map(|r| r.wall_seconds).sum();
    Ok(Inputs {
        config,
        planned: plan.len(),
        runs,
        wall_seconds,
        robot_steps,
        run_seconds,
    })
}

/// The wall time of every `replicate` session in `sessions.jsonl`: each session's last line
/// (sessions log after every finished run, so a killed one counts up to its last run; a
/// line without a `session` id, from before ids were logged, is a session of its own).
/// Sessions that logged their start (`started_unix`) may have run at the same time (several
/// processes filling one study): they count as the union of their intervals; the others
/// (older logs, one process after the other) as the sum of their wall times.
pub(super) fn session_wall_seconds(sessions: &str) -> f64 {
    let mut last: BTreeMap<String, (Option<f64>, f64)> = BTreeMap::new();
    for (k, v) in sessions
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .enumerate()
    {
        let id = v["session"]
            .as_str()
            .map_or_else(|| format!("line {k}"), str::to_owned);
        if let Some(w) = v["wall_seconds"].as_f64() {
            last.insert(id, (v["started_unix"].as_f64(), w));
        }
    }
    let mut intervals: Vec<(f64, f64)> = last
        .values()
        .filter_map(|&(start, w)| Some((start?, start? + w)))
        .collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut union = 0.0;
    let mut open: Option<(f64, f64)> = None;
    for (a, b) in intervals {
        open = match open {
            Some((s, e)) if a <= e => Some((s, e.max(b))),
            Some((s, e)) => {
                union += e - s;
                Some((a, b))
            }
            None => Some((a, b)),
        };
    }
    union += open.map_or(0.0, |(s, e)| e - s);
    let unstarted: f64 = last
        .values()
        .filter(|(start, _)| start.is_none())
        .map(|&(_, w)| w)
        .sum();
    unstarted + union
}

#[cfg(test)]
mod tests {
    use super::session_wall_seconds;

    /// Old sessions (no start logged) add up; sessions that logged their start count as the
    /// union of their intervals, so processes running side by side are not counted twice.
    #[test]
    fn session_wall_time_is_the_union_of_concurrent_sessions() {
        let old = "{\"session\":\"a\",\"wall_seconds\":10.0}\n\
                   {\"session\":\"a\",\"wall_seconds\":20.0}\n\
                   {\"wall_seconds\":5.0}\n";
        assert_eq!(session_wall_seconds(old), 25.0);
        // [100, 130] and [110, 150] overlap: 50 s; [200, 210]: 10 s more.
        let new = "{\"session\":\"x\",\"started_unix\":100.0,\"wall_seconds\":30.0}\n\
                   {\"session\":\"y\",\"started_unix\":110.0,\"wall_seconds\":40.0}\n\
                   {\"session\":\"z\",\"started_unix\":200.0,\"wall_seconds\":10.0}\n";
        assert_eq!(session_wall_seconds(new), 60.0);
        assert_eq!(session_wall_seconds(&format!("{old}{new}")), 85.0);
    }
}
