//! What one lock-step round trip costs over the graph's reliable QoS, against a raw-UDP
//! ping-pong on the same CPUs in the same process (issue 30, part 4's measurement).
//!
//! A lock-step robot step is one round trip: the sim writes a `sensor_frame`, waits for the
//! controller's `wheel_cmd`, and only then goes on. Here two graph nodes of this process (two
//! participants, each with its own sockets and spinner, as the two node processes have) do
//! just that on the project's topics, `sensor_frame` and `wheel_cmd`, with the QoS the nodes use
//! (`GraphNode::publish_to`: reliable, volatile, keep-last 10, the lock-step writers' 2 ms
//! repair heartbeat), and nothing else: no network, no arena. The baseline sends the same CDR
//! bytes (a `SensorFrame`, answered by a `WheelCommand`, each encoded and decoded on the way)
//! between two `std::net::UdpSocket`s on 127.0.0.1. Rounds alternate UDP and DDS, so a drift of
//! the host's speed falls on both.
//!
//! ```text
//! cargo build --release -p graph_tests --example qos_rtt
//! scripts/in-netns.sh taskset -c 0 target/release/examples/qos_rtt --count 2000 --rounds 4
//! ```
//! Loopback only: it refuses to run outside a loopback-only network namespace. Bounded: each
//! round is `--count` round trips (default 2000), and a round trip not answered within 1 s, or a
//! run longer than `--seconds` (default 120), ends it with an error. Prints, per round and
//! transport, wall µs per round trip (mean, median, p99, how many took over 1 ms) and CPU µs of this process per round
//! trip (every thread: the DDS stacks' own threads too, which also run, idle, during a UDP
//! round), then one JSON line per round with the DDS / UDP ratios.

use std::net::UdpSocket;
use std::time::{Duration, Instant};

use futures::StreamExt;
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::require_loopback_netns;
use graph_tests::wait::within;
use snn_msgs::cdr::{from_cdr, to_cdr};
use snn_msgs::{topics, SensorFrame, WheelCommand};

const NS: &str = "/rtt";
/// The step number that tells the echo side to stop.
const STOP: u64 = u64::MAX;
/// Longest wait for one answer.
const ANSWER: Duration = Duration::from_secs(1);

struct Args {
    count: usize,
    rounds: u32,
    domain: u16,
    seconds: u64,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        count: 2000,
        rounds: 4,
        domain: graph_tests::domains::QOS_RTT,
        seconds: 120,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: std::num::ParseIntError| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--count" => a.count = value.parse().map_err(bad)?,
            "--rounds" => a.rounds = value.parse().map_err(bad)?,
            "--domain" => a.domain = value.parse().map_err(bad)?,
            "--seconds" => a.seconds = value.parse().map_err(bad)?,
            other => {
                return Err(format!(
                    "unknown option {other}: --count N --rounds N --domain D --seconds S"
                ))
            }
        }
    }
    Ok(a)
}

/// CPU time of this process so far, every thread summed, in µs (each task's
/// `/proc/self/task/<tid>/schedstat`, ns; a thread that ended in between is not counted).
fn process_cpu_us() -> f64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0.0;
    };
    let ns: u64 = tasks
        .flatten()
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|text| text.split_whitespace().next()?.parse::<u64>().ok())
        .sum();
    ns as f64 / 1e3
}

fn frame(step: u64) -> SensorFrame {
    SensorFrame {
        step,
        light: [0.25, 0.3, 0.2],
        ir: [0.0, 0.01, 0.0],
        ..Default::default()
    }
}

fn answer(step: u64) -> WheelCommand {
    WheelCommand {
        step,
        left: 5.0,
        right: 5.0,
        action: "forward".into(),
        ..Default::default()
    }
}

/// One transport's round: every round trip's wall time, and the process's CPU over them.
struct Round {
    trips: Vec<Duration>,
    cpu_us: f64,
}

impl Round {
    fn mean_us(&self) -> f64 {
        self.trips.iter().map(Duration::as_secs_f64).sum::<f64>() * 1e6 / self.trips.len() as f64
    }

    fn quantile_us(&self, q: f64) -> f64 {
        let mut t = self.trips.clone();
        t.sort();
        t[((t.len() - 1) as f64 * q).round() as usize].as_secs_f64() * 1e6
    }

