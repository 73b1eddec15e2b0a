//! `scripts/workers.sh` (and `run_graph.sh`, which shares `scripts/cpus.sh`) runs worker pair
//! k on one CPU, k mod the CPUs the script may use: every thread of both nodes of the pair,
//! the rustdds threads included (docs/model-notes/graph.md, "One CPU per worker pair").
//! `--no-pin` leaves the nodes on every CPU the script had. And a SIGTERM to the script still
//! stops every node it started.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use graph_tests::graph::{bin, workspace};
use graph_tests::{domains, require_loopback_netns};

/// The CPU numbers of a Linux CPU list such as `0-3,6`.
fn cpu_numbers(list: &str) -> Vec<u32> {
    let mut cpus = Vec::new();
    for part in list.trim().split(',').filter(|p| !p.is_empty()) {
        match part.split_once('-') {
            Some((a, b)) => cpus.extend(a.parse::<u32>().unwrap()..=b.parse::<u32>().unwrap()),
            None => cpus.push(part.parse().unwrap()),
        }
    }
    cpus
}

/// `Cpus_allowed_list` of a /proc status file, as CPU numbers.
fn allowed(status: &Path) -> Vec<u32> {
    let text = std::fs::read_to_string(status).unwrap_or_default();
    let list = text
        .lines()
        .find_map(|l| l.strip_prefix("Cpus_allowed_list:"))
        .unwrap_or_else(|| panic!("no Cpus_allowed_list in {}", status.display()));
    cpu_numbers(list)
}

/// The CPUs of every thread of process `pid`, one entry per thread.
fn thread_cpus(pid: u32) -> Vec<Vec<u32>> {
    let tasks = std::fs::read_dir(format!("/proc/{pid}/task")).expect("the node's threads");
    tasks
        .map(|t| allowed(&t.expect("a thread").path().join("status")))
        .collect()
}

/// The started worker script and its log folder.
struct Workers {
    script: Child,
    logs: PathBuf,
}

