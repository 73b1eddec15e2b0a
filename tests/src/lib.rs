//! Helpers for the workspace tests that start the graph's processes: the loopback-only network
//! namespace check every DDS test begins with ([`require_loopback_netns`]), and a child process
//! guard that kills on drop and reads JSON lines with timeouts ([`Proc`]), and a time limit on
//! each test binary that turns a hang into a diagnosed failure ([`watchdog`]), and the faults
//! a test injects into its graph ([`faults`]: packet loss on its domain, a frozen node), and the
//! test process as a pair's `set_genome`/`start_trial` client ([`trial_client`]).
//!
//! The binaries under test are found in the cargo target directory (`target/<profile>/` and
//! `target/<profile>/examples/`), so build them first:
//! `cargo build -p graph_runtime --examples` (CI builds everything before it runs the tests).

pub mod bags;
pub mod faults;
pub mod foxglove;
pub mod graph;
mod netns;
mod process;
pub mod security;
pub mod trial_client;
pub mod wait;
pub mod watchdog;

pub use netns::{require_loopback_netns, NetnsError};
pub use process::{built_binary, thread_states, Proc, ProcError};

/// ROS domain ids used by this crate's tests, one per test so they never cross-talk even when
/// cargo runs them in parallel (ports are 7400 + 250·id, ids ≤ 232). Ids 40–59 belong to the
/// graph spike; later test files take their own ranges (60–99 phase B graph tests).
pub mod domains {
    /// ping/pong Twist echo + Trigger service.
    pub const PING_PONG: u16 = 41;
    /// Clean shutdown on SIGINT.
    pub const SIGINT: u16 = 42;
    /// Namespaces keep two robots apart on one domain.
    pub const NAMESPACES: u16 = 43;
    /// Discovery range OFF finds no peer.
    pub const DISCOVERY_OFF: u16 = 44;
    /// Cyclone service mapping between our own processes.
    pub const CYCLONE_MAPPING: u16 = 45;
    /// Python Cyclone DDS peer.
    pub const PYTHON_PEER: u16 = 46;
    /// ROS_DOMAIN_ID from the environment (PING_PONG + 10 = 51).
    pub const ENV_DOMAIN: u16 = 51;
    /// Different domains do not see each other (pong side; ping uses the next id).
    pub const DOMAINS_APART: u16 = 47;
    /// Lock-step graph trials equal in-process trials.
    pub const LOCKSTEP: u16 = 60;
    /// `evolve --backend graph` equals in process.
    pub const EVOLVE: u16 = 61;
    /// Bad input over the wire.
    pub const BAD_INPUT: u16 = 62;
    /// A controller killed mid-trial.
    pub const KILLED: u16 = 63;
    /// The Python robot peer against standard mode.
    pub const ROBOT_PEER: u16 = 64;
    /// Recording a trial from the graph.
    pub const RECORD: u16 = 65;
    /// `replay --publish` into a live controller.
    pub const PUBLISH: u16 = 66;
    /// A service reply written before the client's reply reader matched.
    pub const REPLY_RACE: u16 = 67;
    /// Trials under every reading, in process and over the graph.
    pub const READINGS: u16 = 70;
    /// A flood of malformed and oversized input to the controller.
    pub const FLOOD: u16 = 68;
    /// `evolve --discovery subnet` with its worker pair in another network namespace.
    pub const OTHER_HOST: u16 = 69;
    /// `scripts/workers.sh` pins each worker pair to one CPU (and `--no-pin`: the next id).
    pub const PINNED: u16 = 71;
    /// `arena_sim_node --foxglove`: the Foxglove sink of a running sim (tests/foxglove_sink.rs).
    pub const FOXGLOVE: u16 = 72;
    /// An evolution under packet loss with a controller killed and a node frozen.
    pub const FAULTS_EVOLVE: u16 = 73;
    /// A realtime trial under packet loss and a frozen controller.
    pub const FAULTS_REALTIME: u16 = 74;
    /// The fault benchmark (tests/examples/fault_bench.rs).
    pub const FAULTS_BENCH: u16 = 75;
    /// A lock-step round trip against raw UDP (tests/examples/qos_rtt.rs, tests/qos_rtt.rs).
    pub const QOS_RTT: u16 = 76;
    /// Foxglove Studio 1.48 in headless Chromium watching a live trial.
    pub const STUDIO: u16 = 77;
    /// An evolution whose evolver is frozen (tests/faults.rs).
    pub const FAULTS_EVOLVER: u16 = 78;
    /// A recording from the graph whose recorder is frozen (tests/faults_bags.rs).
    pub const FAULTS_RECORD: u16 = 79;
    /// A start_trial served late, after the next attempt's set_genome (tests/faults_stale.rs).
    pub const FAULTS_STALE: u16 = 80;
    /// Trials under device models over the graph against in process (tests/graph_devices.rs).
    pub const DEVICES: u16 = 86;
    /// DDS Security: two secured participants talk, an unsecured one hears nothing.
    pub const SECURE_TALK: u16 = 100;
    /// DDS Security: `evolve --backend graph` over a secured worker pair.
    pub const SECURE_EVOLVE: u16 = 101;
    /// DDS Security: an unsecured intruder against a secured worker pair.
    pub const SECURE_INTRUDER: u16 = 102;
    /// DDS Security: an enclave whose permissions lack set_genome.
    pub const SECURE_NO_SET_GENOME: u16 = 103;
    /// DDS Security: nodes refuse to start under Enforce with a broken keystore.
    pub const SECURE_REFUSE: u16 = 104;
    /// DDS Security: the Python Cyclone DDS peer without credentials.
    pub const SECURE_PYTHON: u16 = 105;
    /// DDS Security: lock-step bench with and without security.
    pub const SECURE_BENCH: u16 = 106;
    /// DDS Security: the Python Cyclone DDS peer against an unsecured pair (the control).
    pub const SECURE_PYTHON_CONTROL: u16 = 107;
}
