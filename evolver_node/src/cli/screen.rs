//! `evolver_node screen`: generation 0 of the paper's study re-created under readings and
//! compared with the paper's six first-generation figures ([`evolver_node::screen`]).
//!
//! Writes to `--out DIR`: `screen.csv` (one line per reading and cell), `screen.md` (the
//! table, nearest reading first), `populations.csv` (every re-created first population's
//! best and mean: under `spec` its best equals generation 0 of `results/runs/<run>/
//! generations.csv`) and `screen.json` (the settings and the wall time).

use std::collections::HashMap;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{bail, Context};
use arena_sim_node::Task;
use clap::Args;
use evolver_node::reading::Reading;
use evolver_node::screen::{
    csv, markdown, CellSummary, Outcome, Population, PopulationFigures, ReadingSummary,
    PAPER_GEN0_BEST,
};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::files::write_atomic;

/// Arguments of `screen`.
#[derive(Debug, Args)]
pub struct ScreenArgs {
    /// A reading to screen (repeat the option for several; a combination is one reading,
    /// e.g. `lowlow=stop,light=unoccluded`). Default: `spec` and every alternative one at a
    /// time from `spec`. `spec` is always screened too (the baseline of the cells a reading
    /// cannot change).
    #[arg(long = "reading")]
    pub readings: Vec<Reading>,
    /// Repeats per (task, synapse) cell: the runs `<task>-<synapse>-00..` of `replicate`.
    #[arg(long, default_value_t = 30)]
    pub repeats: u32,
    /// Random networks per first population (§9: 100).
    #[arg(long, default_value_t = 100)]
    pub population: usize,
    /// The replication seed the runs' seeds derive from (`replicate --seed`; results/ used 1).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Threads (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output directory (created; its screen files are replaced).
    #[arg(long)]
    pub out: PathBuf,
}

/// A validated `screen`.
#[derive(Debug)]
pub struct ScreenConfig {
    readings: Vec<Reading>,
    repeats: u32,
    population: usize,
    seed: u64,
    jobs: usize,
    out: PathBuf,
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
        if self.repeats == 0 || self.population == 0 {
            bail!("--repeats and --population must be at least 1");
        }
        let jobs = match self.jobs {
            Some(0) => bail!("--jobs must be at least 1"),
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        std::fs::create_dir_all(&self.out)
            .with_context(|| format!("cannot create --out {}", self.out.display()))?;
        Ok(ScreenConfig {
            readings,
            repeats: self.repeats,
            population: self.population,
            seed: self.seed,
            jobs,
            out: self.out,
        })
    }
}

/// One evaluation to make: reading, population, individual.
#[derive(Debug, Clone, Copy)]
struct Job {
    reading: usize,
    population: usize,
    individual: usize,
}

/// Runs the screen and writes its files.
pub fn run(config: ScreenConfig) -> anyhow::Result<()> {
    let started = Instant::now();
    let (screened, not_run): (Vec<Reading>, Vec<Reading>) = config
        .readings
        .iter()
        .partition(|r| !r.gen0_tasks().is_empty());
    let mut populations: Vec<Population> = Vec::new();
    let mut population_of: HashMap<(Task, usize, u32), usize> = HashMap::new();
    let mut jobs = Vec::new();
    for (ri, reading) in screened.iter().enumerate() {
        for task in reading.gen0_tasks() {
            for (si, &(_, synapse, _)) in PAPER_GEN0_BEST
                .iter()
                .filter(|(t, _, _)| *t == task)
                .enumerate()
            {
                for repeat in 0..config.repeats {
                    let pi = *population_of.entry((task, si, repeat)).or_insert_with(|| {
                        populations.push(Population::recreate(
                            task,
                            synapse,
                            repeat,
                            config.seed,
                            config.population,
                        ));
                        populations.len() - 1
                    });
                    jobs.extend((0..config.population).map(|individual| Job {
                        reading: ri,
                        population: pi,
                        individual,
                    }));
                }
            }
        }
    }
    eprintln!(
        "screen: {} readings screened ({} not run), {} evaluations on {} threads",
        screened.len(),
        not_run.len(),
        jobs.len(),
        config.jobs
    );
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} evaluations, eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.jobs)
        .build()?;
    let outcomes: Vec<Outcome> = pool.install(|| {
        jobs.par_iter()
            .map(|j| {
                let e = populations[j.population].evaluate(j.individual, &screened[j.reading]);
                bar.inc(1);
                e.map(|e| Outcome::from(&e))
            })
            .collect::<Result<Vec<_>, _>>()
    })?;
    bar.finish();
    let wall = started.elapsed().as_secs_f64();

    let mut figures: HashMap<(usize, usize), PopulationFigures> = HashMap::new();
    let mut population_lines = String::from("reading,run,seed,best,mean,holds_solver,holds_r1\n");
    for (chunk_jobs, chunk) in jobs
        .chunks(config.population)
        .zip(outcomes.chunks(config.population))
    {
        let (ri, pi) = (chunk_jobs[0].reading, chunk_jobs[0].population);
        let pop = &populations[pi];
        let f = PopulationFigures::of(pop.task, chunk);
        population_lines.push_str(&format!(
            "\"{}\",{}-{}-{:02},{},{},{},{},{}\n",
            screened[ri],
            pop.task,
            pop.synapse.as_str(),
            pop.repeat,
            pop.seed,
            f.best,
            f.mean,
            f.holds_solver,
            f.holds_r1
        ));
        figures.insert((ri, pi), f);
    }
    let cell = |ri: usize, task: Task, synapse| {
        let screened_here = ri == 0 || screened[ri].gen0_tasks().contains(&task);
        let from = if screened_here { ri } else { 0 };
        let si = PAPER_GEN0_BEST
            .iter()
            .filter(|(t, _, _)| *t == task)
            .position(|&(_, s, _)| s == synapse)
            .unwrap_or(0);
        let pops: Vec<PopulationFigures> = (0..config.repeats)
            .filter_map(|r| population_of.get(&(task, si, r)))
            .filter_map(|&pi| figures.get(&(from, pi)).copied())
            .collect();
        CellSummary::of(task, synapse, screened_here, &pops)
    };
    let rows: Vec<ReadingSummary> = screened
        .iter()
        .enumerate()
        .map(|(ri, &reading)| ReadingSummary {
            reading,
            cells: PAPER_GEN0_BEST
                .iter()
                .map(|&(task, synapse, _)| cell(ri, task, synapse))
                .collect(),
        })
        .collect();
    let mut md = markdown(&rows, &not_run, config.repeats as usize);
    md.push_str(&format!(
        "\nWritten by `evolver_node screen --repeats {} --seed {}` in {wall:.0} s on {} threads.\n",
        config.repeats, config.seed, config.jobs
    ));
    let out = &config.out;
    write_atomic(&out.join("screen.csv"), csv(&rows).as_bytes())?;
    write_atomic(&out.join("screen.md"), md.as_bytes())?;
    write_atomic(&out.join("populations.csv"), population_lines.as_bytes())?;
    let meta = serde_json::json!({
        "readings": config.readings,
        "not_run": not_run,
        "repeats": config.repeats,
        "population": config.population,
        "seed": config.seed,
        "threads": config.jobs,
        "evaluations": jobs.len(),
        "wall_seconds": wall,
    });
    write_atomic(
        &out.join("screen.json"),
        (serde_json::to_string_pretty(&meta)? + "\n").as_bytes(),
    )?;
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
        assert_eq!(args.repeats, 30);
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