    /// Round trips of more than 1 ms (a lost-and-repaired sample, or a wake-up that waited).
    fn over_1ms(&self) -> usize {
        self.trips
            .iter()
            .filter(|t| **t > Duration::from_millis(1))
            .count()
    }

    fn cpu_per_trip_us(&self) -> f64 {
        self.cpu_us / self.trips.len() as f64
    }
}

type Error = Box<dyn std::error::Error>;

/// `count` round trips over raw UDP on 127.0.0.1, the echo on its own thread.
fn udp_round(count: usize) -> Result<Round, Error> {
    let ping = UdpSocket::bind("127.0.0.1:0")?;
    let pong = UdpSocket::bind("127.0.0.1:0")?;
    ping.connect(pong.local_addr()?)?;
    ping.set_read_timeout(Some(ANSWER))?;
    pong.set_read_timeout(Some(ANSWER))?;
    let echo = std::thread::spawn(move || -> Result<(), String> {
        let mut buf = [0u8; 2048];
        loop {
            let (n, from) = pong
                .recv_from(&mut buf)
                .map_err(|e| format!("udp echo: {e}"))?;
            let f: SensorFrame = from_cdr(&buf[..n]).map_err(|e| e.to_string())?;
            if f.step == STOP {
                return Ok(());
            }
            let bytes = to_cdr(&answer(f.step)).map_err(|e| e.to_string())?;
            pong.send_to(&bytes, from).map_err(|e| e.to_string())?;
        }
    });
    let mut buf = [0u8; 2048];
    let mut trips = Vec::with_capacity(count);
    let cpu = process_cpu_us();
    for step in 0..count as u64 {
        let t = Instant::now();
        ping.send(&to_cdr(&frame(step))?)?;
        let n = ping.recv(&mut buf)?;
        let cmd: WheelCommand = from_cdr(&buf[..n])?;
        if cmd.step != step {
            return Err(format!("udp: answer to step {} for step {step}", cmd.step).into());
        }
        trips.push(t.elapsed());
    }
    let cpu_us = process_cpu_us() - cpu;
    ping.send(&to_cdr(&frame(STOP))?)?;
    echo.join().map_err(|_| "udp echo panicked")??;
    Ok(Round { trips, cpu_us })
}

/// The graph's two sides, started once and kept over every DDS round.
struct Graph {
    node: GraphNode,
    frames: ros2_client::Publisher<SensorFrame>,
    answers: ros2_client::Subscription<WheelCommand>,
    echo: Option<std::thread::JoinHandle<Result<(), String>>>,
}

fn options(name: &str, domain: u16) -> GraphOptions {
    GraphOptions::new(name)
        .with_domain_id(Some(domain))
        .with_namespace(NS)
}

impl Graph {
    /// The echo node (`sensor_frame` in, `wheel_cmd` out) on its own thread, and the ping node.
    fn start(domain: u16) -> Result<Graph, Error> {
        let (ready, started) = std::sync::mpsc::channel();
        let echo = std::thread::spawn(move || -> Result<(), String> {
            let e = |e: graph_runtime::GraphError| e.to_string();
            let mut node = GraphNode::start(&options("rtt_echo", domain)).map_err(e)?;
            let frames = node.subscribe_to(&topics::SENSOR_FRAME).map_err(e)?;
            let answers = node.publish_to(&topics::WHEEL_CMD).map_err(e)?;
            let _ = ready.send(());
            smol::block_on(async {
                let mut stream = Box::pin(frames.async_stream());
                while let Some(next) = stream.next().await {
                    let (f, _) = next.map_err(|e| format!("sensor_frame: {e:?}"))?;
                    if f.step == STOP {
                        return Ok(());
                    }
                    answers
                        .publish(answer(f.step))
                        .map_err(|e| format!("wheel_cmd: {e:?}"))?;
                }
                Ok(())
            })
        });
        started.recv().map_err(|_| "the echo node did not start")?;
        let mut node = GraphNode::start(&options("rtt_ping", domain))?;
        let frames = node.publish_to(&topics::SENSOR_FRAME)?;
        let answers = node.subscribe_to(&topics::WHEEL_CMD)?;
        Ok(Graph {
            node,
            frames,
            answers,
            echo: Some(echo),
        })
    }

