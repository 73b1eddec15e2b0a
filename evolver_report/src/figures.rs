//! The report's figures, drawn with plotters on any backend (the `report` command hands in a
//! PNG and an SVG backend for each): Figures 5/7 (best and mean fitness, nodes,
//! connectivity per generation, standard-error bars), 6/8 (ψ, ω, τ, μ per generation),
//! 9 (the best T-maze controllers' paths to R1 and, after the switch, to R2), 10 (mean
//! synapse weight and cumulative weight changes over the first 900 robot steps), and the
//! Kaplan–Meier curves of generations to solve ([`draw_survival`]).
//!
//! Colours follow the paper's Figure 9: unipolar black, bipolar blue, constant red.

use plotters::coord::Shift;
use plotters::prelude::*;
use snn_arena::geometry::Arena;
use snn_arena::reading::ArenaReading;
use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::{curve, Field, RunData};
use crate::survival::KaplanMeier;
use evolver::observer::ObservedStep;

/// What drawing returns (plotters' backend errors, boxed).
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Robot steps shown in Figure 10 (the paper's "first 900 robot steps").
pub const FIGURE10_STEPS: usize = 900;

/// Error bars drawn per curve (evenly spaced), so that 1000 generations stay readable.
const ERROR_BARS: usize = 25;

/// Pixels right of a panel's plot area: room for half the last tick label ("1000").
const RIGHT_MARGIN: u32 = 24;

/// The colour of a synapse type.
pub fn colour(synapse: SynapseType) -> RGBColor {
    match synapse {
        SynapseType::Unipolar => BLACK,
        SynapseType::Bipolar => RGBColor(31, 90, 220),
        SynapseType::Constant => RGBColor(215, 40, 40),
    }
}

/// One panel of a per-generation figure.
pub struct Panel {
    /// Panel title, e.g. "(a) best fitness".
    pub title: &'static str,
    /// The statistic plotted.
    pub field: Field,
}

/// Figures 5 and 7's panels.
pub fn controller_panels() -> [Panel; 4] {
    [
        Panel {
            title: "(a) best fitness",
            field: |s| s.best,
        },
        Panel {
            title: "(b) avg. fitness",
            field: |s| s.mean,
        },
        Panel {
            title: "(c) nodes",
            field: |s| s.nodes_mean,
        },
        Panel {
            title: "(d) connectivity %",
            field: |s| s.connectivity_mean,
        },
    ]
}

/// Figures 6 and 8's panels (μ added: it only moves in constant networks).
pub fn rate_panels() -> [Panel; 4] {
    [
        Panel {
            title: "(a) psi: node event rate",
            field: |s| s.psi_mean,
        },
        Panel {
            title: "(b) omega: node addition rate",
            field: |s| s.omega_mean,
        },
        Panel {
            title: "(c) tau: connection rate",
            field: |s| s.tau_mean,
        },
        Panel {
            title: "(d) mu: weight rate",
            field: |s| s.mu_mean,
        },
    ]
}

/// A 2 × 2 figure of per-generation means over repeats with standard-error bars.
pub fn draw_generations<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    runs: &[RunData],
    task: Task,
    synapses: &[SynapseType],
    panels: &[Panel; 4],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    for (area, panel) in root.split_evenly((2, 2)).iter().zip(panels) {
        let curves: Vec<(SynapseType, Vec<(u64, super::Sample)>)> = synapses
            .iter()
            .map(|&s| (s, curve(runs, task, s, panel.field)))
            .collect();
        let last = curves
            .iter()
            .flat_map(|(_, c)| c.last().map(|p| p.0))
            .max()
            .unwrap_or(1)
            .max(1);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, c) in &curves {
            for (_, s) in c {
                lo = lo.min(s.mean - s.se());
                hi = hi.max(s.mean + s.se());
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        let pad = ((hi - lo) * 0.05).max(1e-6);
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 16))
            .margin(8)
            .margin_right(RIGHT_MARGIN)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0u64..last, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("generation")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for (s, c) in &curves {
            let col = colour(*s);
            chart
                .draw_series(LineSeries::new(
                    c.iter().map(|(g, v)| (*g, v.mean)),
                    col.stroke_width(2),
                ))?
                .label(s.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2))
                });
            let every = (c.len() / ERROR_BARS).max(1);
            chart.draw_series(c.iter().step_by(every).map(|(g, v)| {
                ErrorBar::new_vertical(
                    *g,
                    v.mean - v.se(),
                    v.mean,
                    v.mean + v.se(),
                    col.filled(),
                    5,
                )
            }))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// The points of a Kaplan–Meier step curve: from (0, 1), down at each solve generation, on
