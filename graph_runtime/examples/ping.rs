//! The asking half of the graph spike, talking to `pong` in another process.
//!
//! `check` (default): measures discovery, sends `--count` Twists on `cmd_vel` one by one and
//! checks each comes back unchanged on `cmd_vel_echo`, calls `pong/trigger` three times, prints
//! one JSON line and exits 0 only if everything matched.
//! `--bench`: prints figures instead: lock-step round trips (publish k, wait for echo k, as the
//! simulator's lockstep mode will), pipelined throughput with a window, service round trips.
//!
//! `cargo run --release -p graph_runtime --example ping -- --domain-id 7 --bench --count 5000`

mod common;

use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context as _};
use clap::Parser;
use common::{
    percentile, GraphArgs, TriggerRequest, TriggerResponse, Twist, Vector3, CMD_VEL_ECHO,
    PONG_TRIGGER,
};
use futures::FutureExt;
use graph_runtime::snn_msgs::topics;
use graph_runtime::{qos, GraphNode};
use ros2_client::{Client, Publisher, Subscription};

#[derive(Debug, Parser)]
struct Cli {
    #[command(flatten)]
    graph: GraphArgs,
    /// Twists to exchange.
    #[arg(long, default_value_t = 20)]
    count: u64,
    /// Print benchmark figures instead of checking.
    #[arg(long)]
    bench: bool,
    /// Messages in flight in the pipelined benchmark.
    #[arg(long, default_value_t = 8)]
    window: u64,
    /// Give up (exit 2) if any one wait takes longer than this.
    #[arg(long, default_value_t = 20.0)]
    timeout_s: f64,
}

// Field order is drop order: endpoints before the node that owns their participant.
struct Link {
    out: Publisher<Twist>,
    back: Subscription<Twist>,
    trigger: Client<TriggerRequest, TriggerResponse>,
    timeout: Duration,
    node: GraphNode,
}

fn twist(seq: u64) -> Twist {
    Twist {
        linear: Vector3 {
            x: 0.5,
            y: seq as f64,
            z: 0.0,
        },
        angular: Vector3 {
            x: 0.0,
            y: 0.0,
            z: -1.25,
        },
    }
}

impl Link {
    async fn within<T>(
        &self,
        what: &str,
        fut: impl std::future::Future<Output = T>,
    ) -> anyhow::Result<T> {
        futures::select! {
            v = fut.fuse() => Ok(v),
            _ = smol::Timer::after(self.timeout).fuse() => bail!("timed out after {:?} waiting for {what}", self.timeout),
        }
    }

    async fn echo(&self) -> anyhow::Result<Twist> {
        let (t, _) = self
            .within("an echo", self.back.async_take())
            .await?
            .map_err(|e| anyhow!("reading echo: {e:?}"))?;
        Ok(t)
    }

    async fn round_trip(&self, seq: u64) -> anyhow::Result<Twist> {
        self.out
            .async_publish(twist(seq))
            .await
            .map_err(|e| anyhow!("publish: {e:?}"))?;
        self.echo().await
    }

    async fn call(&self) -> anyhow::Result<TriggerResponse> {
        self.within(
            "a Trigger response",
            self.trigger.async_call_service(TriggerRequest::default()),
        )
        .await?
        .map_err(|e| anyhow!("service call: {e:?}"))
    }
}

fn main() -> anyhow::Result<()> {
    common::init_logging();
    let (cli, opts) = common::parse_cli::<Cli>("ping", |c| &c.graph)?;
    let started = Instant::now();
    let mut node = GraphNode::start(&opts)?;
    let out = node.publish_to(&topics::CMD_VEL)?;
    let back = node.subscribe_to(&CMD_VEL_ECHO)?;
    let trigger = node.client_of(&PONG_TRIGGER)?;
    let link = Link {
        node,
        out,
        back,
        trigger,
        timeout: Duration::from_secs_f64(cli.timeout_s),
    };
    let result = smol::block_on(run(&cli, &link, started));
    match result {
        Ok(()) => Ok(()),
        Err(e) => {
            eprintln!("ping: {e:#}");
            std::process::exit(2)
        }
    }
}