    /// Frames written until one is answered (volatile writers drop what they wrote before the
    /// reader matched), at most 30 s.
    fn settle(&self) -> Result<(), Error> {
        let deadline = Instant::now() + Duration::from_secs(30);
        smol::block_on(async {
            let _ = within(
                Duration::from_secs(10),
                self.frames.wait_for_subscription(self.node.node()),
            )
            .await;
            let mut stream = Box::pin(self.answers.async_stream());
            loop {
                self.frames
                    .publish(frame(0))
                    .map_err(|e| format!("sensor_frame: {e:?}"))?;
                if let Some(Some(Ok(_))) = within(Duration::from_millis(200), stream.next()).await {
                    // Drain late answers to earlier settling frames.
                    while within(Duration::from_millis(100), stream.next())
                        .await
                        .is_some()
                    {}
                    return Ok(());
                }
                if Instant::now() > deadline {
                    return Err("wheel_cmd: no answer within 30 s".into());
                }
            }
        })
    }

    /// `count` lock-step round trips; steps numbered from `first` so no stale answer matches.
    fn round(&self, first: u64, count: usize) -> Result<Round, Error> {
        smol::block_on(async {
            let mut stream = Box::pin(self.answers.async_stream());
            let mut trips = Vec::with_capacity(count);
            let cpu = process_cpu_us();
            for step in first..first + count as u64 {
                let t = Instant::now();
                self.frames
                    .publish(frame(step))
                    .map_err(|e| format!("sensor_frame: {e:?}"))?;
                loop {
                    match within(ANSWER, stream.next()).await {
                        Some(Some(Ok((cmd, _)))) if cmd.step == step => break,
                        Some(Some(Ok(_))) => continue,
                        other => return Err(format!("wheel_cmd for step {step}: {other:?}").into()),
                    }
                }
                trips.push(t.elapsed());
            }
            Ok(Round {
                trips,
                cpu_us: process_cpu_us() - cpu,
            })
        })
    }

    fn stop(mut self) -> Result<(), Error> {
        self.frames
            .publish(frame(STOP))
            .map_err(|e| format!("sensor_frame: {e:?}"))?;
        if let Some(echo) = self.echo.take() {
            echo.join().map_err(|_| "the echo node panicked")??;
        }
        Ok(())
    }
}

fn main() -> Result<(), Error> {
    require_loopback_netns()?;
    let args = parse_args()?;
    let limit = Instant::now() + Duration::from_secs(args.seconds);
    let graph = Graph::start(args.domain)?;
    graph.settle()?;
    println!("| round | transport | round trips | wall µs mean | median | p99 | over 1 ms | CPU µs / round trip |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut first = 1u64;
    let mut lines = Vec::new();
    for round in 0..args.rounds {
        if Instant::now() > limit {
            return Err(format!("over --seconds {} after {round} rounds", args.seconds).into());
        }
        // Alternate which goes first.
        let (udp, dds) = if round % 2 == 0 {
            let u = udp_round(args.count)?;
            (u, graph.round(first, args.count)?)
        } else {
            let d = graph.round(first, args.count)?;
            (udp_round(args.count)?, d)
        };
        first += args.count as u64;
        for (name, r) in [("udp", &udp), ("dds", &dds)] {
            println!(
                "| {round} | {name} | {} | {:.1} | {:.1} | {:.1} | {} | {:.1} |",
                r.trips.len(),
                r.mean_us(),
                r.quantile_us(0.5),
                r.quantile_us(0.99),
                r.over_1ms(),
                r.cpu_per_trip_us()
            );
        }
        lines.push(serde_json::json!({
            "round": round,
            "count": args.count,
            "udp_mean_us": udp.mean_us(),
            "dds_mean_us": dds.mean_us(),
            "wall_ratio_mean": dds.mean_us() / udp.mean_us(),
            "wall_ratio_median": dds.quantile_us(0.5) / udp.quantile_us(0.5),
            "cpu_ratio": dds.cpu_per_trip_us() / udp.cpu_per_trip_us().max(1e-9),
        }));
    }
    graph.stop()?;
    for l in lines {
        println!("{l}");
    }
    Ok(())
}