/// to the last observation.
fn step_path(km: &KaplanMeier) -> Vec<(u64, f64)> {
    let mut points = vec![(0, 1.0)];
    let mut level = 1.0;
    for step in &km.steps {
        if step.survival != level {
            points.push((step.time, level));
            points.push((step.time, step.survival));
            level = step.survival;
        }
    }
    if let Some(last) = km.steps.last() {
        points.push((last.time, level));
    }
    points
}

/// Kaplan–Meier curves of generations to solve, one per synapse type: the share of runs not
/// yet solved against the generation (steps at each solve generation; + marks the runs
/// censored, never solved by their last generation).
pub fn draw_survival<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    curves: &[(SynapseType, KaplanMeier)],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 20))?;
    let last = curves
        .iter()
        .filter_map(|(_, km)| km.steps.last().map(|s| s.time))
        .max()
        .unwrap_or(1)
        .max(1);
    let mut chart = ChartBuilder::on(&root)
        .margin(10)
        .margin_right(RIGHT_MARGIN)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0u64..last, 0f64..1.02)?;
    chart
        .configure_mesh()
        .x_desc("generation")
        .y_desc("share of runs not yet solved")
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    // Curves that coincide (all at generation 0) stay visible: each narrower than the last.
    let widths = (0..curves.len() as u32).map(|k| 2 + 2 * (curves.len() as u32 - 1 - k));
    for ((s, km), width) in curves.iter().zip(widths) {
        let col = colour(*s);
        let censored: usize = km.steps.iter().map(|x| x.censored).sum();
        let at_zero = km
            .steps
            .first()
            .filter(|x| x.time == 0 && x.solved > 0)
            .map_or(String::new(), |x| {
                format!(" ({} at generation 0)", x.solved)
            });
        let label = match km.steps.iter().rev().find(|x| x.censored > 0) {
            Some(at) => format!(
                "{s}: {} of {} solved{at_zero}, {censored} censored (+) at generation {}",
                km.solved(),
                km.n,
                at.time
            ),
            None => format!("{s}: {} of {} solved{at_zero}", km.solved(), km.n),
        };
        chart
            .draw_series(LineSeries::new(step_path(km), col.stroke_width(width)))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(width))
            });
        chart.draw_series(km.steps.iter().filter(|x| x.censored > 0).map(|x| {
            EmptyElement::at((x.time, x.survival))
                + PathElement::new(vec![(0, -7), (0, 7)], col.stroke_width(2))
                + PathElement::new(vec![(-7, 0), (7, 0)], col.stroke_width(2))
        }))?;
    }
    // The legend where the curves are not: low when they end high (few runs solved).
    let ends: Vec<f64> = curves
        .iter()
        .filter_map(|(_, km)| km.steps.last().map(|s| s.survival))
        .collect();
    let high = ends.iter().sum::<f64>() > 0.5 * ends.len() as f64;
    chart
        .configure_series_labels()
        .position(if high {
            SeriesLabelPosition::LowerLeft
        } else {
            SeriesLabelPosition::UpperRight
        })
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// One controller's recorded run for Figures 9 and 10.
pub struct Trace<'a> {
    /// Its synapse type.
    pub synapse: SynapseType,
    /// The steps of its run 0, in order.
    pub steps: &'a [ObservedStep],
}

