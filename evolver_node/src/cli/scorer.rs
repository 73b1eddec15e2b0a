//! The engine `screen` and `search` share: the options of the first populations they
//! re-create ([`PopulationOptions`]), and the [`Scorer`] that scores readings by them,
//! resumably (`DIR/populations.partial.csv` and `DIR/screen.progress.json`).

use std::collections::HashMap;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context};
use clap::Args;
use evolver::reading::Reading;
use evolver::screen::{
    CellSummary, Outcome, Population, PopulationFigures, ReadingSummary, PAPER_GEN0_BEST,
};
use rayon::prelude::*;
use snn_arena::Task;
use snn_network::genome::SiteRule;

use super::files::write_atomic;

/// The first populations a screen or search re-creates (flattened into both commands).
#[derive(Debug, Args)]
pub struct PopulationOptions {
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
}

/// Validated settings of a [`Scorer`].
#[derive(Debug, Clone)]
pub struct Scoring {
    pub(super) repeats: u32,
    pub(super) population: usize,
    pub(super) seed: u64,
    pub(super) jobs: usize,
    /// The tasks scored, each once, in the order given.
    pub(super) tasks: Vec<Task>,
    pub(super) out: PathBuf,
}

impl PopulationOptions {
    /// Checks the sizes and the thread count, removes repeated tasks, and creates `out`.
    pub fn scoring(&self, tasks: &[Task], out: PathBuf) -> anyhow::Result<Scoring> {
        if self.repeats == 0 || self.population == 0 {
            bail!("--repeats and --population must be at least 1");
        }
        let jobs = match self.jobs {
            Some(0) => bail!("--jobs must be at least 1"),
            Some(n) => n,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        std::fs::create_dir_all(&out)
            .with_context(|| format!("cannot create --out {}", out.display()))?;
        let mut unique = Vec::new();
        for &t in tasks {
            if !unique.contains(&t) {
                unique.push(t);
            }
        }
        Ok(Scoring {
            repeats: self.repeats,
            population: self.population,
            seed: self.seed,
            jobs,
            tasks: unique,
            out,
        })
    }
}

/// One first population to score under one reading: 100 evaluations, the screen's unit of
/// work and of resuming.
#[derive(Debug, Clone, Copy)]
struct Chunk {
    reading: usize,
    population: usize,
}

/// The header of `populations.csv` (and of its partial twin).
const POPULATIONS_HEADER: &str = "reading,run,seed,best,mean,holds_solver,holds_r1\n";
/// Finished populations of an unfinished screen, one line each as in `populations.csv`,
/// appended as they finish: a screen started again with the same `--out` goes on from them.
const PARTIAL: &str = "populations.partial.csv";
/// The settings the partial lines were made with (a resume must have the same).
const PROGRESS: &str = "screen.progress.json";

/// What a screen's populations depend on beside the reading and run: a resume must have the
/// same.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
struct Settings {
    population: usize,
    seed: u64,
}

/// [`PROGRESS`]: an unfinished screen's settings and the wall seconds its sessions took.
#[derive(Debug, serde::Serialize, serde::Deserialize)]
struct Progress {
    settings: Settings,
    wall_seconds: f64,
}

/// A scored population's key: (reading, run name, run seed).
type PopulationKey = (String, String, u64);
/// Scored populations by key.
type Scored = HashMap<PopulationKey, PopulationFigures>;

/// One line of `populations.csv`.
fn population_line(reading: &Reading, pop: &Population, f: &PopulationFigures) -> String {
    format!(
        "\"{reading}\",{}-{}-{:02},{},{},{},{},{}\n",
        pop.task,
        pop.synapse.as_str(),
        pop.repeat,
        pop.seed,
        f.best,
        f.mean,
        f.holds_solver,
        f.holds_r1
    )
}

/// Reads a line of [`PARTIAL`] back: ((reading, run, seed), figures). `None` for a line cut
/// short by a kill.
fn parse_population_line(line: &str) -> Option<(PopulationKey, PopulationFigures)> {
    let (reading, rest) = line.strip_prefix('"')?.split_once("\",")?;
    let f: Vec<&str> = rest.split(',').collect();
    let [run, seed, best, mean, solver, r1] = f.as_slice() else {
        return None;
    };
    Some((
        (reading.to_owned(), (*run).to_owned(), seed.parse().ok()?),
        PopulationFigures {
            best: best.parse().ok()?,
            mean: mean.parse().ok()?,
            holds_solver: solver.parse().ok()?,
            holds_r1: r1.parse().ok()?,
        },
    ))
}

/// The finished populations of an earlier, interrupted screen in `out` (refused when it was
/// made with another population size or seed), and the wall seconds its sessions took.
fn resume(out: &std::path::Path, config: &Scoring) -> anyhow::Result<(Scored, f64)> {
    let settings = Settings {
        population: config.population,
        seed: config.seed,
    };
    let progress = out.join(PROGRESS);
    let mut earlier = 0.0;
    if progress.is_file() {
        let text = std::fs::read_to_string(&progress)
            .with_context(|| format!("cannot read {}", progress.display()))?;
        let old: Progress = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a screen's progress", progress.display()))?;
        if old.settings != settings {
            bail!(
                "{} holds an unfinished screen with {} (this one: {}): give another --out, or remove {} and {PARTIAL} to start afresh",
                out.display(),
                serde_json::to_string(&old.settings)?,
                serde_json::to_string(&settings)?,
                progress.display()
            );
        }
        earlier = old.wall_seconds;
    }
    let mut done = HashMap::new();
    if let Ok(text) = std::fs::read_to_string(out.join(PARTIAL)) {
        for line in text.lines().skip(1) {
            if let Some((key, figures)) = parse_population_line(line) {
                done.insert(key, figures);
            }
        }
    }
    Ok((done, earlier))
}

/// Scores readings by re-created first populations: the screen's and the search's engine.
/// Every population it scores is appended to `DIR/populations.partial.csv` as it finishes
/// (with `DIR/screen.progress.json`), so an interrupted screen or search goes on from them.
pub(super) struct Scorer {
    repeats: u32,
    population: usize,
    seed: u64,
    jobs: usize,
    tasks: Vec<Task>,
    out: PathBuf,
    done: Scored,
    partial: Mutex<std::fs::File>,
    earlier_seconds: f64,
    started: Instant,
    /// Every population scored or read back, for `populations.csv`, in scoring order.
    pub(super) lines: Vec<String>,
}

impl Scorer {
    /// Opens `config.out` for scoring: the populations an earlier, interrupted run finished
    /// are read back (refused when made with another population size or seed).
    pub(super) fn open(config: &Scoring) -> anyhow::Result<Scorer> {
        let (done, earlier_seconds) = resume(&config.out, config)?;
        let partial_path = config.out.join(PARTIAL);
        let mut partial_file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&partial_path)
            .with_context(|| format!("cannot write {}", partial_path.display()))?;
        if partial_file.metadata()?.len() == 0 {
            partial_file.write_all(POPULATIONS_HEADER.as_bytes())?;
        }
        Ok(Scorer {
            repeats: config.repeats,
            population: config.population,
            seed: config.seed,
            jobs: config.jobs,
            tasks: config.tasks.clone(),
            out: config.out.clone(),
            done,
            partial: Mutex::new(partial_file),
            earlier_seconds,
            started: Instant::now(),
            lines: Vec::new(),
        })
    }