async fn run(cli: &Cli, link: &Link, started: Instant) -> anyhow::Result<()> {
    let node = link.node.node();
    link.within(
        "pong's cmd_vel subscription",
        link.out.wait_for_subscription(node),
    )
    .await?;
    link.within(
        "pong's cmd_vel_echo publisher",
        link.back.wait_for_publisher(node),
    )
    .await?;
    let topics_ms = started.elapsed().as_secs_f64() * 1e3;
    link.within(
        "the pong/trigger service",
        link.trigger.wait_for_service(node),
    )
    .await?;
    let service_ms = started.elapsed().as_secs_f64() * 1e3;
    // Both directions are matched on our side; the first round trip shows they are on pong's too.
    let first = link.round_trip(0).await.context("first round trip")?;
    let first_ms = started.elapsed().as_secs_f64() * 1e3;
    if first != twist(0) {
        bail!("first echo differs: sent {:?}, got {first:?}", twist(0));
    }
    if cli.bench {
        return bench(cli, link, topics_ms, service_ms, first_ms).await;
    }
    let mut mismatches = 0u64;
    for seq in 1..=cli.count {
        if link.round_trip(seq).await? != twist(seq) {
            mismatches += 1;
        }
    }
    let mut messages = Vec::new();
    for _ in 0..3 {
        let r = link.call().await?;
        if !r.success {
            bail!("trigger refused: {}", r.message);
        }
        messages.push(r.message);
    }
    println!(
        "{}",
        serde_json::json!({"topics_matched_ms": topics_ms, "service_matched_ms": service_ms,
            "first_echo_ms": first_ms, "echoed": cli.count - mismatches, "mismatches": mismatches,
            "service": messages, "domain_id": link.node.context().domain_id()})
    );
    if mismatches > 0 {
        bail!("{mismatches} echoes differed from what was sent");
    }
    Ok(())
}

async fn bench(
    cli: &Cli,
    link: &Link,
    topics_ms: f64,
    service_ms: f64,
    first_ms: f64,
) -> anyhow::Result<()> {
    let n = cli.count.max(1);
    // Lock-step: one message in flight.
    let mut rtt = Vec::with_capacity(n as usize);
    let t0 = Instant::now();
    for seq in 1..=n {
        let t = Instant::now();
        let back = link.round_trip(seq).await?;
        if back.linear.y != seq as f64 {
            bail!(
                "lock-step echo out of order: sent {seq}, got {}",
                back.linear.y
            );
        }
        rtt.push(t.elapsed().as_secs_f64() * 1e6);
    }
    let lockstep_per_s = n as f64 / t0.elapsed().as_secs_f64();
    rtt.sort_by(f64::total_cmp);
    // Pipelined: up to `window` messages in flight (below keep-last 10, so none is overwritten).
    let window = cli.window.clamp(1, qos::DEFAULT_DEPTH as u64 - 1);
    let t1 = Instant::now();
    let (mut sent, mut got) = (0u64, 0u64);
    while got < n {
        while sent < n && sent - got < window {
            sent += 1;
            link.out
                .async_publish(twist(sent))
                .await
                .map_err(|e| anyhow!("publish: {e:?}"))?;
        }
        let back = link.echo().await?;
        got += 1;
        if back.linear.y != got as f64 {
            bail!(
                "pipelined echo out of order: expected {got}, got {}",
                back.linear.y
            );
        }
    }
    let pipelined_per_s = n as f64 / t1.elapsed().as_secs_f64();
    // Services.
    let calls = (n / 10).clamp(10, 2000);
    let mut srv = Vec::with_capacity(calls as usize);
    for _ in 0..calls {
        let t = Instant::now();
        link.call().await?;
        srv.push(t.elapsed().as_secs_f64() * 1e6);
    }
    srv.sort_by(f64::total_cmp);
    println!(
        "{}",
        serde_json::json!({
            "topics_matched_ms": topics_ms, "service_matched_ms": service_ms, "first_echo_ms": first_ms,
            "messages": n,
            "lockstep_round_trips_per_s": lockstep_per_s,
            "lockstep_rtt_us": {"p50": percentile(&rtt, 50.0), "p99": percentile(&rtt, 99.0), "max": rtt[rtt.len() - 1]},
            "pipelined_window": window, "pipelined_messages_per_s": pipelined_per_s,
            "service_calls": calls,
            "service_rtt_us": {"p50": percentile(&srv, 50.0), "p99": percentile(&srv, 99.0), "max": srv[srv.len() - 1]},
            "ping_rss_kib": common::rss_kib(),
        })
    );
    Ok(())
}
