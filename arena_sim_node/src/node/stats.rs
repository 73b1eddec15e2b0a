//! Figures the node prints about itself: sample percentiles (latency, period jitter) and the
//! process' resident memory.

/// Collected samples (µs).
#[derive(Debug, Default)]
pub struct Samples(Vec<f64>);

impl Samples {
    /// Adds one sample.
    pub fn push(&mut self, v: f64) {
        self.0.push(v);
    }

    /// `{"n", "p50", "p99", "max"}` (nulls when empty).
    pub fn figures(&self) -> serde_json::Value {
        let mut v = self.0.clone();
        v.sort_by(f64::total_cmp);
        let pick = |p: f64| {
            v.get(((v.len() as f64 - 1.0) * p / 100.0).round() as usize)
                .copied()
        };
        serde_json::json!({"n": v.len(), "p50": pick(50.0), "p99": pick(99.0), "max": v.last()})
    }
}

/// VmRSS of this process in KiB, from /proc/self/status (None elsewhere).
pub fn rss_kib() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
