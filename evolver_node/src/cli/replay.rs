//! `evolver_node replay BAG`: check a recorded trial by re-running it (`--check`), drive a
//! fresh controller with its recorded sensor frames (`--drive`), draw its paths
//! (`--plot OUT.png|svg`), or play it onto the ROS 2 graph at its recorded timing
//! (`--publish [--rate X] [--topics a,b]`, as `ros2 bag play` does; `evolver_graph::play`),
//! or to a Foxglove viewer (`--foxglove [HOST:]PORT`: the bag's channels, schemas and CDR
//! bytes as they are stored, served by `graph_runtime::foxglove` once a client subscribes).
//! Without an action, `--check` is done.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::bail;
use clap::{ArgGroup, Args};
use evolver::reading::Reading;
use evolver_record::plot::plot_evaluation;
use evolver_record::replay::{check, drive, Outcome, RecordedEvaluation};

/// Arguments of `replay`.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("player").args(["publish", "foxglove"]).multiple(true)))]
pub struct ReplayArgs {
    /// The bag folder (or its .mcap file).
    pub bag: PathBuf,
    /// Re-run the recorded genome and seeds in process and compare every message.
    #[arg(long)]
    pub check: bool,
    /// Feed the recorded sensor frames to a fresh controller and compare its commands.
    #[arg(long)]
    pub drive: bool,
    /// Draw the arena and the path of each run and phase to this .png or .svg file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Publish the bag's messages onto the ROS 2 graph at their recorded timing (topics
    /// under --namespace; domain from --domain-id or ROS_DOMAIN_ID; loopback only unless
    /// the discovery options say otherwise).
    #[arg(long)]
    pub publish: bool,
    /// With --publish or --foxglove: play faster (2 = twice the recorded speed) or slower (0.5).
    #[arg(long, default_value_t = 1.0, requires = "player")]
    pub rate: f64,
    /// With --publish: only these topics, comma separated (e.g. `sensor_frame` to drive a
    /// live controller in frame mode, `ps0,ps2,ps5,ls0,ls2,ls5` in standard mode).
    #[arg(long, value_delimiter = ',', requires = "publish")]
    pub topics: Option<Vec<String>>,
    /// With --publish: seconds to wait after the publishers start, so that subscribers are
    /// discovered before the first message (volatile topics drop what nobody has matched).
    #[arg(long, default_value_t = 1.0, requires = "publish", value_parser = graph_runtime::cli::seconds_non_negative)]
    pub delay: f64,
    /// With --publish: also wait, at most this many seconds, until every topic played has a
    /// matched subscriber (else fail, naming the topics nobody subscribes to).
    #[arg(long, value_name = "SECONDS", requires = "publish")]
    pub wait_for_subscribers: Option<f64>,
    /// Graph options of --publish (domain id, discovery, service mapping).
    #[command(flatten)]
    pub graph: graph_runtime::cli::GraphArgs,
    /// With --publish: the namespace the topics are published under (`/w0` gives
    /// `/w0/sensor_frame`); the bag's own namespace is not used.
    #[arg(long, default_value = "/", requires = "publish")]
    pub namespace: String,
    /// The reading the bag must have been recorded under (`spec` or key=value changes, as
    /// elsewhere); --check and --drive run under the reading the bag's metadata names
    /// (`spec` for a bag that names none), and a different one given here is refused.
    #[arg(long)]
    pub reading: Option<Reading>,
    /// Play the bag to a Foxglove viewer at its recorded timing (after --publish, if both are
    /// given): waits until a client subscribes, plays every message, then exits.
    #[command(flatten)]
    pub foxglove: graph_runtime::cli::FoxgloveArgs,
}

/// Runs the requested actions; fails (exit code 1) when a comparison differs.
pub fn run(args: ReplayArgs) -> anyhow::Result<()> {
    let bag = RecordedEvaluation::load(&args.bag)?;
    if let Some(reading) = &args.reading {
        reading.check_same(
            &bag.info.reading,
            &format!("the bag {} (its trial metadata)", args.bag.display()),
        )?;
    }
    let check_it = args.check
        || (!args.drive
            && args.plot.is_none()
            && !args.publish
            && args.foxglove.foxglove.is_none());
    // a bad --foxglove address is refused before anything runs
    args.foxglove.address()?;
    let mut failed = false;
    let incomplete = if bag.complete {
        String::new()
    } else if bag.messages.is_empty() {
        "; the bag is incomplete and holds no message".to_string()
    } else {
        let last = bag.messages.iter().map(|(_, l, _)| *l).max().unwrap_or(0);
        let (run, step) = bag.run_step(last);
        format!(
            "; the bag is incomplete: compared with the re-run up to its last message (run {run} step {step})"
        )
    };
    let mut show = |what: &str, outcome: Outcome| {
        failed |= !matches!(outcome, Outcome::Identical { .. });
        super::say(format_args!("{what}: {outcome}{incomplete}"));
    };
    if check_it {
        show("check", check(&bag)?);
    }
    if args.drive {
        show("drive", drive(&bag)?);
    }
    if let Some(out) = &args.plot {
        plot_evaluation(&bag, out)?;
        super::say(format_args!("plot: wrote {}", out.display()));
    }
    if failed {
        bail!("the bag differs from its replay");
    }
    if args.publish {
        publish(&args, &bag)?;
    }
    if args.foxglove.foxglove.is_some() {
        foxglove(&args)?;
    }
    Ok(())
}

