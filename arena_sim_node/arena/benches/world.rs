//! Robot steps per second of `Trial::step` with sensing (MODEL.md §5), and the cost of one
//! IR ray cast through the flat wall list versus parry's general query.

#![allow(missing_docs)] // criterion_group! generates an undocumented function
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use parry2d_f64::na::{Point2, Vector2};
use snn_arena::geometry::Arena;
use snn_arena::{Task, Trial, WheelSpeeds};

/// Steps a trial with a fixed cycle of forward/left/right commands, restarting when done.
fn steps(c: &mut Criterion) {
    let actions = [
        WheelSpeeds::new(2.85, 2.85),
        WheelSpeeds::new(1.425, 2.85),
        WheelSpeeds::new(2.85, 1.425),
    ];
    let mut group = c.benchmark_group("trial_step");
    group.throughput(Throughput::Elements(1));
    for task in [Task::Phototaxis, Task::TMaze] {
        let mut trial = Trial::new(task, 1);
        let mut k = 0u64;
        group.bench_function(task.as_str(), |b| {
            b.iter(|| {
                if trial.is_done() {
                    k += 1;
                    trial = Trial::new(task, k);
                }
                let a = actions[((k + trial.observation().step) / 37 % 3) as usize];
                black_box(trial.step(a).sensors.ir[0])
            })
        });
    }
    group.finish();
}

/// One ray cast against the phototaxis walls: flat list vs parry shapes.
fn rays(c: &mut Criterion) {
    let arena = Arena::phototaxis();
    let o = Point2::new(-0.6, -0.2);
    let d = Vector2::new(0.8, 0.6);
    c.bench_function("ray_flat", |b| {
        b.iter(|| arena.ray_distance(black_box(o), black_box(d), 0.07))
    });
    c.bench_function("ray_parry", |b| {
        b.iter(|| arena.ray_distance_parry(black_box(o), black_box(d), 0.07))
    });
}

criterion_group!(benches, steps, rays);
criterion_main!(benches);
