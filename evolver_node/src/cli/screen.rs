//! `evolver_node screen`: generation 0 of the paper's study re-created under readings and
//! scored by the shares of first populations holding a solver / an R1-reacher against the
//! constraints the paper's Tables 1 and 3 put on them ([`evolver::screen`],
//! [`evolver::screen::paper`]).
//!
//! Writes to `--out DIR`: `screen.csv` (one line per reading and cell), `screen.md` (the
//! constraints and the table, the reading that meets them best first), `populations.csv` (every re-created first population's
//! best and mean: under `spec` its best equals generation 0 of `results/runs/<run>/
//! generations.csv`) and `screen.json` (the settings and the wall time).

use std::path::PathBuf;

use clap::Args;
use evolver::reading::Reading;
use evolver::screen::table::{csv, markdown};
use snn_arena::Task;

use super::files::write_atomic;
use super::scorer::{tasks_option, PopulationOptions, Scorer, Scoring};

/// Arguments of `screen`.
#[derive(Debug, Args)]
pub struct ScreenArgs {
    /// A reading to screen (repeat the option for several; a combination is one reading,
    /// e.g. `lowlow=stop,light=unoccluded`). Default: `spec` and every alternative one at a
    /// time from `spec`. `spec` is always screened too (the baseline of the cells a reading
    /// cannot change).
    #[arg(long = "reading")]
    pub readings: Vec<Reading>,
    /// The first populations re-created.
    #[command(flatten)]
    pub populations: PopulationOptions,
    /// The tasks whose cells are screened, comma-separated (the phototaxis cells are the
    /// cheap ones).
    #[arg(long, value_delimiter = ',', default_values_t = [Task::Phototaxis, Task::TMaze])]
    pub tasks: Vec<Task>,
    /// Output directory (created; its screen files are replaced).
    #[arg(long)]
    pub out: PathBuf,
}

/// A validated `screen`.
#[derive(Debug)]
pub struct ScreenConfig {
    pub(super) readings: Vec<Reading>,
    pub(super) scoring: Scoring,
}

impl ScreenArgs {
    /// The readings (`spec` first, no duplicates), the thread count and the directory.
    pub fn validate(self) -> anyhow::Result<ScreenConfig> {
        let asked = if self.readings.is_empty() {
            Reading::one_change_alternatives()
        } else {
            self.readings
        };
        let mut readings = vec![Reading::spec()];
        for r in asked {
            if !readings.contains(&r) {
                readings.push(r);
            }
        }
        let scoring = self.populations.scoring(&self.tasks, self.out)?;
        Ok(ScreenConfig { readings, scoring })
    }
}

/// Runs the screen and writes its files; an interrupted screen goes on from the
/// populations it finished.
pub fn run(config: ScreenConfig) -> anyhow::Result<()> {
    let ScreenConfig {
        readings,
        scoring: config,
    } = config;
    let mut scorer = Scorer::open(&config)?;
    let (rows, not_run) = scorer.score(&readings)?;
    let wall = scorer.wall_seconds();
    let mut md = markdown(&rows, &not_run, config.repeats as usize, &config.tasks);
    md.push_str(&format!(
        "\nWritten by `evolver_node screen --repeats {} --seed {}{}` in {wall:.0} s on {} threads.\n",
        config.repeats,
        config.seed,
        tasks_option(&config.tasks),
        config.jobs
    ));
    let out = &config.out;
    write_atomic(&out.join("screen.csv"), csv(&rows).as_bytes())?;
    write_atomic(&out.join("screen.md"), md.as_bytes())?;
    let meta = serde_json::json!({
        "readings": readings,
        "not_run": not_run,
        "repeats": config.repeats,
        "population": config.population,
        "seed": config.seed,
        "tasks": config.tasks.iter().map(|t| t.to_string()).collect::<Vec<_>>(),
        "threads": config.jobs,
        "evaluations": scorer.lines.len() * config.population,
        "wall_seconds": wall,
    });
    write_atomic(
        &out.join("screen.json"),
        (serde_json::to_string_pretty(&meta)? + "\n").as_bytes(),
    )?;
    scorer.finish()?;
    super::say(md);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{Cli, Command};
    use super::*;
    use clap::Parser;

    #[test]
    fn screen_defaults_to_spec_and_every_alternative() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().to_string_lossy().into_owned();
        let cli = Cli::try_parse_from(["evolver_node", "screen", "--out", &out]).unwrap();
        let Command::Screen(args) = cli.command else {
            panic!("not screen")
        };
        assert_eq!(args.populations.repeats, 30);
        let c = args.validate().unwrap();
        assert_eq!(c.readings[0], Reading::spec());
        assert_eq!(
            c.readings.len(),
            1 + Reading::one_change_alternatives().len()
        );
        let cli = Cli::try_parse_from([
            "evolver_node",
            "screen",
            "--out",
            &out,
            "--reading",
            "lowlow=stop,light=unoccluded",
            "--reading",
            "spec",
        ])
        .unwrap();
        let Command::Screen(args) = cli.command else {
            panic!("not screen")
        };
        let c = args.validate().unwrap();
        assert_eq!(c.readings.len(), 2);
        assert!(
            Cli::try_parse_from(["evolver_node", "screen", "--out", &out, "--reading", "x=y"])
                .is_err()
        );
    }
}
