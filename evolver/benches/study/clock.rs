//! CPU time of the calling thread: on a shared machine wall time also counts the time other
//! processes had the core, CPU time does not (it still carries their cache and frequency
//! effects, which is why every figure is a ratio against a reference run beside it).

/// Nanoseconds this thread has run (`/proc/thread-self/schedstat`, first field; Linux).
pub fn thread_cpu_ns() -> u64 {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat")
        .expect("/proc/thread-self/schedstat (Linux only)");
    text.split_whitespace()
        .next()
        .and_then(|f| f.parse().ok())
        .expect("schedstat's first field")
}

/// Runs `f`, returning its value and the CPU nanoseconds it took on this thread.
pub fn timed<T>(f: impl FnOnce() -> T) -> (T, u64) {
    let before = thread_cpu_ns();
    let value = f();
    (value, thread_cpu_ns() - before)
}

/// Rates of the reference and the candidate over rounds, and their ratio per round.
#[derive(Debug, Clone, Default)]
pub struct Tally {
    /// Work units (robot steps) of one pass, the same for both.
    pub units: u64,
    /// CPU ns of every pass of the reference.
    pub reference_ns: u64,
    /// CPU ns of every pass of the candidate.
    pub candidate_ns: u64,
    /// Passes of each.
    pub passes: u64,
    /// candidate rate / reference rate, per round.
    pub ratios: Vec<f64>,
}

impl Tally {
    /// Adds one round: `passes` passes of each, taking `reference_ns` and `candidate_ns`.
    pub fn add(&mut self, passes: u64, reference_ns: u64, candidate_ns: u64) {
        self.passes += passes;
        self.reference_ns += reference_ns;
        self.candidate_ns += candidate_ns;
        self.ratios
            .push(reference_ns.max(1) as f64 / candidate_ns.max(1) as f64);
    }

    /// Units per CPU second of the reference.
    pub fn reference_rate(&self) -> f64 {
        rate(self.units * self.passes, self.reference_ns)
    }

    /// Units per CPU second of the candidate.
    pub fn candidate_rate(&self) -> f64 {
        rate(self.units * self.passes, self.candidate_ns)
    }

    /// The candidate's rate over the reference's, all rounds pooled, and the least and the
    /// largest round's.
    pub fn ratio(&self) -> (f64, f64, f64) {
        let lo = self.ratios.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self.ratios.iter().copied().fold(0.0, f64::max);
        (self.candidate_rate() / self.reference_rate(), lo, hi)
    }
}

fn rate(units: u64, ns: u64) -> f64 {
    units as f64 / (ns.max(1) as f64 * 1e-9)
}

/// The host's load average (`/proc/loadavg`'s first three fields), to print beside figures.
pub fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}
