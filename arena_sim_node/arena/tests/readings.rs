//! The arena's readings (docs/model-notes/readings.md): each alternative to MODEL.md's
//! §5–§7 choices, shown on a small made-up case, and `spec` equal to the plain trial.

use std::f64::consts::{FRAC_PI_2, PI};

use parry2d_f64::na::Point2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use snn_arena::geometry::Arena;
use snn_arena::reading::{
    ArenaReading, BumpRule, CrossBar, IrRange, LightMap, NoiseModel, Occlusion, R1InPhase2,
    ReverseSpeed, RewardZones, TMazeBulb,
};
use snn_arena::robot::{wrap_angle, REVERSE_PER_STEP_VMAX};
use snn_arena::sensors::{irradiance, noisy, sense_clean_in, LIGHT_FAR, LIGHT_NEAR};
use snn_arena::task::{in_r1, in_r2};
use snn_arena::world::World;
use snn_arena::{Pose, Task, Trial, WheelSpeeds};

fn spec() -> ArenaReading {
    ArenaReading::spec()
}

/// `spec` is the plain trial, bit for bit, in both tasks.
#[test]
fn spec_reading_is_the_model_md_trial() {
    for task in [Task::Phototaxis, Task::TMaze] {
        let mut a = Trial::new(task, 11);
        let mut b = Trial::with_reading(task, 11, spec());
        for k in 0..600 {
            let w = if k % 50 < 30 {
                WheelSpeeds::new(2.85, 2.85)
            } else {
                WheelSpeeds::new(1.425, 2.85)
            };
            assert_eq!(a.step(w), b.step(w));
        }
        assert_eq!(a.status(), b.status());
    }
}

/// §5 light: a sensor facing the bulb from behind the box reads 0 when the box occludes
/// it (MODEL.md), and a positive value when nothing occludes.
#[test]
fn unoccluded_light_passes_through_the_box() {
    let arena = Arena::phototaxis();
    // South-west of the box, facing the bulb at (1, 1) (sensor 5 points left: heading −45°).
    let pose = Pose::new(-0.7, -0.7, PI / 4.0 - FRAC_PI_2);
    let (occluded, _) = sense_clean_in(&arena, &pose, &spec());
    let unoccluded = ArenaReading {
        light: Occlusion::Unoccluded,
        ..spec()
    };
    let (open, _) = sense_clean_in(&arena, &pose, &unoccluded);
    assert_eq!(occluded[2], 0.0);
    assert!(open[2] > 0.01, "{open:?}");
}

/// §5 noise: relative noise leaves a dark (0) sensor at 0 and scales with the value;
/// additive noise moves 0 up by as much as the half-width.
#[test]
fn relative_noise_is_a_share_of_the_value() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut additive_max: f64 = 0.0;
    for _ in 0..200 {
        assert_eq!(noisy(NoiseModel::Relative, 0.0, 0.10, &mut rng), 0.0);
        let r = noisy(NoiseModel::Relative, 0.5, 0.10, &mut rng);
        assert!((0.45..=0.55).contains(&r), "{r}");
        additive_max = additive_max.max(noisy(NoiseModel::Additive, 0.0, 0.10, &mut rng));
    }
    assert!(additive_max > 0.05);
}

