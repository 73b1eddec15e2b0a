//! Robot steps per second of one kernel on a genome and an inputs table, for the side-by-side
//! table of `scripts/bench/peers.py`: `fast` is the library's `Network`, `reference` the plain
//! reference implementation in `tests/reference/` (compiled in here from its file; it is not
//! part of the library).
//!
//! ```text
//! cargo build --release -p snn_network --example kernel_rate
//! target/release/examples/kernel_rate --kernel fast|reference --genome G.json --inputs IN.csv \
//!     [--counts OUT.csv] [--seconds S]
//! ```
//! `--counts` writes `step,out0_spikes,out1_spikes` of one run over the rows (a fresh network).
//! Then the rows are run again and again, each time from a fresh network, for at least
//! `--seconds` (default 2) of wall time, and one JSON line is printed: kernel, robot steps,
//! wall and CPU seconds, robot steps per wall and per CPU second and the output spikes summed (so the work cannot be optimised away).

#[allow(dead_code)]
#[path = "../tests/reference/mod.rs"]
mod reference;

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

use reference::Reference;
use snn_network::genome::Genome;
use snn_network::genome::SiteRule;
use snn_network::network::{Network, StepReport};
use snn_network::simulate::parse_inputs;

/// One of the two kernels behind one interface.
enum Kernel {
    Fast(Box<Network>),
    Reference(Box<Reference>),
}

impl Kernel {
    fn new(name: &str, g: &Genome) -> Result<Kernel, String> {
        match name {
            "fast" => Ok(Kernel::Fast(Box::new(
                Network::try_new(g).map_err(|e| e.to_string())?,
            ))),
            "reference" => Ok(Kernel::Reference(Box::new(Reference::with_reading(
                g,
                snn_network::reading::NetworkReading::spec(),
            )))),
            other => Err(format!("--kernel {other}: expected fast or reference")),
        }
    }

    fn robot_step(&mut self, row: &[f64; 6]) -> StepReport {
        match self {
            Kernel::Fast(n) => n.robot_step(row),
            Kernel::Reference(r) => r.robot_step(row),
        }
    }
}

/// CPU time this thread has run, in ns (`/proc/thread-self/schedstat`, first field): on this
/// shared machine the wall time also counts the time other processes had the core.
fn cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

struct Args {
    kernel: String,
    genome: String,
    inputs: String,
    counts: Option<String>,
    seconds: f64,
}

fn parse_args() -> Result<Args, String> {
    let (mut kernel, mut genome, mut inputs, mut counts, mut seconds) =
        (None, None, None, None, 2.0);
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--kernel" => kernel = Some(value),
            "--genome" => genome = Some(value),
            "--inputs" => inputs = Some(value),
            "--counts" => counts = Some(value),
            "--seconds" => {
                seconds = value
                    .parse()
                    .map_err(|e| format!("--seconds {value}: {e}"))?
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    let need = |v: Option<String>, name: &str| v.ok_or_else(|| format!("{name} is required"));
    Ok(Args {
        kernel: need(kernel, "--kernel")?,
        genome: need(genome, "--genome")?,
        inputs: need(inputs, "--inputs")?,
        counts,
        seconds,
    })
}

fn main() -> Result<(), String> {
    let args = parse_args()?;
    let read = |p: &str| std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"));
    let genome =
        Genome::from_json(&read(&args.genome)?, SiteRule::NoIo).map_err(|e| e.to_string())?;
    let rows = parse_inputs(&read(&args.inputs)?).map_err(|e| e.to_string())?;
    if rows.is_empty() {
        return Err("the inputs table has no rows".into());
    }

    if let Some(path) = &args.counts {
        let mut k = Kernel::new(&args.kernel, &genome)?;
        let mut out = String::from("step,out0_spikes,out1_spikes\n");
        for (step, row) in rows.iter().enumerate() {
            let r = k.robot_step(row);
            let _ = writeln!(out, "{step},{},{}", r.output_spikes[0], r.output_spikes[1]);
        }
        std::fs::write(path, out).map_err(|e| format!("{path}: {e}"))?;
    }

    let (mut steps, mut spikes) = (0u64, 0u64);
    let cpu0 = cpu_ns();
    let t0 = Instant::now();
    loop {
        let mut k = Kernel::new(&args.kernel, &genome)?;
        for row in &rows {
            let r = k.robot_step(black_box(row));
            spikes += u64::from(r.output_spikes[0] + r.output_spikes[1]);
        }
        steps += rows.len() as u64;
        if t0.elapsed().as_secs_f64() >= args.seconds {
            break;
        }
    }
    let seconds = t0.elapsed().as_secs_f64();
    let cpu_seconds = match (cpu0, cpu_ns()) {
        (Some(a), Some(b)) => (b - a) as f64 * 1e-9,
        _ => f64::NAN,
    };
    println!(
        "{{\"kernel\":\"{}\",\"robot_steps\":{steps},\"seconds\":{seconds:.6},\"cpu_seconds\":{cpu_seconds:.6},\"steps_per_s\":{:.1},\"steps_per_cpu_s\":{:.1},\"output_spikes\":{spikes}}}",
        args.kernel,
        steps as f64 / seconds,
        steps as f64 / cpu_seconds
    );
    Ok(())
}