fn draw_tmaze<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    traces: &[Trace<'_>],
    phase: u8,
    reading: &ArenaReading,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let arena = Arena::for_reading(Task::TMaze, reading);
    let edge = reading.reward_zone_edge();
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(28)
        .y_label_area_size(40)
        .build_cartesian_2d(-1.05f64..1.05, -1.05f64..1.05)?;
    chart.configure_mesh().disable_mesh().draw()?;
    // Reward zones R1 (x < −edge) and R2 (x > edge) in the cross-bar (§7; MODEL.md's edge
    // 0.8), the start zone.
    let zone = |x0: f64, x1: f64, y0: f64, y1: f64, c: RGBColor| {
        Rectangle::new([(x0, y0), (x1, y1)], c.mix(0.18).filled())
    };
    chart.draw_series([
        zone(-1.0, -edge, 0.2, 1.0, RGBColor(0, 150, 0)),
        zone(edge, 1.0, 0.2, 1.0, RGBColor(230, 140, 0)),
        zone(-0.4, 0.4, -1.0, -0.4, RGBColor(120, 120, 120)),
    ])?;
    chart.draw_series(
        ["R1", "R2"]
            .iter()
            .zip([-0.97, 0.83])
            .map(|(t, x)| Text::new(*t, (x, 0.95), ("sans-serif", 14))),
    )?;
    chart.draw_series(
        arena
            .walls()
            .iter()
            .map(|w| PathElement::new(vec![(w.a.x, w.a.y), (w.b.x, w.b.y)], BLACK.stroke_width(2))),
    )?;
    let bulb = arena.bulb();
    chart.draw_series([Circle::new(
        (bulb.x, bulb.y),
        6,
        RGBColor(240, 200, 0).filled(),
    )])?;
    for t in traces {
        let col = colour(t.synapse);
        // The step that reaches R1 ends at the new start (§7): cut the path at such jumps.
        let mut points: Vec<(f64, f64)> = Vec::new();
        for s in t.steps.iter().filter(|s| s.phase == phase) {
            let p = (s.observation.pose.x, s.observation.pose.y);
            if points
                .last()
                .is_some_and(|q| (q.0 - p.0).hypot(q.1 - p.1) > 0.2)
            {
                break;
            }
            points.push(p);
        }
        chart
            .draw_series(LineSeries::new(points.clone(), col.stroke_width(2)))?
            .label(format!("{} ({} steps)", t.synapse, points.len()))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
        if let Some(&p) = points.first() {
            chart.draw_series([Circle::new(p, 4, col.filled())])?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Figure 9: the best T-maze controller of each type, its run 0 before the switch (phase 1,
/// to R1) and after it (phase 2, to R2), in the T-maze of the runs' `reading`
/// (`Arena::for_reading`, and its reward zones).
pub fn draw_paths<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    traces: &[Trace<'_>],
    reading: &ArenaReading,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 20))?;
    let halves = root.split_evenly((1, 2));
    draw_tmaze(&halves[0], "(a) phase 1: start to R1", traces, 1, reading)?;
    draw_tmaze(
        &halves[1],
        "(b) after the switch: start to R2",
        traces,
        2,
        reading,
    )?;
    root.present()?;
    Ok(())
}

/// (type, mean weight per step, cumulative changes per step, first phase-2 step).
type WeightSeries = (SynapseType, Vec<f64>, Vec<f64>, Option<u64>);

/// Figure 10: mean synapse weight and cumulative weight changes over the first
/// [`FIGURE10_STEPS`] robot steps of run 0 of each trace (memristive types).
pub fn draw_weights<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    traces: &[Trace<'_>],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 20))?;
    let halves = root.split_evenly((1, 2));
    let shown = |t: &Trace<'_>| t.steps.len().min(FIGURE10_STEPS);
    let series: Vec<WeightSeries> = traces
        .iter()
        .map(|t| {
            let steps = &t.steps[..shown(t)];
            let weights: Vec<f64> = steps.iter().map(|s| s.report.mean_weight).collect();
            let mut total = 0.0;
            let cumulative: Vec<f64> = steps
                .iter()
                .map(|s| {
                    total += f64::from(s.report.weight_changes);
                    total
                })
                .collect();
            let switch = steps.iter().find(|s| s.phase == 2).map(|s| s.step);
            (t.synapse, weights, cumulative, switch)
        })
        .collect();
    let xmax = series.iter().map(|s| s.1.len()).max().unwrap_or(1).max(1) as u64;
    for (k, area) in halves.iter().enumerate() {
        let ymax = series
            .iter()
            .flat_map(|s| if k == 0 { s.1.iter() } else { s.2.iter() })
            .fold(0.0f64, |a, &b| a.max(b));
        let ymax = if k == 0 {
            1.0f64.max(ymax)
        } else {
            ymax.max(1.0) * 1.05
        };
        let caption = if k == 0 {
            "(a) mean synapse weight"
        } else {
            "(b) cumulative weight changes"
        };
        let mut chart = ChartBuilder::on(area)
            .caption(caption, ("sans-serif", 16))
            .margin(10)
            .margin_right(RIGHT_MARGIN)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0u64..xmax, 0f64..ymax)?;
        chart.configure_mesh().x_desc("robot step").draw()?;
        for (s, weights, cumulative, switch) in &series {
            let col = colour(*s);
            let ys = if k == 0 { weights } else { cumulative };
            let mean = weights.iter().sum::<f64>() / weights.len().max(1) as f64;
            let label = if k == 0 {
                format!("{s} (avg {mean:.3})")
            } else {
                format!("{s} ({} total)", ys.last().copied().unwrap_or(0.0))
            };
            chart
                .draw_series(LineSeries::new(
                    ys.iter().enumerate().map(|(i, &y)| (i as u64, y)),
                    col.stroke_width(2),
                ))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2))
                });
            if let Some(at) = switch {
                let at = *at;
                chart.draw_series([PathElement::new(
                    vec![(at, 0.0), (at, ymax)],
                    col.mix(0.5).stroke_width(1),
                )])?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}