/// §5 IR range: a wall 5 cm ahead of sensor 0 is seen at 7 cm range, not at 4 cm; touching
/// reads 1 under both.
#[test]
fn short_ir_range_does_not_see_five_cm() {
    let arena = Arena::phototaxis();
    let short = ArenaReading {
        ir_range: IrRange::Cm4,
        ..spec()
    };
    // Sensor 0's axis is −17.2° from the heading; heading +17.2° points it East at x = 1.
    let heading = 17.2 * PI / 180.0;
    let shell_x = |x: f64| Pose::new(x, 0.6, heading);
    // The sensor's shell point is about 0.035 m ahead of the centre along the axis.
    let far = shell_x(1.0 - 0.037 - 0.05);
    let (_, ir7) = sense_clean_in(&arena, &far, &spec());
    let (_, ir4) = sense_clean_in(&arena, &far, &short);
    assert!(ir7[0] > 0.0, "{ir7:?}");
    assert_eq!(ir4[0], 0.0);
    let near = shell_x(1.0 - 0.0375);
    let (_, n7) = sense_clean_in(&arena, &near, &spec());
    let (_, n4) = sense_clean_in(&arena, &near, &short);
    assert!(n7[0] > 0.9 && n4[0] > 0.9, "{n7:?} {n4:?}");
}

/// §5 light map, on a made-up pose just short of the phototaxis goal (centre x + y = 1.5)
/// with sensor 5 facing the bulb and sensor 2 facing away: `inverted` is 1 − the log map
/// (so the dark sensor 2 reads 1), `linear` is (E − E(2.9 m)) / (E(0.05 m) − E(2.9 m)),
/// which here, 0.32 m from the bulb, is 0.024 where the log map reads 0.54.
#[test]
fn light_map_readings_invert_or_linearise_the_log_map() {
    let arena = Arena::phototaxis();
    let pose = Pose::new(0.75, 0.75, -PI / 4.0);
    let under = |light_map| {
        sense_clean_in(
            &arena,
            &pose,
            &ArenaReading {
                light_map,
                ..spec()
            },
        )
        .0
    };
    let (log, inverted, linear) = (
        under(LightMap::Log),
        under(LightMap::Inverted),
        under(LightMap::Linear),
    );
    assert_eq!(log[1], 0.0, "sensor 2 faces away from the bulb");
    assert_eq!((inverted[1], linear[1]), (1.0, 0.0));
    assert_eq!(inverted[2], 1.0 - log[2]);
    // The irradiance behind the log value, mapped linearly.
    let (lo, hi) = (irradiance(LIGHT_FAR, 1.0), irradiance(LIGHT_NEAR, 1.0));
    let e = lo * (hi / lo).powf(log[2]);
    assert!(
        (linear[2] - (e - lo) / (hi - lo)).abs() < 1e-12,
        "{linear:?}"
    );
    assert!((log[2] - 0.541).abs() < 0.005, "{log:?}");
    assert!((linear[2] - 0.0238).abs() < 0.0005, "{linear:?}");
}

/// A world facing the phototaxis arena's East wall, 1 mm short of touching it.
fn world_at_wall(bump: BumpRule) -> World {
    world_at_wall_under(ArenaReading { bump, ..spec() })
}

/// [`world_at_wall`] under any reading.
fn world_at_wall_under(reading: ArenaReading) -> World {
    let rng = ChaCha8Rng::seed_from_u64(1);
    World::with_reading(
        Arena::phototaxis(),
        Pose::new(1.0 - 0.037 - 0.001, 0.6, 0.0),
        rng,
        reading,
    )
}

/// §5 bump, three readings: MODEL.md reverses 1 cm a step for 10 steps ignoring commands;
/// "reverse-at-once" backs 10 cm in the bumping step and obeys the next command; "refuse"
/// does not move back at all.
#[test]
fn bump_readings_reverse_over_ten_steps_at_once_or_not_at_all() {
    let ahead = WheelSpeeds::new(2.85, 2.85);
    let turn = WheelSpeeds::new(-1.0, 1.0);
    let x0 = 1.0 - 0.037 - 0.001;

    let mut spec_world = world_at_wall(BumpRule::Reverse);
    let r = spec_world.step(ahead);
    assert!(r.bump_left && r.bump_right);
    assert_eq!(spec_world.pose().x, x0);
    let r = spec_world.step(turn);
    assert!(r.reversing);
    assert_eq!(
        spec_world.pose().heading,
        0.0,
        "commands ignored while reversing"
    );
    assert!((spec_world.pose().x - (x0 - 0.01)).abs() < 1e-12);

    let mut at_once = world_at_wall(BumpRule::ReverseAtOnce);
    let r = at_once.step(ahead);
    assert!(r.bump_left && r.reversing);
    assert!((at_once.pose().x - (x0 - 0.10)).abs() < 1e-12);
    let r = at_once.step(turn);
    assert!(
        !r.reversing && at_once.pose().heading > 0.0,
        "obeys at once"
    );

    let mut refuse = world_at_wall(BumpRule::Refuse);
    let r = refuse.step(ahead);
    assert!(r.bump_left && !r.reversing);
    assert_eq!(refuse.pose().x, x0);
    let r = refuse.step(turn);
    assert!(!r.reversing && refuse.pose().heading > 0.0);
}

