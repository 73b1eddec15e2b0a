//! `evolver_node robustness`: the robustness study's instrument. Re-evaluates a genome on
//! fresh trial seeds under increasing device-model levels and prints one CSV row per
//! (level, seed): the controller's fitness and whether it solved the task, each fresh seed a
//! new set of devices (the evaluation's own device seed, `Plan::reading_with_devices`;
//! docs/model-notes/devices.md, "The robustness instrument").

use std::fmt::Write as _;

use clap::Args;
use evolver::evaluation::Plan;
use evolver::observer::NullObserver;
use evolver::reading::Reading;
use evolver::runner::evaluate_in_process;
use evolver_report::reevaluation::fresh_individual;
use snn_network::reading::DeviceReading;

use super::files::load_genome;
use super::job::JobArgs;
use super::ReadingArgs;

/// Arguments of `robustness`.
#[derive(Debug, Args)]
pub struct RobustnessArgs {
    /// The genome, task and experiment seed (the fresh trial seeds derive from it).
    #[command(flatten)]
    pub job: JobArgs,
    /// The reading every evaluation is under (its device models are replaced by each level's;
    /// its `device-seed`, the study's device seed, is kept).
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// The device-model levels, separated by `;`, each `off` or the device keys' text
    /// (e.g. `off;d2d=0.1;d2d=0.3;stuck-hrs=0.1`); a level's own `device-seed` is refused
    /// (each fresh evaluation draws its own devices; the study's seed goes in --reading).
    #[arg(long, default_value = "off")]
    pub levels: String,
    /// Fresh evaluations per level (k = 0..N: individual 2⁶³ + k, so the trial seeds of the
    /// report's re-evaluations and the devices that individual's evaluation draws).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    pub seeds: u64,
}

/// The levels' device readings, refused with the level that is wrong.
fn levels(text: &str) -> anyhow::Result<Vec<DeviceReading>> {
    text.split(';')
        .map(|level| {
            let d: DeviceReading = level
                .parse()
                .map_err(|e| anyhow::anyhow!("--levels `{level}`: {e}"))?;
            if d.seed != 0 {
                anyhow::bail!("--levels `{level}`: each fresh evaluation draws its own devices (the study's device-seed goes in --reading)");
            }
            Ok(d)
        })
        .collect()
}

/// The CSV header `robustness` prints.
pub const HEADER: &str = "level,k,device_seed,fitness,solved";

/// Runs every (level, k) evaluation in process and prints the CSV.
pub fn run(args: RobustnessArgs) -> anyhow::Result<()> {
    let base: Reading = args.reading.reading;
    let genome = load_genome(&args.job.genome, base.network.sites)?;
    let levels = levels(&args.levels)?;
    let mut out = String::from(HEADER);
    out.push('\n');
    for device in &levels {
        for k in 0..args.seeds {
            let mut reading = base;
            let seed = base.network.device.seed;
            reading.network.device = DeviceReading { seed, ..*device };
            let plan = Plan::new(args.job.task, args.job.seed, fresh_individual(k)).under(&reading);
            let eval = evaluate_in_process(&genome, &plan, &mut NullObserver)?;
            let level = device.to_string();
            // The seed the evaluation's devices were drawn from (the study's when off).
            let drawn = plan.reading_with_devices().network.device.seed;
            writeln!(
                out,
                "\"{level}\",{k},{drawn},{},{}",
                eval.fitness, eval.solved
            )?;
        }
    }
    super::say(out.trim_end());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_parse_and_refuse_their_own_seed() {
        let l = levels("off;d2d=0.1;stuck-hrs=0.2,levels=16").unwrap();
        assert_eq!(l.len(), 3);
        assert!(l[0].models_off() && !l[1].models_off());
        let e = levels("d2d=0.1;device-seed=3").unwrap_err().to_string();
        assert!(e.contains("device-seed=3"), "{e}");
        let e = levels("d2d=x").unwrap_err().to_string();
        assert!(e.contains("`d2d`"), "{e}");
    }
}
