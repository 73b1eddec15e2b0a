//! `replay --plot`: the arena of a recorded trial with its walls, box, bulb and goal zones,
//! and the path of every run and phase from the bag's `odom` messages (the paper's
//! Figure 9). PNG or SVG by the file extension (plotters).

use std::path::Path;

use plotters::prelude::*;
use snn_arena::geometry::Arena;
use snn_arena::Task;
use snn_msgs::{topics, AnyMessage};

use crate::replay::RecordedEvaluation;

/// What can go wrong drawing.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The extension is neither `.png` nor `.svg`.
    #[error("plot file {path} must end in .png or .svg")]
    Format {
        /// The file asked for.
        path: String,
    },
    /// The drawing backend failed.
    #[error("cannot draw {path}: {message}")]
    Draw {
        /// The file.
        path: String,
        /// The backend's message.
        message: String,
    },
}

/// One path: run, phase and the (x, y) points in order.
pub type PathPoints = (u32, u8, Vec<(f64, f64)>);

/// The paths of each run and phase from the bag: `odom` positions, split where
/// `sensor_frame`'s trial id or phase changes.
pub fn paths(bag: &RecordedEvaluation) -> Vec<PathPoints> {
    let mut out: Vec<PathPoints> = Vec::new();
    let mut current = (0u32, 1u8);
    for (topic, _, m) in &bag.messages {
        match m {
            AnyMessage::SensorFrame(f) if topic == topics::SENSOR_FRAME.name() => {
                current = (f.trial_id, f.phase)
            }
            AnyMessage::Odometry(o) if topic == topics::ODOM.name() => {
                let p = (o.pose.pose.position.x, o.pose.pose.position.y);
                match out.last_mut() {
                    Some((r, ph, pts)) if (*r, *ph) == current => pts.push(p),
                    _ => out.push((current.0, current.1, vec![p])),
                }
            }
            _ => {}
        }
    }
    out
}

/// Draws the arena and the paths of `bag` to `out` (.png 900×900 or .svg).
pub fn plot_evaluation(bag: &RecordedEvaluation, out: &Path) -> Result<(), PlotError> {
    let path = out.display().to_string();
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let fail = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.clone(),
        message: e.to_string(),
    };
    match ext.as_str() {
        "png" => {
            draw(BitMapBackend::new(out, (900, 900)).into_drawing_area(), bag).map_err(|e| fail(&e))
        }
        "svg" => {
            draw(SVGBackend::new(out, (900, 900)).into_drawing_area(), bag).map_err(|e| fail(&e))
        }
        _ => Err(PlotError::Format { path: path.clone() }),
    }
}

const RUN_COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    bag: &RecordedEvaluation,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let task = bag.info.task;
    let title = format!(
        "{} {} — seed {}, individual {}, fitness {:.1}",
        task.as_str(),
        bag.info.genome.synapse.as_str(),
        bag.info.experiment_seed,
        bag.info.individual,
        bag.fitness
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(-1.05f64..1.05f64, -1.05f64..1.05f64)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .draw()?;
    // goal zones (MODEL.md §6, §7; the T-maze's as the bag's reading has them)
    let zone = RGBColor(255, 235, 150).mix(0.6).filled();
    match task {
        Task::TMaze => {
            let edge = bag.info.reading.arena.reward_zone_edge();
            chart.draw_series([Rectangle::new([(-1.0, 0.2), (-edge, 1.0)], zone)])?;
            chart.draw_series([Rectangle::new([(edge, 0.2), (1.0, 1.0)], zone)])?;
            for (x, label) in [(-0.97, "R1"), (0.83, "R2")] {
                chart.draw_series([Text::new(label, (x, 0.93), ("sans-serif", 20))])?;
            }
        }
        Task::Phototaxis => {
            chart.draw_series([Polygon::new(vec![(0.6, 1.0), (1.0, 1.0), (1.0, 0.6)], zone)])?;
            chart.draw_series([Text::new("goal x+y>1.6", (0.45, 0.93), ("sans-serif", 16))])?;
        }
    }
    // walls (outer boundary and box faces)
    let arena = Arena::for_reading(task, &bag.info.reading.arena);
    for w in arena.walls() {
        chart.draw_series(LineSeries::new(
            [(w.a.x, w.a.y), (w.b.x, w.b.y)],
            BLACK.stroke_width(3),
        ))?;
    }
    let bulb = arena.bulb();
    chart.draw_series([Circle::new(
        (bulb.x, bulb.y),
        9,
        RGBColor(255, 190, 0).filled(),
    )])?;
    chart.draw_series([Text::new(
        "bulb",
        (bulb.x - 0.09, bulb.y - 0.06),
        ("sans-serif", 16),
    )])?;
    // paths: one colour per run, phase 2 dashed-looking (thinner, lighter)
    for (run, phase, pts) in paths(bag) {
        let colour = RUN_COLOURS[run as usize % RUN_COLOURS.len()];
        let style = if phase == 1 {
            colour.stroke_width(2)
        } else {
            colour.mix(0.55).stroke_width(2)
        };
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), style))?
            .label(format!("run {run} phase {phase}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        if let Some(&start) = pts.first() {
            chart.draw_series([Circle::new(start, 4, colour.filled())])?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
