//! MODEL.md §5–§7 over the ROS 2 graph (INTERFACES.md "lockstep"): a T-maze evaluation made by
//! `evolver_node trial --backend graph` through an `arena_sim` + `snn_controller` pair gives the
//! same JSON (fitness, steps, every run's result) as `evolver_node trial` in process, and the
//! simulator's final pose of every run equals the in-process path's last row bit for bit —
//! for each synapse type (spec vector genomes).
//!
//! Real processes, inside a loopback-only namespace (scripts/in-netns.sh); needs the workspace
//! binaries built (`cargo build --workspace --bins`; the release ones are used when present).

use graph_tests::graph::{evolver, line_with, pair, STARTUP};
use graph_tests::{domains, require_loopback_netns};

const DOMAIN: u16 = domains::LOCKSTEP;

fn vector(name: &str) -> String {
    format!(
        "{}/../snn_controller_node/network/tests/vectors/{name}",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// (x, y, heading) of the last path row of each run.
fn final_poses(csv: &str) -> Vec<[f64; 3]> {
    let mut last: Vec<(u32, [f64; 3])> = Vec::new();
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let run: u32 = f[1].parse().unwrap();
        let pose = [
            f[3].parse().unwrap(),
            f[4].parse().unwrap(),
            f[5].parse().unwrap(),
        ];
        match last.last_mut() {
            Some((r, p)) if *r == run => *p = pose,
            _ => last.push((run, pose)),
        }
    }
    last.into_iter().map(|(_, p)| p).collect()
}

#[test]
fn graph_trials_equal_in_process_trials_bit_for_bit_for_each_synapse_type() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let d = DOMAIN.to_string();
    // Only the lock-step topics (sensor_frame, wheel_cmd, trial_status): the answer is the same
    // with every topic (the bad-input and robot-peer tests run those), and 3× faster.
    let (sim, _ctl) = pair(
        DOMAIN,
        "/w0",
        &["--topics", "frame"],
        &["--topics", "frame"],
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("graph-lockstep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (genome, seed) in [
        ("1-unipolar.genome.json", "3"),
        ("2-bipolar.genome.json", "5"),
        ("3-constant.genome.json", "8"),
    ] {
        let g = vector(genome);
        let path = dir.join("path.csv").display().to_string();
        let local = evolver(&[
            "trial", "--task", "tmaze", "--genome", &g, "--seed", seed, "--path", &path,
        ]);
        let graph = evolver(&[
            "trial",
            "--backend",
            "graph",
            "--workers",
            "/w0",
            "--domain-id",
            &d,
            "--task",
            "tmaze",
            "--genome",
            &g,
            "--seed",
            seed,
        ]);
        assert_eq!(
            graph, local,
            "{genome}: the graph's evaluation differs from the in-process one"
        );
        let report: serde_json::Value = serde_json::from_str(&graph).unwrap();
        let runs = report["runs"].as_array().unwrap().len();
        let poses = final_poses(&std::fs::read_to_string(&path).unwrap());
        assert_eq!(poses.len(), runs);
        for (k, pose) in poses.iter().enumerate() {
            let end = line_with(&sim, "trial_end", STARTUP, "the sim's trial_end line").unwrap();
            let got = [
                end["x"].as_f64().unwrap(),
                end["y"].as_f64().unwrap(),
                end["heading"].as_f64().unwrap(),
            ];
            assert_eq!(
                got.map(f64::to_bits),
                pose.map(f64::to_bits),
                "{genome} run {k}: final pose {got:?} vs in process {pose:?}"
            );
            assert_eq!(end["steps"], report["runs"][k]["steps"]);
            assert_eq!(end["fitness"], report["runs"][k]["fitness"]);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
