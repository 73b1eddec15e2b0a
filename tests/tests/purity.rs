//! Architecture invariant (ARCHITECTURE.md "Pure cores", STYLE.md practice 1): the pure
//! libraries know nothing of DDS, command lines, progress bars, log subscribers or clocks,
//! and the evolver's core draws nothing.
//!
//! Purity is a crate boundary: a pure crate is a library and nothing else (no binary target
//! beside it, `cargo metadata`), so every check is over the whole crate. Its dependency graph
//! holds none of the forbidden crates (`cargo tree`, offline: what the crate really links,
//! not what a file list says), and none of its source files names a clock API; the two models
//! (the network, the arena) also name no file API and print nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Crates no pure library may link: DDS, async runtimes, and what only a binary needs.
const NEVER_IN_A_PURE_CRATE: [&str; 9] = [
    "rustdds",
    "ros2-client",
    "smol",
    "async-io",
    "tokio",
    "clap",
    "indicatif",
    "signal-hook",
    "tracing-subscriber",
];

/// Words no source file of a pure library names: clock APIs and the global RNG.
const CLOCK_WORDS: [&str; 4] = ["std::time", "Instant::now", "SystemTime", "thread_rng"];

/// Words the two models' sources name neither: they read and write no file and print nothing.
const MODEL_WORDS: [&str; 2] = ["std::fs", "println!"];

/// A pure library: its package name, the crates it may not link beyond
/// [`NEVER_IN_A_PURE_CRATE`], the words its sources may not name beyond [`CLOCK_WORDS`],
/// and its folder.
struct PureCrate {
    package: &'static str,
    also_forbidden: &'static [&'static str],
    also_unnamed: &'static [&'static str],
    folder: &'static str,
}

/// Every pure library of the workspace. The network and the arena know nothing of each
/// other (the wheels come into the arena as numbers, the sensors into the network as
/// numbers). `evolver` draws no plot and writes no bag: plotting and bags are
/// `evolver_record`'s and `evolver_report`'s reason to change.
const PURE_CRATES: [PureCrate; 7] = [
    PureCrate {
        package: "snn_network",
        also_forbidden: &["snn_arena"],
        also_unnamed: &MODEL_WORDS,
        folder: "snn_controller_node/network",
    },
    PureCrate {
        package: "snn_arena",
        also_forbidden: &["snn_network"],
        also_unnamed: &MODEL_WORDS,
        folder: "arena_sim_node/arena",
    },
    PureCrate {
        package: "evolver",
        also_forbidden: &["plotters", "snn_bag", "mcap"],
        also_unnamed: &[],
        folder: "evolver",
    },
    PureCrate {
        package: "evolver_record",
        also_forbidden: &[],
        also_unnamed: &[],
        folder: "evolver_record",
    },
    PureCrate {
        package: "evolver_report",
        also_forbidden: &["snn_bag", "mcap"],
        also_unnamed: &[],
        folder: "evolver_report",
    },
    PureCrate {
        package: "snn_bag",
        also_forbidden: &["plotters"],
        also_unnamed: &[],
        folder: "snn_bag",
    },
    PureCrate {
        package: "snn_msgs",
        also_forbidden: &["plotters"],
        also_unnamed: &[],
        folder: "msgs",
    },
];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// The standard output of `cargo <command> --manifest-path <workspace> --offline --locked
/// <args>`, which must succeed.
fn cargo(command: &str, args: &[&str]) -> String {
    let manifest = workspace_root().join("Cargo.toml");
    let out = Command::new(env!("CARGO"))
        .arg(command)
        .arg("--manifest-path")
        .arg(&manifest)
        .args(["--offline", "--locked"])
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("run cargo {command}: {e}"));
    assert!(
        out.status.success(),
        "cargo {command} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

/// `cargo tree -e normal` of a package, with extra arguments (`--no-default-features`): the
/// crates it really links, one per line (`name vX.Y.Z …`).
fn cargo_tree(package: &str, extra: &[&str]) -> String {
    let mut args = vec!["-e", "normal", "--prefix", "none", "-p", package];
    args.extend_from_slice(extra);
    cargo("tree", &args)
}

/// The forbidden crates `tree` links: every line that names one of `forbidden`.
fn offending<'a>(tree: &str, forbidden: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let names: Vec<&str> = tree
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let mut found: Vec<String> = forbidden
        .into_iter()
        .filter(|f| names.contains(f))
        .map(str::to_string)
        .collect();
    found.dedup();
    found
}