/// How long `--foxglove` waits after the first subscription before playing, so that a
/// client's other subscriptions (sent together) are in place for the first messages.
const FOXGLOVE_SETTLE: Duration = Duration::from_millis(500);

/// `--foxglove`: serves every channel of the bag with its stored schema, waits for a client to
/// subscribe, and plays the stored CDR bytes at their log times (divided by --rate).
fn foxglove(args: &ReplayArgs) -> anyhow::Result<()> {
    // a bad --rate is refused before the wait for a client
    evolver_graph::play::Pacer::start(0, args.rate)?;
    let reader = snn_bag::BagReader::open(&args.bag)?;
    let Some(sink) = args.foxglove.start("evolver_node replay", args.rate)? else {
        return Ok(());
    };
    let mut channels = std::collections::BTreeMap::new();
    for t in reader.topics() {
        let latched = snn_bag::yaml::offers_transient_local(&t.qos_yaml);
        let channel = sink.channel(
            &t.name,
            &t.ros_type,
            &t.schema_text,
            t.metadata.clone(),
            latched,
        )?;
        channels.insert(t.name, channel);
    }
    super::say(format_args!(
        "foxglove: {} channels; waiting for a client to subscribe",
        channels.len()
    ));
    let messages: Vec<snn_bag::BagMessage> = reader.messages()?.collect::<Result<_, _>>()?;
    sink.wait_for_subscriber(None);
    std::thread::sleep(FOXGLOVE_SETTLE);
    let first = messages.first().map_or(0, |m| m.log_time);
    let pacer = evolver_graph::play::Pacer::start(first, args.rate)?;
    let mut sent = 0u64;
    for m in &messages {
        pacer.wait_for(m.log_time);
        if let Some(channel) = channels.get(&m.topic) {
            channel.log_cdr(&m.data, m.log_time);
            sent += 1;
        }
    }
    std::thread::sleep(graph_runtime::foxglove::DRAIN);
    super::say(format_args!(
        "foxglove: {sent} messages in {:.1} s to {} client(s)",
        pacer.seconds(),
        sink.client_count()
    ));
    Ok(())
}

/// `--publish`: plays the bag onto the graph with a progress bar; prints what went out.
fn publish(args: &ReplayArgs, bag: &RecordedEvaluation) -> anyhow::Result<()> {
    let env = graph_runtime::EnvSettings::from_process()?;
    let opts = args.graph.apply(
        graph_runtime::GraphOptions::new("bag_player")
            .with_env(&env)
            .with_namespace(&args.namespace),
    );
    let mut node = graph_runtime::GraphNode::start(&opts)?;
    let bar = super::progress_bar(
        0,
        "{prefix} [{bar:30}] {pos}/{len} messages, {elapsed} elapsed, ETA {eta}",
    );
    bar.set_prefix("publish");
    let delay = Duration::from_secs_f64(args.delay);
    let wait = match args.wait_for_subscribers {
        Some(s) if s.is_finite() && s > 0.0 => Some(Duration::from_secs_f64(s)),
        Some(s) => anyhow::bail!("--wait-for-subscribers must be a number of seconds > 0, not {s}"),
        None => None,
    };
    let report = evolver_graph::play::play(
        &mut node,
        &bag.messages,
        args.topics.as_deref(),
        args.rate,
        delay,
        wait,
        |done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        },
    )?;
    bar.finish_and_clear();
    let total: u64 = report.published.values().sum();
    super::say(format_args!(
        "publish: {total} messages in {:.1} s on {} topics under {} ({})",
        report.seconds,
        report.published.len(),
        node.node().namespace(),
        report
            .published
            .iter()
            .map(|(t, n)| format!("{t} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    Ok(())
}
