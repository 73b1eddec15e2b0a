//! `evolver_node search`: a search of the readings' space by the screen's share score
//! ([`evolver::screen::search`]: steepest ascent from `spec`, one option changed a step),
//! each step's neighbours scored by re-created first populations as `screen` scores them
//! ([`super::scorer::Scorer`]).
//!
//! Writes to `--out DIR`: `search.md` (the path: each step, the option changed, the score
//! with each cell's share and Wilson interval), `search.csv` (the same, one line per step
//! and cell, in `screen.csv`'s format with a `step` column first), `screen.csv` and
//! `screen.md` (every reading scored on the way) and `populations.csv`. Resumable: the
//! populations already scored are read back from the folder (`populations.partial.csv`),
//! so a search started again with the same options goes the same path without scoring them
//! again.

use std::path::PathBuf;

use clap::Args;
use evolver::reading::Reading;
use evolver::screen::search::Search;
use evolver::screen::table::{csv, markdown};
use snn_arena::Task;

use super::files::write_atomic;
use super::scorer::{tasks_option, PopulationOptions, Scorer};

/// Arguments of `search`.
#[derive(Debug, Args)]
pub struct SearchArgs {
    /// The first populations re-created.
    #[command(flatten)]
    pub populations: PopulationOptions,
    /// The tasks whose cells are searched, comma-separated (default: phototaxis, whose
    /// first populations are cheap to re-create).
    #[arg(long, value_delimiter = ',', default_values_t = [Task::Phototaxis])]
    pub tasks: Vec<Task>,
    /// The most steps taken.
    #[arg(long, default_value_t = 8)]
    pub max_steps: usize,
    /// Output directory (created; resumed when it holds an unfinished search).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the search and writes its files after every step.
pub fn run(args: SearchArgs) -> anyhow::Result<()> {
    let config = args.populations.scoring(&args.tasks, args.out.clone())?;
    let mut scorer = Scorer::open(&config)?;
    let tasks = scorer.tasks().to_vec();
    let (mut start, _) = scorer.score(&[Reading::spec()])?;
    let mut all = vec![start.remove(0)];
    let mut search = Search::new(&tasks, all[0].clone(), args.max_steps);
    let command = format!(
        "evolver_node search --repeats {} --seed {}{} --max-steps {}",
        config.repeats,
        config.seed,
        tasks_option(&tasks),
        args.max_steps
    );
    loop {
        write_files(&args, &search, &all, &command, scorer.wall_seconds())?;
        let candidates = search.candidates();
        if candidates.is_empty() {
            break;
        }
        eprintln!(
            "search: step {} from `{}`: {} neighbours",
            search.path.len(),
            search.current().reading,
            candidates.len()
        );
        let mut asked = vec![Reading::spec()];
        asked.extend(candidates.iter().copied().filter(|r| !r.is_spec()));
        let (rows, _) = scorer.score(&asked)?;
        let scored: Vec<_> = rows
            .into_iter()
            .filter(|r| candidates.contains(&r.reading))
            .collect();
        for row in &scored {
            if !all.iter().any(|a| a.reading == row.reading) {
                all.push(row.clone());
            }
        }
        search.advance(scored);
    }
    scorer.finish()?;
    super::say(search.markdown());
    Ok(())
}

/// Writes `search.md`, `search.csv`, `screen.csv` and `screen.md` as they stand.
fn write_files(
    args: &SearchArgs,
    search: &Search,
    all: &[evolver::screen::ReadingSummary],
    command: &str,
    wall: f64,
) -> anyhow::Result<()> {
    let out = &args.out;
    let mut md = String::from("# The readings search\n\n");
    md.push_str(
        "Steepest ascent from `spec` by the screen's share score (cells whose Wilson interval meets \
         the constraint the paper's tables put on them, then the RMS distance of the shares to the \
         constraints; the better of the paper's two unipolar phototaxis values): at each step every \
         reading one option away is scored, and the best is taken if it scores better.\n\n",
    );
    md.push_str(&search.markdown());
    md.push_str(&format!(
        "\nWritten by `{command}` ({} readings scored, {wall:.0} s so far).\n",
        all.len()
    ));
    write_atomic(&out.join("search.md"), md.as_bytes())?;
    let steps: Vec<_> = search.path.iter().map(|s| s.summary.clone()).collect();
    let mut lines = String::new();
    for (i, line) in csv(&steps).lines().enumerate() {
        let step = match i {
            0 => "step".to_owned(),
            k => search.path[(k - 1) / 6].step.to_string(),
        };
        lines.push_str(&format!("{step},{line}\n"));
    }
    write_atomic(&out.join("search.csv"), lines.as_bytes())?;
    write_atomic(&out.join("screen.csv"), csv(all).as_bytes())?;
    write_atomic(
        &out.join("screen.md"),
        markdown(all, &[], args.populations.repeats as usize, &search.tasks).as_bytes(),
    )?;
    Ok(())
}