#[test]
fn pure_libraries_link_no_dds_cli_or_binary_only_crate() {
    let mut failures = Vec::new();
    for krate in &PURE_CRATES {
        let tree = cargo_tree(krate.package, &["--no-default-features"]);
        assert!(
            tree.lines().count() > 3,
            "{}: suspiciously small tree:\n{tree}",
            krate.package
        );
        let forbidden = NEVER_IN_A_PURE_CRATE
            .iter()
            .chain(krate.also_forbidden)
            .copied();
        for dependency in offending(&tree, forbidden) {
            failures.push(format!("{} links {dependency}", krate.package));
        }
    }
    assert!(
        failures.is_empty(),
        "pure crates with forbidden dependencies: {failures:?}"
    );
}

#[test]
fn the_check_sees_what_the_binaries_link() {
    // The check above could pass vacuously if `cargo tree` ignored the flag or the names:
    // the binaries' trees must show DDS, clap and plotting where they are.
    for node in ["arena_sim_node", "snn_controller_node"] {
        let tree = cargo_tree(node, &[]);
        assert_eq!(
            offending(&tree, ["rustdds", "clap"]),
            ["rustdds", "clap"],
            "{node}"
        );
    }
    let evolver = cargo_tree("evolver_node", &[]);
    assert_eq!(
        offending(
            &evolver,
            ["rustdds", "clap", "indicatif", "plotters", "evolver"]
        ),
        ["rustdds", "clap", "indicatif", "plotters", "evolver"]
    );
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, into: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            rust_files(&path, into);
        } else if path.extension().is_some_and(|e| e == "rs") {
            into.push(path);
        }
    }
}

/// The kinds of the targets of `package` beside its tests, benches and examples
/// (`cargo metadata`, offline): `["lib"]` for a pure library.
fn target_kinds(package: &str) -> Vec<String> {
    let out = cargo("metadata", &["--no-deps", "--format-version", "1"]);
    let metadata: serde_json::Value = serde_json::from_str(&out).expect("metadata JSON");
    let packages = metadata["packages"].as_array().expect("packages");
    let found = packages
        .iter()
        .find(|p| p["name"] == package)
        .unwrap_or_else(|| panic!("{package} is not a workspace package"));
    let mut kinds: Vec<String> = found["targets"]
        .as_array()
        .expect("targets")
        .iter()
        .flat_map(|t| t["kind"].as_array().expect("kind").iter())
        .filter_map(|k| k.as_str())
        .filter(|k| !matches!(*k, "test" | "bench" | "example" | "custom-build"))
        .map(str::to_string)
        .collect();
    kinds.sort();
    kinds.dedup();
    kinds
}

#[test]
fn pure_crates_are_libraries_only() {
    // A binary beside a pure library would be a second crate in the same folder whose files
    // the scan below would have to tell apart; the nodes' binaries are crates of their own.
    for krate in &PURE_CRATES {
        assert_eq!(target_kinds(krate.package), ["lib"], "{}", krate.package);
    }
    assert_eq!(target_kinds("arena_sim_node"), ["bin"]);
    assert_eq!(target_kinds("snn_controller_node"), ["bin"]);
}

#[test]
fn pure_library_sources_name_no_clock() {
    let root = workspace_root();
    let mut checked = 0;
    for krate in &PURE_CRATES {
        let mut files = Vec::new();
        rust_files(&root.join(krate.folder).join("src"), &mut files);
        assert!(!files.is_empty(), "{}: no sources", krate.package);
        for file in files {
            let text = std::fs::read_to_string(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            for word in CLOCK_WORDS.iter().chain(krate.also_unnamed) {
                assert!(
                    !text.contains(word),
                    "{}: {} names {word}",
                    krate.package,
                    file.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 70, "only {checked} files checked");
}
