//! The input neurons' spikes for a run of processing steps ahead of the rest (MODEL.md
//! §3.1–§3.3 with I_k = s_k), and the membrane step every neuron takes; shared by both
//! kernels.
//!
//! An input neuron's input is s_k and nothing else, so its membrane and spikes do not
//! depend on the rest of the network and a whole robot step of them can be computed
//! first. A spike resets m to exactly C, so from one spike on the membrane repeats the
//! same values with the same input: once an input neuron has spiked twice, at f and
//! f + p, it spikes every p steps, and its membrane r steps after f is the one simulated
//! (r mod p) steps after f. So each input neuron is simulated only until its second
//! spike (about 5 of 21 steps); the rest is read off, bit for bit the same.

use super::{A, B, C, M_THETA};

/// Processing steps whose input-neuron spikes are computed ahead in one go (at most;
/// a robot step is 21).
pub(super) const INPUT_TRAIN: usize = 32;

/// The longest period read off (longer ones, only possible with s_k < 0, are simulated
/// on): membranes are kept for this many steps after a spike.
const MAX_PERIOD: usize = 8;

/// The periods whose spikes are ORed in from [`PERIODIC`] rather than one by one: with
/// s_k ≥ 0 every period is one of these (a = 0.3 and θ = 0.6 give p = 1 for s_k > 0.3,
/// 2 for s_k > 0.0077, else 3).
const TABLE_PERIODS: usize = 3;

/// `PERIODIC[p − 1][r][j]`: 0xFF where j = r + i·p (i ≥ 0), else 0.
static PERIODIC: [[[u8; INPUT_TRAIN]; INPUT_TRAIN]; TABLE_PERIODS] = periodic();

const fn periodic() -> [[[u8; INPUT_TRAIN]; INPUT_TRAIN]; TABLE_PERIODS] {
    let mut table = [[[0u8; INPUT_TRAIN]; INPUT_TRAIN]; TABLE_PERIODS];
    let mut p = 1;
    while p <= TABLE_PERIODS {
        let mut r = 0;
        while r < INPUT_TRAIN {
            let mut j = r;
            while j < INPUT_TRAIN {
                table[p - 1][r][j] = 0xFF;
                j += p;
            }
            r += 1;
        }
        p += 1;
    }
    table
}

/// §3.2–§3.3 for one neuron with input `current`: membrane update, clamp, and reset;
/// whether it spiked.
#[inline(always)]
pub(super) fn membrane_step(m: &mut f64, current: f64) -> bool {
    let v = *m + ((current + A) - B * *m);
    // max(v, 0) (NaN → 0): m is never −0.0 (it starts +0.0, C = +0.0, and a sum is
    // −0.0 only if both terms are), so this is f64::max bit for bit, in one maxsd.
    let v = if v > 0.0 { v } else { 0.0 };
    let spiked = v > M_THETA;
    *m = if spiked { C } else { v };
    spiked
}

/// The next `steps` (≤ [`INPUT_TRAIN`]) processing steps of an input neuron with
/// membrane `m` and input `s_k`: ORs `bit` into `trains[r]` for every step r at which it
/// spikes and leaves `m` as it is after the last step. Returns the last step at which it
/// spiked, if any. `trains` past `steps` may get bits too (read only the first `steps`).
///
/// It simulates up to the first spike, then from the reset (m = C exactly, whatever came
/// before) up to the second: that is the period p and the membranes of one period, and
/// the rest is read off.
#[inline]
pub(super) fn input_train(
    m: &mut f64,
    s_k: f64,
    steps: usize,
    bit: u8,
    trains: &mut [u8; INPUT_TRAIN],
) -> Option<usize> {
    let steps = steps.min(INPUT_TRAIN);
    // Up to the first spike.
    let mut first = 0;
    loop {
        if first == steps {
            return None;
        }
        if membrane_step(m, s_k) {
            break;
        }
        first += 1;
    }
    trains[first] |= bit;
    // From the reset: since_reset[j] is the membrane j steps after a spike.
    let mut since_reset = [C; MAX_PERIOD];
    let mut p = 1;
    loop {
        if first + p == steps {
            return Some(first);
        }
        if membrane_step(m, s_k) {
            break;
        }
        if p == MAX_PERIOD {
            // A period too long to read off (only with s_k < 0): simulated to the end.
            return simulate(m, s_k, first + p + 1, steps, bit, trains).or(Some(first));
        }
        since_reset[p] = *m;
        p += 1;
    }
    // Spikes at first + i·p; after the last one, `to_end % p` more steps to the end.
    or_every(trains, p, first + p, steps, bit);
    let to_end = steps - 1 - first;
    let after_last = match p {
        1 => 0,
        2 => to_end & 1,
        3 => to_end % 3,
        _ => to_end % p,
    };
    *m = since_reset[after_last];
    Some(steps - 1 - after_last)
}

