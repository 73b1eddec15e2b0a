//! MODEL.md §5: IR curve, light irradiance and its map, occlusion, noise; and the flat
//! wall queries agree with parry's.

use std::f64::consts::{FRAC_PI_2, PI};

use parry2d_f64::na::{Point2, Vector2};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use snn_arena::geometry::Arena;
use snn_arena::sensors::{
    ir_raw, ir_scaled, irradiance, light_scaled, sense, sense_clean, IR_NOISE, LIGHT_FAR,
    LIGHT_NEAR, LIGHT_NOISE, MOUNTS,
};
use snn_arena::Pose;

const SPAN: f64 = 4095.0 - 67.19;

/// §5 IR curve: the table's points, linear between them, 0 beyond 7 cm, 1 touching.
#[test]
fn ir_curve_points() {
    assert_eq!(ir_scaled(Some(0.0)), 1.0);
    assert!((ir_scaled(Some(0.01)) - (1465.73 - 67.19) / SPAN).abs() < 1e-12); // 0.3472
    assert!((ir_scaled(Some(0.02)) - (383.84 - 67.19) / SPAN).abs() < 1e-12); // 0.0786
    assert_eq!(ir_scaled(Some(0.07)), 0.0);
    assert_eq!(ir_scaled(None), 0.0);
    assert!((ir_raw(Some(0.0025)) - (4095.0 + 2133.33) / 2.0).abs() < 1e-9);
    let mut last = 2.0;
    for k in 0..=70 {
        let v = ir_scaled(Some(f64::from(k) * 0.001));
        assert!(v < last && (0.0..=1.0).contains(&v));
        last = v;
    }
}

/// The IR ray starts at the shell: 6 mm out for the side sensors, 5.378 mm for sensor 0
/// (p·u = 0.0316154, t = −p·u + √((p·u)² − |p|² + r²) = 0.0053783).
#[test]
fn ir_rays_start_at_the_shell() {
    assert!((MOUNTS[1].shell_offset() - 0.006).abs() < 1e-12);
    assert!((MOUNTS[2].shell_offset() - 0.006).abs() < 1e-12);
    assert!((MOUNTS[0].shell_offset() - 0.0053783).abs() < 1e-7);
}

/// Facing North at x = −0.95 the left sensor (position 5) looks West: shell at −0.987,
/// wall 13 mm away → raw 1465.73 + 0.6·(601.46 − 1465.73) = 947.168. The right sensor
/// sees the box 0.513 m away: nothing.
#[test]
fn ir_sees_the_west_wall() {
    let (_, ir) = sense_clean(&Arena::phototaxis(), &Pose::new(-0.95, 0.0, FRAC_PI_2));
    assert!((ir[2] - (947.168 - 67.19) / SPAN).abs() < 1e-9);
    assert_eq!(ir[1], 0.0);
    assert_eq!(ir[0], 0.0);
}

/// §5 light: E = 15·max(0, cos φ)/(4π d²) — inverse square and cosine law.
#[test]
fn irradiance_inverse_square_and_cosine() {
    let e1 = irradiance(1.0, 1.0);
    assert!((e1 - 15.0 / (4.0 * PI)).abs() < 1e-15); // 1.193 662 W/m²
    assert!((irradiance(2.0, 1.0) - e1 / 4.0).abs() < 1e-15);
    assert!((irradiance(1.0, 0.5) - e1 / 2.0).abs() < 1e-15);
    assert_eq!(irradiance(1.0, -0.3), 0.0);
}

/// The light map: ln(E/E(2.9 m))/ln(E(0.05 m)/E(2.9 m)); at 1 m facing the bulb that is
/// ln 2.9 / ln 58 = 0.262 215.
#[test]
fn light_map_is_logarithmic_between_far_and_near() {
    assert_eq!(light_scaled(0.0), 0.0);
    assert!(light_scaled(irradiance(LIGHT_FAR, 1.0)).abs() < 1e-12);
    assert!((light_scaled(irradiance(LIGHT_NEAR, 1.0)) - 1.0).abs() < 1e-12);
    assert!((light_scaled(irradiance(1.0, 1.0)) - 2.9f64.ln() / 58f64.ln()).abs() < 1e-12);
    assert_eq!(light_scaled(irradiance(0.01, 1.0)), 1.0);
    assert!(light_scaled(irradiance(2.0, 1.0)) > light_scaled(irradiance(2.1, 1.0)));
}

