//! A worker pair on "another host": `evolver_node evolve --backend graph --discovery subnet`
//! in one network namespace drives an `arena_sim` + `snn_controller` pair in a second one,
//! the two joined by a veth pair with link-local addresses (169.254.200.1/30 and .2), and
//! writes the same generations.csv as the in-process run (population 10, 3 generations,
//! T-maze): DDS discovery and every message cross the link as they would between hosts.
//!
//! Both namespaces are this test's own: each is held by an `unshare -n sleep` child, the veth
//! pair is created inside the first with its peer end placed straight into the second, and
//! everything vanishes with the two children. The test's own (loopback-only) namespace never
//! holds an interface besides lo, and nothing has a route off the machine. Needs root, like
//! every DDS test (scripts/in-netns.sh).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use graph_tests::graph::{assert_same_generations, bin, SMALL_EVOLVE, STARTUP};
use graph_tests::{domains, require_loopback_netns, Proc};

const DOMAIN: u16 = domains::OTHER_HOST;

/// A process that holds a fresh network namespace while it lives (SIGKILL on drop).
struct Namespace {
    holder: Child,
}

impl Namespace {
    fn new() -> Namespace {
        let holder = Command::new("unshare")
            .args(["--net", "--", "sleep", "600"])
            .stdin(Stdio::null())
            .spawn()
            .expect("unshare --net (needs root)");
        let ns = Namespace { holder };
        // Wait until unshare has moved into its new namespace.
        let own = std::fs::read_link("/proc/self/ns/net").unwrap();
        let deadline = Instant::now() + Duration::from_secs(10);
        while std::fs::read_link(ns.path()).ok().is_none_or(|l| l == own) {
            assert!(Instant::now() < deadline, "unshare made no namespace");
            std::thread::sleep(Duration::from_millis(10));
        }
        ns
    }

    fn pid(&self) -> u32 {
        self.holder.id()
    }

    fn path(&self) -> PathBuf {
        PathBuf::from(format!("/proc/{}/ns/net", self.pid()))
    }

    /// `nsenter --net=<this> program args…` as a command.
    fn command(&self, program: &Path, args: &[&str]) -> Command {
        let mut cmd = Command::new("nsenter");
        cmd.arg(format!("--net={}", self.path().display()))
            .arg("--")
            .arg(program)
            .args(args);
        cmd
    }

    /// Runs `ip args…` in this namespace; panics when it fails.
    fn ip(&self, args: &[&str]) {
        let status = self
            .command(Path::new("ip"), args)
            .status()
            .expect("run ip");
        assert!(status.success(), "ip {args:?} failed");
    }

    /// Bytes received and sent by `interface`, from this namespace's /proc/<pid>/net/dev.
    fn counters(&self, interface: &str) -> (u64, u64) {
        let text = std::fs::read_to_string(format!("/proc/{}/net/dev", self.pid())).unwrap();
        let line = text
            .lines()
            .find_map(|l| l.trim().strip_prefix(&format!("{interface}:")))
            .unwrap_or_else(|| panic!("no {interface} in {text}"));
        let fields: Vec<u64> = line
            .split_whitespace()
            .map(|f| f.parse().unwrap())
            .collect();
        (fields[0], fields[8])
    }
}

impl Drop for Namespace {
    fn drop(&mut self) {
        let _ = self.holder.kill();
        let _ = self.holder.wait();
    }
}

/// Brings up lo and `interface` with `address`, and sends multicast (DDS discovery) out of
/// `interface`: the only route there is, to the other namespace.
fn configure(ns: &Namespace, interface: &str, address: &str) {
    ns.ip(&["link", "set", "lo", "up"]);
    ns.ip(&["addr", "add", address, "dev", interface]);
    ns.ip(&["link", "set", interface, "up"]);
    ns.ip(&["route", "add", "224.0.0.0/4", "dev", interface]);
}

/// Starts node `name` inside `ns` with `args` and waits for its ready line.
fn node_in(ns: &Namespace, name: &str, args: &[&str]) -> Proc {
    let exe = bin(name).unwrap_or_else(|e| panic!("{e}"));
    let mut all = vec![
        format!("--net={}", ns.path().display()),
        "--".to_owned(),
        exe.display().to_string(),
    ];
    all.extend(args.iter().map(|s| s.to_string()));
    let p = Proc::spawn(name, &PathBuf::from("nsenter"), &all, &[]).unwrap();
    p.json_line(STARTUP, "a node's ready line").unwrap();
    p
}

/// Runs `cmd` to its end, at most `limit`; panics when it fails or overruns.
fn run(mut cmd: Command, limit: Duration) {
    let mut child = cmd.spawn().expect("spawn evolver_node");
    let deadline = Instant::now() + limit;
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{cmd:?} did not finish in {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "{cmd:?} failed");
}

#[test]
fn a_pair_in_another_namespace_evolves_the_same_generations_as_in_process() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let (evolver_ns, worker_ns) = (Namespace::new(), Namespace::new());
    evolver_ns.ip(&[
        "link",
        "add",
        "sv0",
        "type",
        "veth",
        "peer",
        "name",
        "sv1",
        "netns",
        &worker_ns.pid().to_string(),
    ]);
    configure(&evolver_ns, "sv0", "169.254.200.1/30");
    configure(&worker_ns, "sv1", "169.254.200.2/30");
    require_loopback_netns().expect("the test's own namespace still holds only lo");

    let d = DOMAIN.to_string();
    let graph = ["--domain-id", &d, "--discovery", "subnet"];
    let ros = ["--ros-args", "-r", "__ns:=/w0"];
    let args = |first: &'static str| -> Vec<&str> {
        let mut all: Vec<&str> = first.split_whitespace().collect();
        all.extend(["--topics", "frame"]);
        all.extend(graph);
        all.extend(ros);
        all
    };
    let _sim = node_in(&worker_ns, "arena_sim_node", &args(""));
    let _ctl = node_in(&worker_ns, "snn_controller_node", &args("run"));

    let dir = std::env::temp_dir().join(format!("evolve-other-host-{}", std::process::id()));
    let (local, remote) = (dir.join("local"), dir.join("remote"));
    let exe = bin("evolver_node").unwrap_or_else(|e| panic!("{e}"));
    let (r, l) = (remote.display().to_string(), local.display().to_string());
    let mut over_veth: Vec<&str> = SMALL_EVOLVE.to_vec();
    over_veth.extend(["--backend", "graph", "--workers", "/w0", "--out", &r]);
    over_veth.extend(graph);
    let before = evolver_ns.counters("sv0");
    run(
        evolver_ns.command(&exe, &over_veth),
        Duration::from_secs(300),
    );
    let after = evolver_ns.counters("sv0");
    let mut in_process = Command::new(&exe);
    in_process.args(SMALL_EVOLVE).args(["--out", &l]);
    run(in_process, Duration::from_secs(300));

    assert_same_generations(&local, &remote);
    // 10 + 2·3 T-maze evaluations of at least one 8000-step run each went over the link.
    let (rx, tx) = (after.0 - before.0, after.1 - before.1);
    assert!(
        rx > 100_000 && tx > 100_000,
        "too little over the veth: {rx} B in, {tx} B out"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
