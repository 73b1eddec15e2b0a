//! Starts and drops secured in-process participants again and again beside two secured peers
//! (the project keystore's `/w0/arena_sim` and `/w0/snn_controller` enclaves, with their
//! endpoints), as `security_intruder` starts its secured evolver: a stress of rustdds 0.15.1's
//! secured start-up and shutdown, which can deadlock (docs/model-notes/graph.md).
//!
//! `scripts/in-netns.sh target/release/examples/secured_starts [ROUNDS] [LIMIT_S] [--intruder]`
//! (feature `security`). Each round starts the `/evolver` enclave's participant, creates its
//! set_genome and start_trial clients and wheel_cmd reader, waits up to 2 s for the peers'
//! set_genome server (with `--intruder`, an unsecured participant with the same endpoints
//! starts and stops meanwhile), and drops it. A round that takes longer than LIMIT_S (default 30) prints
//! every thread's state and, with gdb installed, backtrace, and exits with status 2.
#![cfg_attr(not(feature = "security"), allow(unused))]

#[cfg(feature = "security")]
fn main() {
    use std::sync::mpsc;
    use std::time::{Duration, Instant};

    use graph_runtime::{GraphNode, GraphOptions};
    use graph_tests::security::Keystore;
    use graph_tests::wait::within;
    use snn_msgs::topics;

    let intruder = std::env::args().any(|a| a == "--intruder");
    let mut args = std::env::args().skip(1).filter(|a| a != "--intruder");
    let rounds: u32 = args.next().map_or(100, |a| a.parse().expect("ROUNDS"));
    let limit = Duration::from_secs(args.next().map_or(30, |a| a.parse().expect("LIMIT_S")));
    let domain = 121;
    let ks = Keystore::project(domain, &["/w0"]);
    let opts = |name: &str, enclave: &str| {
        let mut o = GraphOptions::new(name)
            .with_domain_id(Some(domain))
            .with_namespace("/w0");
        o.security = ks.options(enclave);
        o
    };
    let mut sim = GraphNode::start(&opts("arena_sim", "/w0/arena_sim")).unwrap();
    let _start_trial = sim.serve(&topics::START_TRIAL).unwrap();
    let _frames = sim.publish_to(&topics::SENSOR_FRAME).unwrap();
    let mut ctl = GraphNode::start(&opts("snn_controller", "/w0/snn_controller")).unwrap();
    let _set_genome = ctl.serve(&topics::SET_GENOME).unwrap();
    let _wheels = ctl.publish_to(&topics::WHEEL_CMD).unwrap();

    let mut worst = Duration::ZERO;
    let mut matched = 0;
    for round in 1..=rounds {
        let (tx, rx) = mpsc::channel();
        let o = opts("evolver", "/evolver");
        let t0 = Instant::now();
        std::thread::spawn(move || {
            let mut node = GraphNode::start(&o).unwrap();
            let started = t0.elapsed();
            let set_genome = node.client_of(&topics::SET_GENOME).unwrap();
            let _start_trial = node.client_of(&topics::START_TRIAL).unwrap();
            let _observed = node.subscribe_to(&topics::WHEEL_CMD).unwrap();
            // With --intruder: an unsecured participant on the same domain and namespace,
            // with endpoints on the same topics, started and dropped meanwhile (as
            // security_intruder's intruder).
            let intruder = intruder.then(|| {
                let mut n = GraphNode::start(
                    &GraphOptions::new("intruder")
                        .with_domain_id(Some(domain))
                        .with_namespace("/w0"),
                )
                .unwrap();
                let c = n.client_of(&topics::SET_GENOME).unwrap();
                let p = n.publish_to(&topics::SENSOR_FRAME).unwrap();
                (c, p, n)
            });
            let found = smol::block_on(within(
                Duration::from_secs(2),
                set_genome.wait_for_service(node.node()),
            ))
            .is_some();
            drop(intruder);
            let used = t0.elapsed();
            drop(set_genome);
            drop(node);
            let _ = tx.send((started, used, found, t0.elapsed()));
        });
        match rx.recv_timeout(limit) {
            Ok((started, used, found, all)) => {
                worst = worst.max(all);
                matched += u32::from(found);
                println!(
                    "round {round}: start {:.3} s, endpoints and match {:.3} s (matched: {found}), \
                     dropped at {:.3} s",
                    started.as_secs_f64(),
                    used.as_secs_f64(),
                    all.as_secs_f64()
                );
            }
            Err(_) => {
                println!("round {round}: not done after {} s", limit.as_secs());
                let pid = std::process::id();
                println!("threads: {}", graph_tests::thread_states(pid));
                if let Some(backtraces) = graph_tests::watchdog::gdb_backtraces(pid) {
                    println!("{backtraces}");
                }
                std::process::exit(2);
            }
        }
    }
    println!(
        "{rounds} rounds, {matched} matched the peers' set_genome within 2 s, worst {:.3} s",
        worst.as_secs_f64()
    );
}

#[cfg(not(feature = "security"))]
fn main() {
    eprintln!("built without the feature `security`: cargo build --example secured_starts --features graph_tests/security");
    std::process::exit(64);
}