/// §5/§6 the box is three-dimensional: from (−0.6, −0.6) the bulb at (1, 1) is behind it.
/// From (−0.6, 0.6) the line passes above the box (y = 0.65 at x = −0.4) and is clear.
#[test]
fn the_box_hides_the_bulb() {
    let arena = Arena::phototaxis();
    let (hidden, _) = sense_clean(&arena, &Pose::new(-0.6, -0.6, PI / 4.0));
    assert_eq!(hidden, [0.0; 3]);
    let (seen, _) = sense_clean(&arena, &Pose::new(-0.6, 0.6, 0.25f64.atan()));
    assert!(seen[0] > 0.1); // d ≈ 1.65 m: ln(2.9/1.65)/ln 58 ≈ 0.139
}

/// §7: from (0.3, −0.9) the line to the bulb (0.5, 1) crosses the stem's right wall
/// (x = 0.4 at y = 0.05); from (0, −0.5) it leaves the stem through its open top. Sensor 0
/// there sits at (0.01, −0.47): d² = 0.49² + 1.47² = 2.401, bulb bearing atan2(1.47, 0.49),
/// axis π/2 − 17.2°.
#[test]
fn tmaze_walls_hide_the_bulb() {
    let arena = Arena::tmaze();
    let (hidden, _) = sense_clean(&arena, &Pose::new(0.3, -0.9, FRAC_PI_2));
    assert_eq!(hidden, [0.0; 3]);
    let (seen, _) = sense_clean(&arena, &Pose::new(0.0, -0.5, FRAC_PI_2));
    let phi = 1.47f64.atan2(0.49) - (FRAC_PI_2 - 17.2f64.to_radians());
    let expected = light_scaled(15.0 * phi.cos() / (4.0 * PI * 2.401));
    assert!(
        (seen[0] - expected).abs() < 1e-12,
        "{} vs {expected}",
        seen[0]
    );
    // The right sensor at (0.031, −0.5) faces East: cos φ = 0.469/d, d² = 0.469² + 1.5².
    let d2: f64 = 0.469 * 0.469 + 1.5 * 1.5;
    let expected = light_scaled(15.0 * (0.469 / d2.sqrt()) / (4.0 * PI * d2));
    assert!(
        (seen[1] - expected).abs() < 1e-12,
        "{} vs {expected}",
        seen[1]
    );
    assert_eq!(seen[2], 0.0); // the left sensor faces West, away from the bulb
}

/// §5 noise: uniform ±0.10 on light, ±0.02 on IR, then clamped to [0, 1].
#[test]
fn noise_stays_within_its_bounds() {
    let arena = Arena::phototaxis();
    let pose = Pose::new(0.5, 0.95, 0.0); // light 0 ≈ 0.44, IR 5 ≈ 0.22 (wall 13 mm away)
    let (light, ir) = sense_clean(&arena, &pose);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let (mut max_l, mut max_i) = (0.0f64, 0.0f64);
    for _ in 0..2000 {
        let r = sense(&arena, &pose, &mut rng);
        for k in 0..3 {
            for (v, c, amp, m) in [
                (r.light[k], light[k], LIGHT_NOISE, &mut max_l),
                (r.ir[k], ir[k], IR_NOISE, &mut max_i),
            ] {
                assert!((0.0..=1.0).contains(&v));
                if c > amp && c < 1.0 - amp {
                    assert!((v - c).abs() <= amp);
                    *m = m.max((v - c).abs());
                }
            }
        }
    }
    assert!(
        max_l > 0.09 && max_i > 0.018,
        "noise spans its range: {max_l} {max_i}"
    );
}