    /// Wall seconds over every session of this folder.
    pub(super) fn wall_seconds(&self) -> f64 {
        self.earlier_seconds + self.started.elapsed().as_secs_f64()
    }

    /// The tasks scored.
    pub(super) fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    fn write_progress(&self) -> anyhow::Result<()> {
        let p = Progress {
            settings: Settings {
                population: self.population,
                seed: self.seed,
            },
            wall_seconds: self.wall_seconds(),
        };
        write_atomic(
            &self.out.join(PROGRESS),
            (serde_json::to_string(&p)? + "\n").as_bytes(),
        )
    }

    /// Scores `readings` (`spec` must be first: the cells a reading cannot change are
    /// `spec`'s) on the scorer's tasks and returns one row each, and the readings not run
    /// (they change no generation-0 fitness).
    pub(super) fn score(
        &mut self,
        readings: &[Reading],
    ) -> anyhow::Result<(Vec<ReadingSummary>, Vec<Reading>)> {
        let (screened, not_run): (Vec<Reading>, Vec<Reading>) =
            readings.iter().partition(|r| !r.gen0_tasks().is_empty());
        let tasks_of = |r: &Reading| -> Vec<Task> {
            r.gen0_tasks()
                .into_iter()
                .filter(|t| self.tasks.contains(t))
                .collect()
        };
        let mut populations: Vec<Population> = Vec::new();
        // One population per cell and repeat, and per `sites` (it decides the genomes).
        let mut population_of: HashMap<(Task, usize, u32, SiteRule), usize> = HashMap::new();
        let mut chunks = Vec::new();
        for (ri, reading) in screened.iter().enumerate() {
            for task in tasks_of(reading) {
                for (si, &(_, synapse, _)) in PAPER_GEN0_BEST
                    .iter()
                    .filter(|(t, _, _)| *t == task)
                    .enumerate()
                {
                    for repeat in 0..self.repeats {
                        let sites = reading.network.sites;
                        let cell = (task, si, repeat, sites);
                        let pi = *population_of.entry(cell).or_insert_with(|| {
                            populations.push(Population::recreate(
                                task,
                                synapse,
                                sites,
                                repeat,
                                self.seed,
                                self.population,
                            ));
                            populations.len() - 1
                        });
                        chunks.push(Chunk {
                            reading: ri,
                            population: pi,
                        });
                    }
                }
            }
        }
        let key = |c: &Chunk| {
            let pop = &populations[c.population];
            (
                screened[c.reading].to_string(),
                evolver::replicate::run_name(pop.task, pop.synapse, pop.repeat),
                pop.seed,
            )
        };
        let todo: Vec<&Chunk> = chunks
            .iter()
            .filter(|c| !self.done.contains_key(&key(c)))
            .collect();
        let evaluations = todo.len() * self.population;
        eprintln!(
            "screen: {} readings ({} not run), {} of {} populations to score ({evaluations} evaluations) on {} threads",
            screened.len(),
            not_run.len(),
            todo.len(),
            chunks.len(),
            self.jobs,
        );
        self.write_progress()?;
        let bar = super::progress_bar(
            evaluations as u64,
            "{elapsed_precise} [{bar:30}] {pos}/{len} evaluations, eta {eta}",
        );
        // Without a terminal the bar is hidden: a line every 2 % instead.
        let plain = !std::io::stderr().is_terminal();
        let finished = std::sync::atomic::AtomicUsize::new(0);
        let every = (todo.len() / 50).max(1);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs)
            .build()?;
        let this = &*self;
        let fresh: Vec<(PopulationKey, PopulationFigures)> = pool.install(|| {
            todo.par_iter()
                .map(|c| -> anyhow::Result<_> {
                    let pop = &populations[c.population];
                    let outcomes = (0..this.population)
                        .map(|k| {
                            pop.evaluate(k, &screened[c.reading])
                                .map(|e| Outcome::from(&e))
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    let f = PopulationFigures::of(pop.task, &outcomes);
                    let line = population_line(&screened[c.reading], pop, &f);
                    {
                        let mut file = this
                            .partial
                            .lock()
                            .map_err(|_| anyhow::anyhow!("a screen thread panicked"))?;
                        file.write_all(line.as_bytes())?;
                        file.flush()?;
                    }
                    this.write_progress()?;
                    bar.inc(this.population as u64);
                    let n = finished.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                    if plain && n.is_multiple_of(every) {
                        eprintln!(
                            "[{:>7.0} s] {n}/{} populations",
                            this.started.elapsed().as_secs_f64(),
                            todo.len()
                        );
                    }
                    Ok((key(c), f))
                })
                .collect::<anyhow::Result<Vec<_>>>()
        })?;
        bar.finish_and_clear();
        self.done.extend(fresh);
        let mut figures: HashMap<(usize, usize), PopulationFigures> = HashMap::new();
        for c in &chunks {
            let f = *self
                .done
                .get(&key(c))
                .ok_or_else(|| anyhow::anyhow!("population {:?} was not scored", key(c)))?;
            let line = population_line(&screened[c.reading], &populations[c.population], &f);
            if !self.lines.contains(&line) {
                self.lines.push(line);
            }
            figures.insert((c.reading, c.population), f);
        }
        let cell = |ri: usize, task: Task, synapse| {
            let screened_here = ri == 0 || tasks_of(&screened[ri]).contains(&task);
            let from = if screened_here { ri } else { 0 };
            let si = PAPER_GEN0_BEST
                .iter()
                .filter(|(t, _, _)| *t == task)
                .position(|&(_, s, _)| s == synapse)
                .unwrap_or(0);
            let sites = screened[from].network.sites;
            let pops: Vec<PopulationFigures> = (0..self.repeats)
                .filter_map(|r| population_of.get(&(task, si, r, sites)))
                .filter_map(|&pi| figures.get(&(from, pi)).copied())
                .collect();
            CellSummary::of(task, synapse, screened_here, &pops)
        };
        let rows = screened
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
        Ok((rows, not_run))
    }

    /// `populations.csv`: every population scored, in scoring order.
    pub(super) fn populations_csv(&self) -> String {
        let mut out = String::from(POPULATIONS_HEADER);
        for line in &self.lines {
            out.push_str(line);
        }
        out
    }

    /// Finished: writes `populations.csv` and removes the partial files (their lines are
    /// all in it now).
    pub(super) fn finish(self) -> anyhow::Result<()> {
        write_atomic(
            &self.out.join("populations.csv"),
            self.populations_csv().as_bytes(),
        )?;
        for done_file in [PARTIAL, PROGRESS] {
            let path = self.out.join(done_file);
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
        }
        Ok(())
    }
}

/// ` --tasks …` as given, or nothing for both tasks (the default).
pub(super) fn tasks_option(tasks: &[Task]) -> String {
    if tasks.len() == 2 {
        return String::new();
    }
    let names: Vec<String> = tasks.iter().map(|t| t.to_string()).collect();
    format!(" --tasks {}", names.join(","))
}
