//! MODEL.md §5: differential-drive kinematics, the bump rule and walls never crossed.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use parry2d_f64::na::Point2;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use snn_arena::geometry::{closed_polyline, Arena};
use snn_arena::robot::{BODY_RADIUS, REVERSE_STEPS};
use snn_arena::world::World;
use snn_arena::{Pose, Task, Trial, WheelSpeeds};

fn world(arena: Arena, pose: Pose) -> World {
    World::new(arena, pose, ChaCha8Rng::seed_from_u64(0))
}

/// §5 straight line: (2, 2) rad/s → v = 0.0205·2 = 0.041 m/s, 2.624 mm per 64 ms step.
#[test]
fn straight_line_moves_2_624_mm_per_step() {
    let mut w = world(Arena::phototaxis(), Pose::new(-0.8, -0.8, FRAC_PI_2));
    for _ in 0..10 {
        let r = w.step(WheelSpeeds::new(2.0, 2.0));
        assert!((r.velocity.0 - 0.041).abs() < 1e-15 && r.velocity.1 == 0.0);
    }
    let p = w.pose();
    assert!((p.x + 0.8).abs() < 1e-12);
    assert!((p.y - (-0.8 + 0.02624)).abs() < 1e-12);
    assert_eq!(p.heading, FRAC_PI_2);
}

/// §5 turn on the spot: (−1, 1) → ω = 0.0205·2/0.052 = 0.788 462 rad/s, 0.050 462 rad/step.
#[test]
fn turn_on_the_spot() {
    let mut w = world(Arena::phototaxis(), Pose::new(-0.8, -0.8, 0.0));
    for _ in 0..5 {
        w.step(WheelSpeeds::new(-1.0, 1.0));
    }
    let p = w.pose();
    assert!((p.x + 0.8).abs() < 1e-12 && (p.y + 0.8).abs() < 1e-12);
    assert!((p.heading - 5.0 * 0.064 * 0.041 / 0.052).abs() < 1e-12);
}

/// §4/§5 "left" action (v/2, v): turning radius v_lin/ω = 0.75·r_w·v / (r_w·v/2/L) = 1.5·L
/// = 0.078 m about the centre (0, 0.078) when starting at the origin heading East.
#[test]
fn left_action_drives_an_arc_of_radius_78_mm() {
    let mut w = world(Arena::phototaxis(), Pose::new(-0.8, -0.8, 0.0));
    for _ in 0..10 {
        w.step(WheelSpeeds::new(1.425, 2.85));
    }
    let p = w.pose();
    let (cx, cy) = (-0.8, -0.8 + 0.078);
    assert!((((p.x - cx).powi(2) + (p.y - cy).powi(2)).sqrt() - 0.078).abs() < 1e-12);
    let omega = 0.0205 * 1.425 / 0.052;
    assert!((p.heading - omega * 0.64).abs() < 1e-12);
}

/// §5 bump: head-on into the West wall. From x = −0.96 facing West, step 1 reaches
/// −0.962624 (clear by 0.376 mm), step 2 would overlap: refused, both sensors fire, then
/// 10 steps reverse 0.01 m each ignoring commands: x = −0.962624 + 0.1.
#[test]
fn bump_refuses_the_move_then_reverses_ten_centimetres() {
    let mut w = world(Arena::phototaxis(), Pose::new(-0.96, 0.0, PI));
    let fwd = WheelSpeeds::new(2.0, 2.0);
    assert!(!w.step(fwd).bump_left);
    let r = w.step(fwd);
    assert!(r.bump_left && r.bump_right && !r.reversing);
    assert_eq!(r.velocity, (0.0, 0.0));
    assert!((w.pose().x + 0.962624).abs() < 1e-12);
    for k in 0..REVERSE_STEPS {
        let r = w.step(WheelSpeeds::new(-6.0, 6.0)); // ignored
        assert!(r.reversing && !r.bump_left && !r.bump_right);
        assert!((r.velocity.0 + 0.01 / 0.064).abs() < 1e-12, "step {k}");
    }
    let p = w.pose();
    assert!((p.x - (-0.962624 + 0.1)).abs() < 1e-12 && p.y.abs() < 1e-12 && p.heading == PI);
    let r = w.step(fwd);
    assert!(!r.reversing && (w.pose().x - (-0.862624 - 0.002624)).abs() < 1e-12);
}

