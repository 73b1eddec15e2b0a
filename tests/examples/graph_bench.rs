//! Figures of the graph (release build, inside a loopback-only namespace):
//!
//! - lock-step robot steps per second through an `arena_sim` + `snn_controller` pair
//!   (start_trial → the sim's `trial_end` line, steps ÷ wall time), and per CPU second of the
//!   three processes together (a figure that a loaded machine distorts much less than the wall
//!   rate: a lock-step round trip is sequential, so on an idle machine the wall rate is at most
//!   about this), with `--topics frame`
//!   (sensor_frame / wheel_cmd / trial_status only) or `all` (every INTERFACES.md topic);
//! - realtime mode: the controller's answer latency (sensor frame out → its wheel_cmd in, p50 /
//!   p99) and the 64 ms step period's spread, as the sim measures them;
//! - resident memory of each node (and of this process, a graph client like the evolver).
//!
//! ```text
//! cargo build --release -p arena_sim_node -p snn_controller_node --bins
//! cargo build --release -p graph_tests --example graph_bench
//! scripts/in-netns.sh target/release/examples/graph_bench --topics frame --trials 6 --realtime-steps 150
//! ```
//! `--cpus LIST` (e.g. `0`) pins every thread of both nodes to those CPUs (`taskset -a -p -c`)
//! once they are up, as `scripts/run_graph.sh` and `scripts/workers.sh` run each pair: on this
//! VM a pair on one CPU runs about twice the lock-step rate of a pair left on two
//! (docs/model-notes/graph.md, "One CPU per worker pair").
//! Prints one JSON object. `--secure 1` (build with `--features graph_tests/security` and the
//! node binaries with `--features graph_runtime/security`) runs the same under DDS Security
//! enforced: the project keystore (scripts/security/project_keystore.sh), each process in
//! its own enclave.

use std::time::{Duration, Instant};

use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::graph::{line_with, pair};
use graph_tests::require_loopback_netns;
use graph_tests::wait::within;
use snn_msgs::{topics, SetGenomeRequest, StartTrialRequest};

const NS: &str = "/bench";

struct Args {
    topics: String,
    trials: u32,
    realtime_steps: u64,
    domain: u16,
    secure: bool,
    cpus: Option<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        topics: "frame".into(),
        trials: 6,
        realtime_steps: 150,
        domain: 90,
        secure: false,
        cpus: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: std::num::ParseIntError| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--topics" => a.topics = value,
            "--trials" => a.trials = value.parse().map_err(bad)?,
            "--realtime-steps" => a.realtime_steps = value.parse().map_err(bad)?,
            "--domain" => a.domain = value.parse().map_err(bad)?,
            "--secure" => a.secure = value == "1" || value == "true",
            "--cpus" => a.cpus = Some(value),
            other => return Err(format!("unknown option {other}: --topics frame|all --trials N --realtime-steps N --domain D --secure 0|1 --cpus LIST")),
        }
    }
    Ok(a)
}

fn rss_kib() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    text.lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// CPU time (user + system, all threads) a process has used so far, in seconds, from
/// `/proc/<pid>/stat` (fields 14 and 15, in USER_HZ = 100 ticks per second).
fn cpu_s(pid: &str) -> Option<f64> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: count after it.
    let rest = &text[text.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(ticks as f64 / 100.0)
}

type Setup = (
    graph_tests::Proc,
    graph_tests::Proc,
    GraphOptions,
    Option<Box<dyn std::any::Any>>,
);

/// The secured pair and client options (the client in enclave /evolver, so named `evolver`).
#[cfg(feature = "security")]
fn secured(args: &Args) -> Result<Setup, Box<dyn std::error::Error>> {
    use graph_tests::security::{secured_pair, Keystore};
    let t = args.topics.as_str();
    let ks = Keystore::project(args.domain, &[NS]);
    let (sim, ctl) = secured_pair(&ks, args.domain, NS, &["--topics", t], &["--topics", t])?;
    let mut opts = GraphOptions::new("evolver")
        .with_domain_id(Some(args.domain))
        .with_namespace(NS);
    opts.security = ks.options("/evolver");
    Ok((sim, ctl, opts, Some(Box::new(ks))))
}

#[cfg(not(feature = "security"))]
fn secured(_: &Args) -> Result<Setup, Box<dyn std::error::Error>> {
    Err("--secure 1 needs graph_bench built with --features graph_tests/security".into())
}

