//! Shares as the report's text prints them.

/// `x` (a fraction) as a whole percentage.
pub(super) fn percent(x: f64) -> String {
    format!("{:.0} %", 100.0 * x)
}

/// `part` of `whole` as a percentage ("—" of nothing).
pub(super) fn share(part: usize, whole: usize) -> String {
    if whole == 0 {
        "—".into()
    } else {
        percent(part as f64 / whole as f64)
    }
}
