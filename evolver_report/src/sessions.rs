//! A study's wall time from its session log (`sessions.jsonl`, [`SessionLine`]).

use std::collections::BTreeMap;

use evolver::run_folder::SessionLine;

/// The wall time of every `replicate` session in `lines`: each session's last line counts
/// (sessions log after every finished run, so a killed one counts up to its last run; a line
/// without a `session` id, from before ids were logged, is a session of its own). Sessions
/// that logged their start (`started_unix`) may have run at the same time (several processes
/// filling one study): they count as the union of their intervals; the others (older logs,
/// one process after the other) as the sum of their wall times.
pub fn study_wall_seconds(lines: &[SessionLine]) -> f64 {
    let mut last: BTreeMap<String, (Option<f64>, f64)> = BTreeMap::new();
    for (k, line) in lines.iter().enumerate() {
        let id = line.session.clone().unwrap_or_else(|| format!("line {k}"));
        last.insert(id, (line.started_unix, line.wall_seconds));
    }
    let mut intervals: Vec<(f64, f64)> = last
        .values()
        .filter_map(|&(start, w)| Some((start?, start? + w)))
        .collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut union = 0.0;
    let mut open: Option<(f64, f64)> = None;
    for (a, b) in intervals {
        open = match open {
            Some((s, e)) if a <= e => Some((s, e.max(b))),
            Some((s, e)) => {
                union += e - s;
                Some((a, b))
            }
            None => Some((a, b)),
        };
    }
    union += open.map_or(0.0, |(s, e)| e - s);
    let unstarted: f64 = last
        .values()
        .filter(|(start, _)| start.is_none())
        .map(|&(_, w)| w)
        .sum();
    unstarted + union
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall(log: &str) -> f64 {
        study_wall_seconds(&SessionLine::parse_log(log))
    }

    /// Old sessions (no start logged) add up; sessions that logged their start count as the
    /// union of their intervals, so processes running side by side are not counted twice.
    #[test]
    fn session_wall_time_is_the_union_of_concurrent_sessions() {
        let keys = "\"jobs\":1,\"robot_steps\":0,\"runs_complete_after\":0,\
                    \"runs_complete_before\":0,\"runs_total\":1";
        let old = format!(
            "{{{keys},\"session\":\"a\",\"wall_seconds\":10.0}}\n\
             {{{keys},\"session\":\"a\",\"wall_seconds\":20.0}}\n\
             {{{keys},\"wall_seconds\":5.0}}\n"
        );
        assert_eq!(wall(&old), 25.0);
        // [100, 130] and [110, 150] overlap: 50 s; [200, 210]: 10 s more.
        let new = format!(
            "{{{keys},\"session\":\"x\",\"started_unix\":100.0,\"wall_seconds\":30.0}}\n\
             {{{keys},\"session\":\"y\",\"started_unix\":110.0,\"wall_seconds\":40.0}}\n\
             {{{keys},\"session\":\"z\",\"started_unix\":200.0,\"wall_seconds\":10.0}}\n"
        );
        assert_eq!(wall(&new), 60.0);
        assert_eq!(wall(&format!("{old}{new}")), 85.0);
        // A torn last line (a killed process) is left out.
        assert_eq!(wall(&format!("{new}{{\"jobs\":1,\"ses")), 60.0);
    }
}
