//! `evolver_node readings`: READINGS.md, the paper's claims under each reading side by side
//! ([`evolver_report::readings`]). Reads the `spec` study, every study folder under
//! `--studies` (a folder holding a `replicate` manifest) and the screen's CSV, re-runs every
//! T-maze final best for Figure 10's plasticity fingerprint ([`evolver_report::fingerprint`]),
//! and writes one markdown file. Unfinished studies are included with their run counts.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use evolver::screen::table::parse_csv;
use evolver_report::fingerprint::{tmaze_fingerprints, StudyFingerprints, TypeFingerprints};
use evolver_report::readings::{markdown, Screen, Study};
use evolver_report::reruns::BestGenome;

use super::files::{load_genome, write_atomic};
use super::report::load;
use evolver::run_folder::{RunFolder, StudyFolder, MANIFEST};
use evolver_report::text::Inputs;

/// Arguments of `readings`.
#[derive(Debug, Args)]
pub struct ReadingsArgs {
    /// The study under MODEL.md's reading (`spec`), compared with the others.
    #[arg(long, default_value = "results")]
    pub spec: PathBuf,
    /// A folder whose sub-folders are studies under other readings
    /// (`replicate --reading R --out DIR/<name>`); given more than once, the studies of
    /// each, in that order (the T-maze ordering pools the studies of one reading across
    /// folders, e.g. the one-type folders of `scripts/scan-tmaze.sh`).
    #[arg(long, default_value = "results/readings")]
    pub studies: Vec<PathBuf>,
    /// The screen's folder (`screen --out`; its `screen.csv` is read). Default:
    /// STUDIES/screen-30 of the first `--studies` (the default 30-repeat screen); the
    /// section is left out when it has no screen.csv.
    #[arg(long)]
    pub screen: Option<PathBuf>,
    /// The file to write.
    #[arg(long, default_value = "results/READINGS.md")]
    pub out: PathBuf,
}

/// The study folders under `root`, by name.
fn study_dirs(root: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(root)
        .with_context(|| format!("cannot read the studies folder {}", root.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join(MANIFEST).is_file())
        .collect();
    dirs.sort();
    Ok(dirs)
}

/// Whether a study folder holds a finished run (`runs/<run>/summary.json`).
fn has_a_complete_run(dir: &Path) -> bool {
    fs::read_dir(StudyFolder::new(dir).runs()).is_ok_and(|entries| {
        entries
            .filter_map(Result::ok)
            .any(|e| RunFolder::new(e.path()).summary().is_file())
    })
}

/// Writes READINGS.md.
pub fn run(args: ReadingsArgs) -> anyhow::Result<()> {
    let spec =
        load(&args.spec).with_context(|| format!("the spec study {}", args.spec.display()))?;
    if !spec.config.reading.is_spec() {
        bail!(
            "--spec {} was run under `{}`, not `spec`",
            args.spec.display(),
            spec.config.reading
        );
    }
    let mut loaded: Vec<(String, Inputs)> = vec![(args.spec.display().to_string(), spec)];
    for dir in args
        .studies
        .iter()
        .map(|root| study_dirs(root))
        .collect::<anyhow::Result<Vec<_>>>()?
        .into_iter()
        .flatten()
    {
        if !has_a_complete_run(&dir) {
            eprintln!("{}: no complete run yet, left out", dir.display());
            continue;
        }
        loaded.push((dir.display().to_string(), load(&dir)?));
    }
    let screen_dir = args
        .screen
        .clone()
        .or_else(|| args.studies.first().map(|root| root.join("screen-30")))
        .unwrap_or_else(|| PathBuf::from("results/readings/screen-30"));
    let screen_csv = screen_dir.join("screen.csv");
    let screen = if screen_csv.is_file() {
        let text = fs::read_to_string(&screen_csv)
            .with_context(|| format!("cannot read {}", screen_csv.display()))?;
        Some(parse_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", screen_csv.display()))?)
    } else if args.screen.is_some() {
        bail!("{} does not exist", screen_csv.display());
    } else {
        None
    };
    let studies: Vec<Study<'_>> = loaded
        .iter()
        .map(|(name, i)| Study {
            name,
            reading: &i.config.reading,
            runs: &i.runs,
            planned: i.planned,
            synapses: &i.config.synapses,
            pilot: !i.config.is_paper_size(),
        })
        .collect();
    let mut prints: Vec<(String, TypeFingerprints)> = Vec::new();
    for (name, inputs) in &loaded {
        let folder = StudyFolder::new(Path::new(name));
        let sites = inputs.config.reading.network.sites;
        let best_genome: &BestGenome<'_> =
            &|run| Ok(load_genome(&folder.run(&run.name()).best_genome(), sites)?);
        eprintln!("{name}: re-running the final best T-maze controllers (Figure 10)");
        let cells = tmaze_fingerprints(best_genome, inputs)
            .with_context(|| format!("the final best T-maze controllers of {name}"))?;
        prints.push((inputs.config.reading.to_string(), cells));
    }
    let fingerprints: Vec<StudyFingerprints<'_>> = loaded
        .iter()
        .zip(&prints)
        .filter(|(_, (_, cells))| !cells.is_empty())
        .map(|((name, _), (reading, cells))| StudyFingerprints {
            name,
            reading,
            cells,
        })
        .collect();
    let folder = screen_dir.display().to_string();
    let text = markdown(
        &studies,
        screen.as_deref().map(|rows| Screen {
            folder: folder.trim_end_matches('/'),
            rows,
        }),
        &fingerprints,
    );
    write_atomic(&args.out, text.as_bytes())?;
    eprintln!(
        "wrote {} ({} studies{})",
        args.out.display(),
        studies.len(),
        if screen.is_some() { ", the screen" } else { "" }
    );
    Ok(())
}
