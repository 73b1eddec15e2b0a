//! The report's text on phase 2 of the T-maze: why it is solved so much later here than in
//! the paper, and how the final best controllers reach R2.

use crate::routes::{Phase2Route, RouteCounts};

use super::inputs::Routes;
use super::percent::share;

/// Why the T-maze is solved so much later here than in the paper (when some repeats never
/// solve), from how the final best controllers reach R2 in phase 2.
pub(super) fn tmaze_difference(solved: usize, n: usize, routes: &Routes) -> String {
    let how_often = if solved == 0 {
        "**The T-maze is never solved**".to_string()
    } else {
        format!(
            "**The T-maze is solved in only {solved} of {n} repeats** within the generations run"
        )
    };
    let mut all = RouteCounts::default();
    for (_, c) in routes {
        all.merge(c);
    }
    let direct = all.of(Phase2Route::Direct);
    let via = all.of(Phase2Route::ViaR1);
    let per_type: Vec<String> = routes
        .iter()
        .map(|(s, c)| {
            format!(
                "{s} {} ({} straight)",
                share(c.reached_r2(), c.reached_r1()),
                c.of(Phase2Route::Direct)
            )
        })
        .collect();
    let mut out = format!(
        "- {how_often} (the paper: a mean of 12.47 / 47.93 / 27.73 generations). Re-run with their own
  trial seeds, the final best controllers of the {n} repeats made {} runs: {} reached R1, and {} of
  those went on to reach R2 in phase 2 — **{via} by going back into R1 first** and then along the
  cross-bar, {direct} straight to R2 (section \"How phase 2 was solved\" below). Phase-2 runs
  reaching R2: {}.
",
        all.runs(),
        all.reached_r1(),
        all.reached_r2(),
        per_type.join(", ")
    );
    if via > direct {
        out.push_str(
            "  So the controllers that reach R2 mostly do it without adapting: their phase-2 path is
  their phase-1 path, continued after a bump against R1's end wall. The decision most likely
  responsible is **§7 letting phase 2 run on when the robot re-enters R1**. The paper does not say
  what happens then; in the dynamic T-maze it cites, a trip ends at the arm end the agent chooses,
  and under that reading only a changed behaviour could reach R2. Here a fixed, reactive route
  scores, so online plasticity brings no advantage, and the networks whose weights the GA tunes
  directly (constant) find and polish that route most often. §7's retest rule then makes
  \"solved\" strict: all 6 runs, each from a fresh start with a reset network, must reach R2, so a
  controller that reaches R2 in a share q of its runs is solved with a chance of about q⁶.
",
        );
    } else {
        out.push_str(
            "  The decision most likely responsible is **§7's retest rule**: \"solved\" = all 6 runs
  (the first and 5 retests, each from a fresh random start with a reset network) reach R2. The
  paper only says a controller reaching R1 is retested 5 times \"to ensure that the pathfinding
  is stable\"; if its \"success\" counted a controller whose first run reached R2, or averaged the
  retests, it would be reached far sooner.
",
        );
    }
    out
}

/// The section on how the final best T-maze controllers reach R2.
pub(super) fn routes_section(routes: &Routes) -> String {
    let mut md = String::from(
        "## How phase 2 was solved (the final best T-maze controllers, re-run)

",
    );
    md.push_str("Every repeat's final best T-maze controller, re-run in process with its own trial seeds (each re-run reproduced the GA's fitness exactly). Each of its runs (1, or 6 with the retests) is counted by what it did after phase 1: whether it reached R2, and whether it first went back into R1 (§7 lets phase 2 go on there).

");
    md.push_str("| type | controllers | runs |");
    for r in Phase2Route::ALL {
        md.push_str(&format!(" {} |", r.label()));
    }
    md.push_str(
        " R2 per phase-2 run |
|---|---|---|",
    );
    for _ in Phase2Route::ALL {
        md.push_str("---|");
    }
    md.push_str(
        "---|
",
    );
    for (s, c) in routes {
        md.push_str(&format!("| {s} | {} | {} |", c.controllers, c.runs()));
        for r in Phase2Route::ALL {
            md.push_str(&format!(" {} |", c.of(r)));
        }
        md.push_str(&format!(
            " {} |
",
            share(c.reached_r2(), c.reached_r1())
        ));
    }
    md.push('\n');
    md
}

/// summary.json's `tmaze_routes`.
pub(super) fn routes_json(routes: &Routes) -> serde_json::Value {
    routes
        .iter()
        .map(|(s, c)| {
            let mut m = serde_json::Map::new();
            m.insert("controllers".into(), c.controllers.into());
            m.insert("runs".into(), c.runs().into());
            for r in Phase2Route::ALL {
                m.insert(r.key().into(), c.of(r).into());
            }
            (s.as_str().to_string(), serde_json::Value::Object(m))
        })
        .collect::<serde_json::Map<_, _>>()
        .into()
}
