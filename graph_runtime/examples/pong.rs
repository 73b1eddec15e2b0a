//! The answering half of the graph spike.
//!
//! Echo mode (default): echoes every Twist from `cmd_vel` on `cmd_vel_echo` and serves
//! `pong/trigger` (std_srvs/Trigger, Enhanced mapping unless `--service-mapping cyclone`).
//! Relay mode (`--relay`, the stand-in for a standard-mode controller facing a robot): answers
//! every `ps0` sensor_msgs/Range with a `cmd_vel` Twist (linear.x = range,
//! angular.z = header.stamp.sec), which the Python Cyclone DDS peer checks.
//!
//! Prints `{"ready": ...}` once its endpoints exist, and a summary line when SIGINT/SIGTERM ends it.
//!
//! `cargo run -p graph_runtime --example pong -- --domain-id 7 --ros-args -r __ns:=/w0`

mod common;

use anyhow::anyhow;
use clap::Parser;
use common::{GraphArgs, TriggerResponse, Twist, Vector3, CMD_VEL_ECHO, PONG_TRIGGER};
use futures::{FutureExt, StreamExt};
use graph_runtime::snn_msgs::topics;
use graph_runtime::{GraphNode, Shutdown};

#[derive(Debug, Parser)]
struct Cli {
    #[command(flatten)]
    graph: GraphArgs,
    /// Relay ps0 Range → cmd_vel Twist instead of echoing.
    #[arg(long)]
    relay: bool,
}

/// What the loops react to (no logic in the stream closures).
enum Event<M> {
    Message(M),
    Trigger(ros2_client::service::RmwRequestId),
    Shutdown,
}

fn main() -> anyhow::Result<()> {
    common::init_logging();
    let shutdown = Shutdown::on_signals()?;
    let (cli, opts) = common::parse_cli::<Cli>("pong", |c| &c.graph)?;
    let mut node = GraphNode::start(&opts)?;
    let summary = if cli.relay {
        relay(&mut node, &shutdown)?
    } else {
        echo(&mut node, &shutdown)?
    };
    println!("{summary}");
    Ok(())
}

fn ready(node: &GraphNode) {
    println!(
        "{}",
        serde_json::json!({"ready": node.node().fully_qualified_name(), "domain_id": node.context().domain_id()})
    );
}

fn echo(node: &mut GraphNode, shutdown: &Shutdown) -> anyhow::Result<serde_json::Value> {
    let twist_in = node.subscribe_to(&topics::CMD_VEL)?;
    let twist_out = node.publish_to(&CMD_VEL_ECHO)?;
    let server = node.serve(&PONG_TRIGGER)?;
    ready(node);
    let (mut echoed, mut calls) = (0u64, 0u64);
    smol::block_on(async {
        let mut twists = Box::pin(twist_in.async_stream());
        let mut requests = Box::pin(server.receive_request_stream());
        let mut stop = Box::pin(shutdown.wait().fuse());
        loop {
            let event = futures::select! {
                t = twists.select_next_some() => match t {
                    Ok((twist, _info)) => Event::Message(twist),
                    Err(e) => { tracing::warn!(error = ?e, "bad Twist"); continue }
                },
                q = requests.select_next_some() => match q {
                    Ok((id, _req)) => Event::Trigger(id),
                    Err(e) => { tracing::warn!(error = ?e, "bad Trigger request"); continue }
                },
                () = stop => Event::Shutdown,
            };
            match event {
                Event::Message(twist) => {
                    twist_out
                        .async_publish(twist)
                        .await
                        .map_err(|e| anyhow!("echo: {e:?}"))?;
                    echoed += 1;
                }
                Event::Trigger(id) => {
                    calls += 1;
                    let response = TriggerResponse {
                        success: true,
                        message: format!("pong {calls}"),
                    };
                    server
                        .async_send_response(id, response)
                        .await
                        .map_err(|e| anyhow!("reply: {e:?}"))?;
                }
                Event::Shutdown => break,
            }
        }
        anyhow::Ok(())
    })?;
    Ok(serde_json::json!({"echoed": echoed, "calls": calls, "rss_kib": common::rss_kib()}))
}

fn relay(node: &mut GraphNode, shutdown: &Shutdown) -> anyhow::Result<serde_json::Value> {
    let range_in = node.subscribe_to(&topics::PS0)?;
    let twist_out = node.publish_to(&topics::CMD_VEL)?;
    ready(node);
    let mut relayed = 0u64;
    smol::block_on(async {
        let mut ranges = Box::pin(range_in.async_stream());
        let mut stop = Box::pin(shutdown.wait().fuse());
        loop {
            let event = futures::select! {
                r = ranges.select_next_some() => match r {
                    Ok((range, _info)) => Event::Message(range),
                    Err(e) => { tracing::warn!(error = ?e, "bad Range"); continue }
                },
                () = stop => Event::Shutdown,
            };
            match event {
                Event::Message(range) => {
                    let answer = Twist {
                        linear: Vector3 {
                            x: f64::from(range.range),
                            ..Vector3::default()
                        },
                        angular: Vector3 {
                            z: f64::from(range.header.stamp.sec),
                            ..Vector3::default()
                        },
                    };
                    twist_out
                        .async_publish(answer)
                        .await
                        .map_err(|e| anyhow!("relay: {e:?}"))?;
                    relayed += 1;
                }
                Event::Trigger(_) => {}
                Event::Shutdown => break,
            }
        }
        anyhow::Ok(())
    })?;
    Ok(serde_json::json!({"relayed": relayed}))
}
