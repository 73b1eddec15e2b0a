//! Architecture invariant (STYLE.md §1): the arena core is pure — no DDS, async runtime,
//! clock, file or controller crate is named in its sources.

#[test]
fn core_sources_name_no_io_clock_or_controller() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src");
    let forbidden = [
        "ros2_client",
        "rustdds",
        "smol",
        "std::time",
        "std::fs",
        "snn_controller_node",
        "println!",
    ];
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).expect("src dir") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            continue; // src/node/: the binary's ROS adapter, not the core
        }
        let text = std::fs::read_to_string(&path).expect("source");
        for word in forbidden {
            assert!(!text.contains(word), "{} names {word}", path.display());
        }
        checked += 1;
    }
    assert!(checked >= 8, "only {checked} files checked");
}