/// §5 reversal speed: under `reverse=vmax` a bump reverses v_max · 64 ms = 3.74 mm a step
/// for the same 10 steps (37.4 mm, not the paper's 10 cm), commands ignored, and the
/// network drives again at step 11; with `bump=reverse-at-once` the 37.4 mm are made in
/// the bumping step.
#[test]
fn vmax_reversal_backs_off_at_the_drive_speed() {
    let ahead = WheelSpeeds::new(2.85, 2.85);
    let turn = WheelSpeeds::new(-1.0, 1.0);
    let x0 = 1.0 - 0.037 - 0.001;
    assert!((REVERSE_PER_STEP_VMAX - 0.0205 * 2.85 * 0.064).abs() < 1e-15);
    let vmax = ArenaReading {
        reverse: ReverseSpeed::Vmax,
        ..spec()
    };
    let mut world = world_at_wall_under(vmax);
    assert!(world.step(ahead).bump_left);
    for k in 1..=10 {
        let r = world.step(turn);
        assert!(r.reversing && world.pose().heading == 0.0, "step {k}");
        let back = k as f64 * REVERSE_PER_STEP_VMAX;
        assert!((world.pose().x - (x0 - back)).abs() < 1e-12, "step {k}");
    }
    assert!(!world.step(turn).reversing && world.pose().heading > 0.0);
    assert!((x0 - world.pose().x - 0.037392).abs() < 1e-6);

    let mut at_once = world_at_wall_under(ArenaReading {
        bump: BumpRule::ReverseAtOnce,
        ..vmax
    });
    assert!(at_once.step(ahead).reversing);
    assert!((at_once.pose().x - (x0 - 10.0 * REVERSE_PER_STEP_VMAX)).abs() < 1e-12);
    assert!(at_once.max_move_per_step() < 0.04);
}

/// §7 zone size: `zones=small` is the arm's last 0.1 m, so (±0.85, 0.6) is in R1/R2 under
/// MODEL.md only and (±0.95, 0.6) under both; a pilot driving to the arm end reaches the
/// small R1 later, in the same run.
#[test]
fn small_zones_are_the_arms_last_tenth_of_a_metre() {
    let small = ArenaReading {
        zones: RewardZones::Small,
        ..spec()
    };
    for (x, in_spec, in_small) in [
        (0.85, true, false),
        (0.95, true, true),
        (0.75, false, false),
    ] {
        let (left, right) = (Pose::new(-x, 0.6, 0.0), Pose::new(x, 0.6, 0.0));
        assert_eq!(in_r1(&left, &spec()), in_spec, "{x}");
        assert_eq!(in_r2(&right, &spec()), in_spec, "{x}");
        assert_eq!(in_r1(&left, &small), in_small, "{x}");
        assert_eq!(in_r2(&right, &small), in_small, "{x}");
        assert!(!in_r1(&right, &small) && !in_r2(&left, &small));
    }
    let steps_to_r1 = |reading| {
        let mut trial = Trial::with_reading(Task::TMaze, 4, reading);
        drive_to_r1_twice(&mut trial, -0.95, 4000);
        let status = trial.status();
        assert!(status.reached_r1, "{status:?}");
        status.steps_phase1
    };
    let (arm_end, small_end) = (steps_to_r1(spec()), steps_to_r1(small));
    // 0.1 m more at 3.7 mm a step: about 27 steps.
    assert!(
        small_end >= arm_end + 20 && small_end <= arm_end + 40,
        "{arm_end} → {small_end}"
    );
}

