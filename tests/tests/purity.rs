//! Architecture invariant (ARCHITECTURE.md "Pure cores", STYLE.md practice 1): the model
//! libraries know nothing of DDS, async runtimes or clocks.
//!
//! Two checks: the dependency graph of each core library built without its binary's
//! features holds no DDS crate (`cargo tree`, offline), and the model modules' sources name
//! none of the forbidden crates or clock APIs.

use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// `cargo tree` of a package without default features: the crates it really links.
fn normal_dependencies(package: &str) -> String {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(workspace_root())
        .args([
            "tree",
            "--offline",
            "--locked",
            "-e",
            "normal",
            "--prefix",
            "none",
            "--no-default-features",
            "-p",
            package,
        ])
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree -p {package}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn core_libraries_link_no_dds_or_async_runtime() {
    for package in [
        "snn_controller_node",
        "arena_sim_node",
        "evolver_node",
        "snn_msgs",
        "snn_bag",
    ] {
        let tree = normal_dependencies(package);
        assert!(
            tree.lines().count() > 3,
            "{package}: suspiciously small tree:\n{tree}"
        );
        for crate_name in ["rustdds ", "ros2-client ", "smol ", "async-io ", "tokio "] {
            assert!(
                !tree.lines().any(|l| l.starts_with(crate_name)),
                "{package} without default features links {crate_name}:\n{tree}"
            );
        }
    }
}

#[test]
fn with_default_features_the_node_binaries_do_link_dds() {
    // The check above could pass vacuously if `cargo tree` ignored the flag; make sure it sees DDS where it is.
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(workspace_root())
        .args([
            "tree",
            "--offline",
            "--locked",
            "-e",
            "normal",
            "--prefix",
            "none",
            "-p",
            "arena_sim_node",
        ])
        .output()
        .expect("run cargo tree");
    assert!(String::from_utf8_lossy(&out.stdout)
        .lines()
        .any(|l| l.starts_with("rustdds ")));
}

#[test]
fn model_sources_name_no_dds_clock_or_files() {
    let root = workspace_root();
    let model_files = [
        "snn_controller_node/src/action.rs",
        "snn_controller_node/src/controller.rs",
        "snn_controller_node/src/messages.rs",
        "snn_controller_node/src/simulate.rs",
        "snn_controller_node/src/genome",
        "snn_controller_node/src/network",
        "evolver_node/src/seeds.rs",
        "evolver_node/src/mutation.rs",
        "evolver_node/src/runner.rs",
        "evolver_node/src/evaluator.rs",
        "evolver_node/src/ga.rs",
        "evolver_node/src/stats.rs",
        "evolver_node/src/recorder.rs",
        "evolver_node/src/ttest.rs",
    ];
    let forbidden = [
        "ros2_client",
        "rustdds",
        "smol",
        "std::time",
        "Instant::now",
        "SystemTime",
        "thread_rng",
    ];
    let mut checked = 0;
    for rel in model_files {
        let path = root.join(rel);
        let files: Vec<PathBuf> = if path.is_dir() {
            std::fs::read_dir(&path)
                .expect("dir")
                .map(|e| e.expect("entry").path())
                .collect()
        } else {
            vec![path]
        };
        for file in files {
            let text = std::fs::read_to_string(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            for word in forbidden {
                assert!(!text.contains(word), "{} names {word}", file.display());
            }
            checked += 1;
        }
    }
    assert!(checked >= 18, "only {checked} files checked");
}
