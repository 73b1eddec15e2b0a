//! Issue 12: under `ROS_SECURITY_STRATEGY=Enforce` a node whose keystore is missing or broken
//! refuses to start, with a message naming the file (or folder); under Permissive a missing
//! keystore only warns and the node runs unsecured, as rcl/rmw do. Checked for
//! `arena_sim_node`, `snn_controller_node run` and `evolver_node evolve --backend graph`,
//! against keystores made by the project's script and then damaged.
//!
//! Real processes inside a loopback-only namespace; needs the binaries built with the feature
//! `security`.
#![cfg(feature = "security")]

use std::process::Stdio;
use std::time::Duration;

use graph_tests::graph::{bin, graph_args, strings, STARTUP};
use graph_tests::security::{env_refs, Keystore};
use graph_tests::{domains, require_loopback_netns, Proc};

const DOMAIN: u16 = domains::SECURE_REFUSE;
const NS: &str = "/w0";

/// The node's command line for enclave `enclave` (`evolver_node` takes `--enclave`, the
/// nodes `--ros-args --enclave`).
fn command(name: &str, enclave: &str) -> Vec<String> {
    match name {
        "evolver_node" => strings(&[
            "evolve",
            "--task",
            "tmaze",
            "--synapse",
            "unipolar",
            "--population",
            "2",
            "--generations",
            "1",
            "--backend",
            "graph",
            "--workers",
            NS,
            "--domain-id",
            &DOMAIN.to_string(),
            "--reachable-s",
            "3",
            "--enclave",
            enclave,
            "--out",
            &std::env::temp_dir()
                .join(format!("secure-refuse-{}", std::process::id()))
                .display()
                .to_string(),
        ]),
        _ => {
            let mut args = if name == "snn_controller_node" {
                strings(&["run"])
            } else {
                Vec::new()
            };
            args.extend(graph_args(DOMAIN, NS));
            args.extend(strings(&["--enclave", enclave]));
            args
        }
    }
}

/// Starts `name` and expects it to exit with failure within the start-up limit; its stderr.
fn refused(name: &str, enclave: &str, env: &[(&'static str, String)]) -> String {
    let log = tempfile::NamedTempFile::new().unwrap();
    let mut p = Proc::spawn_with_stderr(
        name,
        &bin(name).unwrap(),
        &command(name, enclave),
        &env_refs(env),
        Stdio::from(log.reopen().unwrap()),
    )
    .unwrap();
    let status = p
        .wait(STARTUP)
        .unwrap_or_else(|e| panic!("{name} did not refuse to start: {e}"));
    let text = std::fs::read_to_string(log.path()).unwrap();
    assert!(!status.success(), "{name} exited successfully: {text}");
    text
}

#[test]
fn a_missing_or_broken_keystore_file_stops_each_node_under_enforce() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let ks = Keystore::project(DOMAIN, &[NS]);
    let nodes = [
        ("arena_sim_node", "/w0/arena_sim"),
        ("snn_controller_node", "/w0/snn_controller"),
        ("evolver_node", "/evolver"),
    ];

    // No keystore at all.
    let mut env = ks.env();
    env[2].1 = "/nonexistent/keystore".into();
    for (name, enclave) in nodes {
        let err = refused(name, enclave, &env);
        let dir = format!("/nonexistent/keystore/enclaves{enclave}");
        assert!(err.contains(&dir), "{name}: {err}");
        eprintln!("{name}, no keystore: {}", err.trim());
    }
    // An enclave that is not in the keystore.
    for (name, _) in nodes {
        let err = refused(name, "/w9/nobody", &ks.env());
        assert!(err.contains("enclaves/w9/nobody"), "{name}: {err}");
    }
    // Each node's own files damaged, one kind at a time.
    for (name, enclave) in nodes {
        let dir = ks.enclave_dir(enclave);
        let key = std::fs::read(dir.join("key.pem")).unwrap();
        std::fs::remove_file(dir.join("key.pem")).unwrap();
        let err = refused(name, enclave, &ks.env());
        assert!(
            err.contains("key.pem") && err.contains("missing"),
            "{name}: {err}"
        );
        eprintln!("{name}, key.pem removed: {}", err.trim());
        std::fs::write(dir.join("key.pem"), &key).unwrap();

        let cert = std::fs::read_to_string(dir.join("cert.pem")).unwrap();
        std::fs::write(dir.join("cert.pem"), &cert[..cert.len() / 3]).unwrap();
        let err = refused(name, enclave, &ks.env());
        assert!(err.contains("cert.pem"), "{name}: {err}");
        eprintln!("{name}, cert.pem truncated: {}", err.trim());
        std::fs::write(dir.join("cert.pem"), &cert).unwrap();

        // A permissions document edited after signing: the signature no longer verifies.
        let p7s = std::fs::read_to_string(dir.join("permissions.p7s")).unwrap();
        std::fs::write(
            dir.join("permissions.p7s"),
            p7s.replacen("<default>DENY</default>", "<default>ALLOW</default>", 1),
        )
        .unwrap();
        let err = refused(name, enclave, &ks.env());
        assert!(err.contains(&dir.display().to_string()), "{name}: {err}");
        eprintln!("{name}, permissions.p7s tampered: {}", err.trim());
        std::fs::write(dir.join("permissions.p7s"), &p7s).unwrap();
    }

    // Permissive: a missing keystore warns, and the node runs without security.
    let mut permissive = env.clone();
    permissive[1].1 = "Permissive".into();
    let log = tempfile::NamedTempFile::new().unwrap();
    let mut sim = Proc::spawn_with_stderr(
        "arena_sim_node",
        &bin("arena_sim_node").unwrap(),
        &command("arena_sim_node", "/w0/arena_sim"),
        &env_refs(&permissive),
        Stdio::from(log.reopen().unwrap()),
    )
    .unwrap();
    sim.json_line(STARTUP, "the Permissive node's ready line")
        .unwrap();
    let text = std::fs::read_to_string(log.path()).unwrap();
    assert!(text.contains("WITHOUT DDS security"), "{text}");
    sim.signal("TERM").unwrap();
    assert!(sim.wait(Duration::from_secs(10)).unwrap().success());
}
