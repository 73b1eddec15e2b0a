//! Calibrates v_max (MODEL.md §5): runs the scripted reference controller from many
//! random phototaxis starts and finds the top wheel speed at which its mean path to the
//! goal takes 700 robot steps (the paper's optimum, 11800 fitness).
//!
//! Run: `cargo run --release -p snn_arena --example calibrate [starts]`

use snn_arena::reference::ReferenceController;
use snn_arena::{Task, Trial};

/// Mean steps, mean fitness, goals reached and total bumps over `n` seeded starts.
fn run(speed: f64, n: u64) -> (f64, f64, u64, u64) {
    let (mut steps, mut fit, mut goals, mut bumps) = (0u64, 0.0, 0u64, 0u64);
    for seed in 0..n {
        let mut trial = Trial::new(Task::Phototaxis, seed);
        let mut pilot = ReferenceController::new(Task::Phototaxis, speed);
        while !trial.is_done() {
            let o = *trial.observation();
            let o = trial.step(pilot.wheels(&o.pose, o.phase));
            bumps += u64::from(o.sensors.bump_left || o.sensors.bump_right);
        }
        let s = trial.status();
        steps += s.step;
        fit += s.fitness;
        goals += u64::from(s.reached_goal);
    }
    (steps as f64 / n as f64, fit / n as f64, goals, bumps)
}

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(500);
    for speed in [2.0, 2.5, 2.75, 2.85, 3.0, 3.5] {
        let (s, f, g, b) = run(speed, n);
        println!("v = {speed:.3} rad/s: mean steps {s:.1}, mean fitness {f:.1}, goals {g}/{n}, bumps {b}");
    }
    let (mut lo, mut hi) = (1.0, 6.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if run(mid, n).0 > 700.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let v = 0.5 * (lo + hi);
    let (s, f, g, b) = run(v, n);
    println!("calibrated v_max = {v:.4} rad/s ({:.4} m/s): mean steps {s:.1}, mean fitness {f:.1}, goals {g}/{n}, bumps {b}", v * 0.0205);
}