proptest! {
    /// The flat wall list answers ray casts exactly as parry's shapes do.
    #[test]
    fn flat_ray_cast_matches_parry(x in -0.99f64..0.99, y in -0.99f64..0.99, a in -PI..PI, tmaze in any::<bool>()) {
        let arena = if tmaze { Arena::tmaze() } else { Arena::phototaxis() };
        let o = Point2::new(x, y);
        prop_assume!(arena.is_free(o));
        let d = Vector2::new(a.cos(), a.sin());
        for max in [0.07, 3.0] {
            let flat = arena.ray_distance(o, d, max);
            let parry = arena.ray_distance_parry(o, d, max);
            match (flat, parry) {
                (Some(f), Some(p)) => prop_assert!((f - p).abs() < 1e-9, "{f} vs {p}"),
                (None, None) => {}
                other => prop_assert!(false, "disagree: {other:?}"),
            }
        }
    }
}

/// The wall queries as a plain loop over every wall ([`Wall`]'s own tests), which the
/// arena's queries, skipping the walls out of reach, must answer bit for bit.
mod plain {
    use parry2d_f64::na::{Point2, Vector2};
    use snn_arena::geometry::Arena;

    pub fn nearest_wall(arena: &Arena, p: Point2<f64>) -> (f64, Point2<f64>) {
        let mut best = (f64::INFINITY, p);
        for w in arena.walls() {
            let c = w.closest_point(p);
            let d2 = (p - c).norm_squared();
            if d2 < best.0 {
                best = (d2, c);
            }
        }
        (best.0.sqrt(), best.1)
    }

    pub fn ray_distance(arena: &Arena, o: Point2<f64>, d: Vector2<f64>, max: f64) -> Option<f64> {
        let hits = arena.walls().iter().filter_map(|w| w.intersect(o, d));
        let best = hits.filter(|&t| t >= 0.0).fold(f64::INFINITY, f64::min);
        (best <= max).then_some(best)
    }

    pub fn line_blocked(arena: &Arena, from: Point2<f64>, to: Point2<f64>) -> bool {
        let d = to - from;
        let hits = arena.walls().iter().filter_map(|w| w.intersect(from, d));
        hits.into_iter().any(|t| (0.0..1.0 - 1e-9).contains(&t))
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// Skipping the walls out of reach changes no answer, to the bit: near walls, at
    /// corners and far from everything, in both arenas, for short and long reaches.
    #[test]
    fn queries_that_skip_walls_answer_as_every_wall_does(
        x in -1.1f64..1.1, y in -1.1f64..1.1, a in -PI..PI, r in 0.0f64..0.2,
        tmaze in any::<bool>(),
    ) {
        let arena = if tmaze { Arena::tmaze() } else { Arena::phototaxis() };
        let p = Point2::new(x, y);
        let (d, c) = plain::nearest_wall(&arena, p);
        let (got_d, got_c) = arena.nearest_wall(p);
        prop_assert_eq!((got_d.to_bits(), got_c), (d.to_bits(), c));
        prop_assert_eq!(arena.wall_within(p, r), d < r);
        prop_assert_eq!(arena.wall_within(p, d), false, "exactly at the distance");
        let dir = Vector2::new(a.cos(), a.sin());
        for max in [0.0, 0.04, 0.07 + r, 3.0] {
            let want = plain::ray_distance(&arena, p, dir, max).map(f64::to_bits);
            prop_assert_eq!(arena.ray_distance(p, dir, max).map(f64::to_bits), want);
            prop_assert_eq!(arena.ray_distance(p, dir * 2.5, max).map(f64::to_bits),
                plain::ray_distance(&arena, p, dir * 2.5, max).map(f64::to_bits));
        }
        let to = arena.bulb();
        prop_assert_eq!(arena.line_blocked(p, to), plain::line_blocked(&arena, p, to));
        let near = p + dir * r;
        prop_assert_eq!(arena.line_blocked(p, near), plain::line_blocked(&arena, p, near));
    }
}
