//! Issue 12, case (a): with DDS Security enforced (the project keystore of
//! `scripts/security/project_keystore.sh`, each node in its own enclave with only its own
//! topics and services), `evolver_node evolve --backend graph` over two secured worker pairs
//! (`/w0`, `/w1`) writes the same generations.csv, byte for byte, as the in-process run.
//!
//! Real processes inside a loopback-only namespace; needs the binaries built with the feature
//! `security` (`cargo build --release --bins --features graph_runtime/security`).
#![cfg(feature = "security")]

use std::path::Path;
use std::process::Command;

use graph_tests::graph::{assert_same_generations, bin, SMALL_EVOLVE};
use graph_tests::security::{secured_pair, Keystore};
use graph_tests::{domains, require_loopback_netns};

const DOMAIN: u16 = domains::SECURE_EVOLVE;

fn evolve(out: &Path, extra: &[&str], env: &[(&'static str, String)]) {
    let mut args = SMALL_EVOLVE.to_vec();
    let o = out.display().to_string();
    args.extend(["--out", o.as_str()]);
    args.extend(extra);
    let mut cmd = Command::new(bin("evolver_node").unwrap_or_else(|e| panic!("{e}")));
    cmd.args(&args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let status = cmd.status().expect("run evolver_node");
    assert!(status.success(), "evolver_node {args:?} failed");
}

#[test]
fn secured_graph_evolution_writes_the_same_generations_csv_as_in_process() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let ks = Keystore::project(DOMAIN, &["/w0", "/w1"]);
    let mut nodes = Vec::new();
    for ns in ["/w0", "/w1"] {
        nodes.push(
            secured_pair(
                &ks,
                DOMAIN,
                ns,
                &["--topics", "frame"],
                &["--topics", "frame"],
            )
            .unwrap(),
        );
    }
    let dir = std::env::temp_dir().join(format!("secure-evolve-{}", std::process::id()));
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    evolve(&local, &[], &[]);
    let d = DOMAIN.to_string();
    let t = std::time::Instant::now();
    evolve(
        &graph,
        &[
            "--backend",
            "graph",
            "--workers",
            "/w0,/w1",
            "--domain-id",
            &d,
            "--enclave",
            "/evolver",
        ],
        &ks.env(),
    );
    eprintln!("secured graph evolution took {:?}", t.elapsed());
    assert_same_generations(&local, &graph);
    let _ = std::fs::remove_dir_all(&dir);
}