impl Workers {
    fn start(domain: u16, extra: &[&str]) -> Workers {
        let sim = bin("arena_sim_node").unwrap_or_else(|e| panic!("{e}"));
        let profile_dir = sim.parent().expect("a profile folder");
        let profile = profile_dir.file_name().unwrap().to_str().unwrap();
        let target = profile_dir.parent().expect("a target folder");
        assert!(
            profile_dir.join("snn_controller_node").is_file(),
            "snn_controller_node is not built in {}",
            profile_dir.display()
        );
        let logs =
            std::env::temp_dir().join(format!("pinned_pairs-{domain}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&logs);
        let script = Command::new(workspace().join("scripts/workers.sh"))
            .args(["2", "--profile", profile, "--topics", "frame"])
            .args(extra)
            .env("CARGO_TARGET_DIR", target)
            .env("ROS_DOMAIN_ID", domain.to_string())
            .env("LOG_DIR", &logs)
            .stdout(Stdio::null())
            .spawn()
            .expect("start scripts/workers.sh");
        Workers { script, logs }
    }

    /// The four node PIDs (the script's children), once every node printed its ready line.
    fn ready_nodes(&mut self) -> Vec<u32> {
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let ready = ["sim0", "ctl0", "sim1", "ctl1"].iter().all(|n| {
                std::fs::read_to_string(self.logs.join(format!("{n}.out")))
                    .is_ok_and(|t| t.contains("\"ready\""))
            });
            let children =
                std::fs::read_to_string(format!("/proc/{0}/task/{0}/children", self.script.id()))
                    .unwrap_or_default();
            let pids: Vec<u32> = children
                .split_whitespace()
                .filter_map(|p| p.parse().ok())
                .filter(|p| node_name(*p).is_some())
                .collect();
            if ready && pids.len() == 4 {
                return pids;
            }
            assert!(
                self.script.try_wait().unwrap().is_none(),
                "workers.sh ended early; logs in {}",
                self.logs.display()
            );
            assert!(
                Instant::now() < deadline,
                "the four nodes were not ready in 60 s (logs in {})",
                self.logs.display()
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// SIGTERM to the script; it must end within 30 s and take `nodes` with it.
    fn stop(mut self, nodes: &[u32]) {
        let pid = self.script.id().to_string();
        Command::new("kill").args(["-TERM", &pid]).status().unwrap();
        let deadline = Instant::now() + Duration::from_secs(30);
        while self.script.try_wait().unwrap().is_none() {
            assert!(
                Instant::now() < deadline,
                "workers.sh did not stop on SIGTERM"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        for p in nodes {
            assert!(
                node_name(*p).is_none(),
                "node {p} outlived workers.sh's SIGTERM"
            );
        }
        let _ = std::fs::remove_dir_all(&self.logs);
    }
}

impl Drop for Workers {
    fn drop(&mut self) {
        if self.script.try_wait().ok().flatten().is_none() {
            let _ = Command::new("kill")
                .args(["-TERM", &self.script.id().to_string()])
                .status();
            let _ = self.script.wait();
        }
    }
}

/// `arena_sim_node` or `snn_controller_node` (comm names are cut at 15 bytes) for a live,
/// not yet reaped node process, else None.
fn node_name(pid: u32) -> Option<String> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let state = stat.rsplit_once(") ")?.1.chars().next()?;
    let comm = std::fs::read_to_string(format!("/proc/{pid}/comm")).ok()?;
    let comm = comm.trim();
    (state != 'Z' && (comm == "arena_sim_node" || comm.starts_with("snn_controller")))
        .then(|| comm.to_string())
}

/// Namespace (`/w0`, `/w1`) of node `pid`, from its command line.
fn namespace(pid: u32) -> String {
    let cmdline = std::fs::read_to_string(format!("/proc/{pid}/cmdline")).unwrap();
    cmdline
        .split('\0')
        .find_map(|a| a.strip_prefix("__ns:="))
        .expect("a namespace remap")
        .to_string()
}

#[test]
fn each_worker_pair_runs_on_one_cpu() {
    require_loopback_netns().unwrap();
    let mine = allowed(Path::new("/proc/self/status"));
    let mut workers = Workers::start(domains::PINNED, &[]);
    let nodes = workers.ready_nodes();
    for &p in &nodes {
        let ns = namespace(p);
        let k: usize = ns.trim_start_matches("/w").parse().unwrap();
        let cpu = mine[k % mine.len()];
        let threads = thread_cpus(p);
        assert!(threads.len() > 1, "node {p} has its rustdds threads");
        for cpus in &threads {
            assert_eq!(
                cpus,
                &vec![cpu],
                "a thread of {} in {ns} (pair {k}) is allowed {cpus:?}, expected only CPU {cpu}",
                node_name(p).unwrap_or_default()
            );
        }
    }
    workers.stop(&nodes);
}

#[test]
fn no_pin_leaves_the_nodes_on_every_cpu() {
    require_loopback_netns().unwrap();
    let mine = allowed(Path::new("/proc/self/status"));
    let mut workers = Workers::start(domains::PINNED + 1, &["--no-pin"]);
    let nodes = workers.ready_nodes();
    for &p in &nodes {
        for cpus in thread_cpus(p) {
            assert_eq!(
                cpus, mine,
                "with --no-pin a thread of node {p} is allowed {cpus:?}"
            );
        }
    }
    workers.stop(&nodes);
}

#[test]
fn cpu_lists_are_read_as_linux_writes_them() {
    assert_eq!(cpu_numbers("0-3,6\n"), vec![0, 1, 2, 3, 6]);
    assert_eq!(cpu_numbers("1"), vec![1]);
    // The script's prefix for pair 3 when it may use CPU 0 only (3 mod 1 = 0), and none when
    // pinning is off (scripts/cpus.sh).
    let out = Command::new("taskset")
        .args(["-c", "0", "bash", "-c"])
        .arg("source scripts/cpus.sh; pin_prefix 1 3; echo -; pin_prefix 0 3")
        .current_dir(workspace())
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stdout), "taskset\n-c\n0\n-\n");
}