/// Pins every thread of process `pid` to the CPUs `list` (taskset's list syntax).
fn pin(pid: u32, list: &str) -> Result<(), String> {
    let out = std::process::Command::new("taskset")
        .args(["-a", "-p", "-c", list, &pid.to_string()])
        .output()
        .map_err(|e| format!("taskset (util-linux) could not be run: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "taskset -a -p -c {list} {pid}: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    require_loopback_netns()?;
    let args = parse_args()?;
    let t = args.topics.as_str();
    let (sim, ctl, opts, _keystore) = if args.secure {
        secured(&args)?
    } else {
        let (sim, ctl) = pair(args.domain, NS, &["--topics", t], &["--topics", t])?;
        let opts = GraphOptions::new("graph_bench")
            .with_domain_id(Some(args.domain))
            .with_namespace(NS);
        (sim, ctl, opts, None)
    };
    if let Some(cpus) = &args.cpus {
        for p in [&sim, &ctl] {
            pin(p.pid(), cpus)?;
        }
    }
    let mut node = GraphNode::start(&opts)?;
    let set_genome = node.client_of(&topics::SET_GENOME)?;
    let start_trial = node.client_of(&topics::START_TRIAL)?;
    let genome = std::fs::read_to_string(format!(
        "{}/../snn_controller_node/network/tests/vectors/1-unipolar.genome.json",
        env!("CARGO_MANIFEST_DIR")
    ))?;
    let call_limit = Duration::from_secs(5);

    let ready = |what: &str| format!("{what} not reachable");
    smol::block_on(async {
        for _ in 0..120 {
            if within(
                Duration::from_millis(250),
                set_genome.wait_for_service(node.node()),
            )
            .await
            .is_some()
                && within(
                    Duration::from_millis(250),
                    start_trial.wait_for_service(node.node()),
                )
                .await
                .is_some()
            {
                return Ok(());
            }
        }
        Err(ready("the pair's services"))
    })?;

    let start = |seed: u64, trial_id: u32, mode: &str| -> Result<(), String> {
        smol::block_on(async {
            let req = SetGenomeRequest {
                genome_json: genome.clone(),
                synapse_type: "unipolar".into(),
                low_low: String::new(),
                reading: String::new(),
                for_trial: false,
                trial_id: 0,
            };
            let r = within(call_limit, set_genome.async_call_service(req))
                .await
                .ok_or("set_genome timed out")?
                .map_err(|e| format!("{e:?}"))?;
            if !r.accepted {
                return Err(r.message);
            }
            let req = StartTrialRequest {
                task: "tmaze".into(),
                seed,
                trial_id,
                mode: mode.into(),
                reading: String::new(),
                phases: String::new(),
                cutoff: String::new(),
            };
            let r = within(call_limit, start_trial.async_call_service(req))
                .await
                .ok_or("start_trial timed out")?
                .map_err(|e| format!("{e:?}"))?;
            if r.accepted {
                Ok(())
            } else {
                Err(r.message)
            }
        })
    };

    // Lock-step: steps per second, each trial from its start_trial call to its trial_end line.
    let (mut steps, mut seconds) = (0u64, 0.0f64);
    let pids = [
        sim.pid().to_string(),
        ctl.pid().to_string(),
        "self".to_string(),
    ];
    let cpu = || pids.iter().map(|p| cpu_s(p)).collect::<Option<Vec<f64>>>();
    let cpu0 = cpu();
    for k in 0..args.trials {
        let t0 = Instant::now();
        start(u64::from(k) + 1, k + 1, "lockstep")?;
        let end = line_with(&sim, "trial_end", Duration::from_secs(300), "trial_end")?;
        seconds += t0.elapsed().as_secs_f64();
        steps += end["steps"].as_u64().unwrap_or(0);
    }
    let cpu_used: Option<Vec<f64>> = cpu0
        .zip(cpu())
        .map(|(a, b)| a.iter().zip(&b).map(|(x, y)| y - x).collect());

    // Realtime: let one trial run for the given number of 64 ms steps.
    start(99, 1000, "realtime")?;
    std::thread::sleep(Duration::from_millis(64 * args.realtime_steps));
    sim.signal("TERM")?;
    let sim_summary = line_with(
        &sim,
        "summary",
        Duration::from_secs(10),
        "the sim's summary",
    )?;
    ctl.signal("TERM")?;
    let ctl_summary = line_with(
        &ctl,
        "summary",
        Duration::from_secs(10),
        "the controller's summary",
    )?;
    let report = serde_json::json!({
        "topics": t,
        "secure": args.secure,
        "cpus": args.cpus,
        "lockstep": {
            "trials": args.trials, "steps": steps, "seconds": seconds,
            "steps_per_s": steps as f64 / seconds,
            "cpu_s": cpu_used.as_ref().map(|c| serde_json::json!({"arena_sim": c[0], "snn_controller": c[1], "client": c[2]})),
            "steps_per_cpu_s": cpu_used.as_ref().map(|c| steps as f64 / c.iter().sum::<f64>()),
        },
        "realtime": sim_summary["realtime"],
        "rss_kib": {"arena_sim": sim_summary["rss_kib"], "snn_controller": ctl_summary["rss_kib"], "client": rss_kib()},
    });
    println!("{report}");
    Ok(())
}