/// §5 bump side from the contact point: facing North-West the West wall is at +45° (left
/// sensor), facing South-West at −45° (right sensor).
#[test]
fn bump_side_follows_the_contact_bearing() {
    for (heading, left, right) in [
        (3.0 * FRAC_PI_4, true, false),
        (-3.0 * FRAC_PI_4, false, true),
    ] {
        let mut w = world(Arena::phototaxis(), Pose::new(-0.962, 0.0, heading));
        let r = w.step(WheelSpeeds::new(3.0, 3.0));
        assert_eq!(
            (r.bump_left, r.bump_right),
            (left, right),
            "heading {heading}"
        );
        assert_eq!(w.reverse_steps_left(), REVERSE_STEPS);
    }
}

/// §5 "a reverse that would collide stops there": in a 0.1 m wide box facing East at
/// x = 0.06, step 2 bumps at x = 0.062624; reversing reaches 0.052624, 0.042624, then in
/// step 3 only two 2.5 mm sub-steps fit (0.037624), and the robot stays there until the 10
/// steps are over.
#[test]
fn reverse_stops_at_the_wall_behind() {
    let outer = closed_polyline(&[(0.0, -0.5), (0.1, -0.5), (0.1, 0.5), (0.0, 0.5)]);
    let mut w = world(
        Arena::new(outer, Vec::new(), Point2::new(0.05, 0.5)),
        Pose::new(0.06, 0.0, 0.0),
    );
    let fwd = WheelSpeeds::new(2.0, 2.0);
    w.step(fwd);
    assert!(w.step(fwd).bump_left);
    let expected_v = [
        -0.15625, -0.15625, -0.078125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    for v in expected_v {
        let r = w.step(fwd);
        assert!(
            r.reversing && (r.velocity.0 - v).abs() < 1e-12,
            "{:?} vs {v}",
            r.velocity
        );
    }
    assert!((w.pose().x - 0.037624).abs() < 1e-12);
    assert!(!w.step(WheelSpeeds::new(-2.0, 2.0)).reversing);
}

/// Bad wheel speeds are sanitised, not a panic: NaN is 0, huge values are clamped.
#[test]
fn nan_and_huge_wheel_speeds_are_safe() {
    let mut w = world(Arena::phototaxis(), Pose::new(-0.8, -0.8, FRAC_PI_2));
    let r = w.step(WheelSpeeds::new(f64::NAN, f64::NAN));
    assert_eq!(r.velocity, (0.0, 0.0));
    let r = w.step(WheelSpeeds::new(1e300, 1e300));
    assert!((r.velocity.0 - 0.0205 * std::f64::consts::TAU).abs() < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// §5: with any wheel commands the body never overlaps or passes a wall.
    #[test]
    fn walls_are_never_crossed(
        seed in any::<u64>(),
        tmaze in any::<bool>(),
        commands in prop::collection::vec((-20.0f64..20.0, -20.0f64..20.0, 1u32..60), 1..40),
    ) {
        let task = if tmaze { Task::TMaze } else { Task::Phototaxis };
        let mut trial = Trial::new(task, seed);
        let arena = Arena::for_task(task);
        for (l, r, n) in commands {
            for _ in 0..n {
                let p = trial.step(WheelSpeeds::new(l, r)).pose;
                let c = Point2::new(p.x, p.y);
                prop_assert!(arena.is_free(c));
                prop_assert!(arena.nearest_wall(c).0 >= BODY_RADIUS);
            }
        }
    }
}