/// Steps `from..steps` one by one: ORs `bit` into the trains of those that spike and
/// returns the last of them, if any.
#[cold]
fn simulate(
    m: &mut f64,
    s_k: f64,
    from: usize,
    steps: usize,
    bit: u8,
    trains: &mut [u8; INPUT_TRAIN],
) -> Option<usize> {
    let mut last = None;
    for (r, train) in trains.iter_mut().enumerate().take(steps).skip(from) {
        if membrane_step(m, s_k) {
            *train |= bit;
            last = Some(r);
        }
    }
    last
}

/// ORs `bit` into `trains[r]`, `trains[r + p]`, … (up to `steps`, or to the end for the
/// periods of [`PERIODIC`], 32 bytes at a time).
#[inline(always)]
fn or_every(trains: &mut [u8; INPUT_TRAIN], p: usize, r: usize, steps: usize, bit: u8) {
    match PERIODIC.get(p.wrapping_sub(1)) {
        Some(by_start) => {
            for (train, &on) in trains.iter_mut().zip(&by_start[r % INPUT_TRAIN]) {
                *train |= on & bit;
            }
        }
        None => {
            for train in trains[r..steps].iter_mut().step_by(p) {
                *train |= bit;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Step by step, as §3 states it: (spike steps as a train, membrane after, last spike).
    fn simulated(mut m: f64, s_k: f64, steps: usize) -> (Vec<bool>, u64, Option<usize>) {
        let spikes: Vec<bool> = (0..steps).map(|_| membrane_step(&mut m, s_k)).collect();
        let last = spikes.iter().rposition(|&s| s);
        (spikes, m.to_bits(), last)
    }

    /// Read off the period or simulated, the same trains, membranes and last spikes bit
    /// for bit: inputs of every period (1–3 for s_k in [0, 1]; s_k < 0 gives periods
    /// past the table and past MAX_PERIOD, or none), from membranes after any history.
    #[test]
    fn trains_read_off_the_period_are_the_simulated_ones() {
        let inputs = [
            0.0, 0.004, 0.0077, 0.008, 0.1, 0.3, 0.30001, 0.7, 1.0, -0.1, -0.2, -0.22, -0.25, -0.3,
        ];
        for &s_k in &inputs {
            for start in [0.0, 0.2, 0.45, 0.59, 0.6] {
                for steps in [1, 2, 3, 5, 21, INPUT_TRAIN] {
                    let (spikes, m_after, last) = simulated(start, s_k, steps);
                    let mut trains = [0u8; INPUT_TRAIN];
                    let mut m = start;
                    let got_last = input_train(&mut m, s_k, steps, 1 << 3, &mut trains);
                    let got: Vec<bool> = trains[..steps].iter().map(|&t| t == 1 << 3).collect();
                    let case = format!("s_k {s_k} from m {start}, {steps} steps");
                    assert_eq!(got, spikes, "{case}");
                    assert_eq!(m.to_bits(), m_after, "{case}");
                    assert_eq!(got_last, last, "{case}");
                }
            }
        }
    }

    /// Each period's pattern has its spikes every p steps from its start, and no others.
    #[test]
    fn the_periodic_table_marks_every_pth_step() {
        for (p, by_start) in (1..).zip(&PERIODIC) {
            for (r, pattern) in by_start.iter().enumerate() {
                for (j, &byte) in pattern.iter().enumerate() {
                    let on = j >= r && (j - r) % p == 0;
                    assert_eq!(byte, if on { 0xFF } else { 0 }, "p {p} from {r}, step {j}");
                }
            }
        }
    }
}