/// §7 bulb and cross-bar: "top-centre" puts the bulb at (0, 1); "narrow" makes the
/// cross-bar y ∈ [0.6, 1], so (−0.7, 0.4) is inside the wide T only.
#[test]
fn tmaze_bulb_and_crossbar_readings_change_the_arena() {
    let centre = ArenaReading {
        bulb: TMazeBulb::TopCentre,
        ..spec()
    };
    assert_eq!(
        Arena::for_reading(Task::TMaze, &centre).bulb(),
        Point2::new(0.0, 1.0)
    );
    assert_eq!(Arena::tmaze().bulb(), Point2::new(0.5, 1.0));
    let narrow = ArenaReading {
        crossbar: CrossBar::Narrow,
        ..spec()
    };
    let p = Point2::new(-0.7, 0.4);
    assert!(Arena::tmaze().is_free(p));
    assert!(!Arena::for_reading(Task::TMaze, &narrow).is_free(p));
    assert!(Arena::for_reading(Task::TMaze, &narrow).is_free(Point2::new(-0.7, 0.8)));
}

/// A pilot with any wheel speeds: spin towards the waypoint, then drive to it.
fn pilot(pose: &Pose, to: (f64, f64)) -> WheelSpeeds {
    let want = (to.1 - pose.y).atan2(to.0 - pose.x);
    let err = wrap_angle(want - pose.heading);
    if err.abs() > 0.05 {
        let s = 1.0f64.copysign(err);
        WheelSpeeds::new(-s, s)
    } else {
        WheelSpeeds::new(2.85, 2.85)
    }
}

/// Drives up the stem to the cross-bar and along to (`end_x`, 0.6) in R1, in both phases,
/// until the trial is done or `limit` steps have passed.
fn drive_to_r1_twice(trial: &mut Trial, end_x: f64, limit: u64) {
    let mut waypoint = 0;
    let mut phase = 1;
    for _ in 0..limit {
        if trial.is_done() {
            return;
        }
        let obs = *trial.observation();
        if obs.phase != phase {
            phase = obs.phase;
            waypoint = 0;
        }
        let target = if waypoint == 0 {
            (obs.pose.x, 0.6)
        } else {
            (end_x, 0.6)
        };
        if waypoint == 0 && obs.pose.y > 0.55 {
            waypoint = 1;
        }
        trial.step(pilot(&obs.pose, target));
    }
}

/// §7 phase 2 entering R1: MODEL.md lets the run go on; "ends-run" ends it there with
/// fitness 4000 + st₁.
#[test]
fn entering_r1_in_phase_2_ends_the_run_under_ends_run() {
    let ends = ArenaReading {
        r1_in_phase2: R1InPhase2::EndsRun,
        ..spec()
    };
    let mut trial = Trial::with_reading(Task::TMaze, 4, ends);
    drive_to_r1_twice(&mut trial, -0.9, 8000);
    let status = trial.status();
    assert!(trial.is_done() && status.reached_r1 && !status.reached_goal);
    assert!(status.steps_phase2 < 4000, "{status:?}");
    assert_eq!(trial.fitness(), 4000.0 + status.steps_phase1 as f64);

    let mut goes_on = Trial::with_reading(Task::TMaze, 4, spec());
    drive_to_r1_twice(&mut goes_on, -0.9, status.step);
    assert_eq!(goes_on.status().step, status.step);
    assert!(!goes_on.is_done(), "MODEL.md: the run goes on in R1");
}
