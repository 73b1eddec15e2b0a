//! Architecture invariant (ARCHITECTURE.md "Pure cores", STYLE.md practice 1): the pure
//! libraries know nothing of DDS, command lines, progress bars, log subscribers or clocks,
//! and the evolver's core draws nothing.
//!
//! Two checks, each over whole crates: the dependency graph of every pure library, built
//! without its binary's features, holds none of the forbidden crates (`cargo tree`, offline:
//! what the crate really links, not what a file list says), and no source file of a pure
//! library (all of its `src/` but the files of its binary target) names a clock API.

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

/// A pure library: its package name, the crates it may not link beyond
/// [`NEVER_IN_A_PURE_CRATE`], and its folder.
struct PureCrate {
    package: &'static str,
    also_forbidden: &'static [&'static str],
    folder: &'static str,
}

/// Every pure library of the workspace. `evolver` draws no plot and writes no bag: plotting
/// and bags are `evolver_record`'s and `evolver_report`'s reason to change.
const PURE_CRATES: [PureCrate; 7] = [
    PureCrate {
        package: "snn_controller_node",
        also_forbidden: &[],
        folder: "snn_controller_node",
    },
    PureCrate {
        package: "arena_sim_node",
        also_forbidden: &[],
        folder: "arena_sim_node",
    },
    PureCrate {
        package: "evolver",
        also_forbidden: &["plotters", "snn_bag", "mcap"],
        folder: "evolver",
    },
    PureCrate {
        package: "evolver_record",
        also_forbidden: &[],
        folder: "evolver_record",
    },
    PureCrate {
        package: "evolver_report",
        also_forbidden: &["snn_bag", "mcap"],
        folder: "evolver_report",
    },
    PureCrate {
        package: "snn_bag",
        also_forbidden: &["plotters"],
        folder: "snn_bag",
    },
    PureCrate {
        package: "snn_msgs",
        also_forbidden: &["plotters"],
        folder: "msgs",
    },
];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

/// `cargo tree -e normal` of a package, with extra arguments (`--no-default-features`): the
/// crates it really links, one per line (`name vX.Y.Z …`).
fn cargo_tree(package: &str, extra: &[&str]) -> String {
    let manifest = workspace_root().join("Cargo.toml");
    let out = Command::new(env!("CARGO"))
        .arg("tree")
        .arg("--manifest-path")
        .arg(&manifest)
        .args([
            "--offline",
            "--locked",
            "-e",
            "normal",
            "--prefix",
            "none",
            "-p",
            package,
        ])
        .args(extra)
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree -p {package}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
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
    let node = cargo_tree("arena_sim_node", &[]);
    assert_eq!(offending(&node, ["rustdds", "clap"]), ["rustdds", "clap"]);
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

/// The files of a crate's binary target: `src/main.rs` and the modules it declares
/// (`mod cli;` is `src/cli.rs` or `src/cli/`). The rest of `src/` is the library.
fn binary_files(src: &Path) -> Vec<PathBuf> {
    let main = src.join("main.rs");
    let Ok(text) = std::fs::read_to_string(&main) else {
        return Vec::new();
    };
    let mut files = vec![main];
    for line in text.lines() {
        let line = line.trim();
        if let Some(name) = line.strip_prefix("mod ").and_then(|l| l.strip_suffix(';')) {
            files.push(src.join(format!("{name}.rs")));
            files.push(src.join(name));
        }
    }
    files
}

#[test]
fn pure_library_sources_name_no_clock() {
    let forbidden = ["std::time", "Instant::now", "SystemTime", "thread_rng"];
    let root = workspace_root();
    let mut checked = 0;
    for krate in &PURE_CRATES {
        let src = root.join(krate.folder).join("src");
        let binary = binary_files(&src);
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        for file in files {
            if binary.iter().any(|b| file.starts_with(b)) {
                continue;
            }
            let text = std::fs::read_to_string(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            for word in forbidden {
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
