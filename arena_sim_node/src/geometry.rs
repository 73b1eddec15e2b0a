//! The two arenas (MODEL.md §6, §7) as parry2d shapes, plus the fast queries the
//! simulation runs every step (disc clearance, ray casts, line-of-sight).
//!
//! parry2d defines the shapes: the outer boundary is a closed [`Polyline`], the phototaxis
//! box a [`Cuboid`]. At construction their edges are copied into a small flat list of
//! [`Wall`] segments; the per-step queries loop over that list (8 segments), which is
//! several times faster than parry's general BVH query for so few edges (measured in
//! `benches/world.rs`). [`Arena::ray_distance_parry`] answers the same ray query through
//! parry and the tests check that both agree.

use parry2d_f64::na::{Isometry2, Point2, Vector2};
use parry2d_f64::query::{Ray, RayCast};
use parry2d_f64::shape::{Cuboid, Polyline};

use crate::reading::ArenaReading;

/// One straight wall edge, `a` to `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// First end.
    pub a: Point2<f64>,
    /// Second end.
    pub b: Point2<f64>,
}

/// 2D cross product (z of the 3D cross product).
#[inline]
fn cross(u: Vector2<f64>, v: Vector2<f64>) -> f64 {
    u.x * v.y - u.y * v.x
}

impl Wall {
    /// The point of this wall nearest to `p`.
    #[inline]
    pub fn closest_point(&self, p: Point2<f64>) -> Point2<f64> {
        let e = self.b - self.a;
        let len2 = e.norm_squared();
        let s = if len2 > 0.0 {
            ((p - self.a).dot(&e) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.a + e * s
    }

    /// Where the line `o + t·d` meets this wall: `(t, s)` with `s ∈ [0, 1]` along the wall,
    /// or `None` when parallel or missing the wall.
    #[inline]
    fn intersect(&self, o: Point2<f64>, d: Vector2<f64>) -> Option<f64> {
        let e = self.b - self.a;
        let den = cross(d, e);
        if den.abs() < 1e-15 {
            return None;
        }
        let ao = self.a - o;
        let t = cross(ao, e) / den;
        let s = cross(ao, d) / den;
        if (0.0..=1.0).contains(&s) {
            Some(t)
        } else {
            None
        }
    }
}

/// An arena: its walls, its obstacles and the bulb.
///
/// ```
/// use arena_sim_node::geometry::Arena;
/// use arena_sim_node::Task;
/// use parry2d_f64::na::{Point2, Vector2};
///
/// let arena = Arena::for_task(Task::Phototaxis);
/// // From (-0.8, 0) looking East the box's West face is 0.4 m away.
/// let d = arena.ray_distance(Point2::new(-0.8, 0.0), Vector2::new(1.0, 0.0), 1.0);
/// assert!((d.unwrap() - 0.4).abs() < 1e-12);
/// assert!(arena.is_free(Point2::new(-0.8, -0.8)));
/// assert!(!arena.is_free(Point2::new(0.0, 0.0))); // inside the box
/// ```
#[derive(Debug, Clone)]
pub struct Arena {
    outer: Polyline,
    obstacles: Vec<(Isometry2<f64>, Cuboid)>,
    walls: Vec<Wall>,
    bulb: Point2<f64>,
}

/// A closed polyline through `pts` (last point joined back to the first).
pub fn closed_polyline(pts: &[(f64, f64)]) -> Polyline {
    let vertices: Vec<Point2<f64>> = pts.iter().map(|&(x, y)| Point2::new(x, y)).collect();
    let n = vertices.len() as u32;
    let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
    Polyline::new(vertices, Some(indices))
}

/// The four edges of a cuboid placed at `iso`, counter-clockwise.
fn cuboid_walls(iso: &Isometry2<f64>, cuboid: &Cuboid) -> [Wall; 4] {
    let h = cuboid.half_extents;
    let c =
        [(-h.x, -h.y), (h.x, -h.y), (h.x, h.y), (-h.x, h.y)].map(|(x, y)| iso * Point2::new(x, y));
    [0, 1, 2, 3].map(|i| Wall {
        a: c[i],
        b: c[(i + 1) % 4],
    })
}

impl Arena {
    /// §6: walls at x, y = ±1, a box with corners (±0.4, ±0.4), bulb at (1, 1).
    pub fn phototaxis() -> Arena {
        let outer = closed_polyline(&[(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]);
        let obstacles = vec![(Isometry2::identity(), Cuboid::new(Vector2::new(0.4, 0.4)))];
        Arena::build(outer, obstacles, Point2::new(1.0, 1.0))
    }

    /// §7: a T, stem x ∈ [−0.4, 0.4], y ∈ [−1, 0.2]; cross-bar x ∈ [−1, 1], y ∈ [0.2, 1];
    /// everything else solid. Bulb at (0.5, 1).
    pub fn tmaze() -> Arena {
        let spec = ArenaReading::spec();
        Arena::tmaze_with(spec.crossbar_floor(), spec.tmaze_bulb_x())
    }

    /// The T of §7 with the cross-bar's lower edge at `crossbar_floor` (MODEL.md: 0.2) and
    /// the bulb at (`bulb_x`, 1) (MODEL.md: 0.5).
    pub fn tmaze_with(crossbar_floor: f64, bulb_x: f64) -> Arena {
        let outer = closed_polyline(&[
            (-0.4, -1.0),
            (0.4, -1.0),
            (0.4, crossbar_floor),
            (1.0, crossbar_floor),
            (1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, crossbar_floor),
            (-0.4, crossbar_floor),
        ]);
        Arena::build(outer, Vec::new(), Point2::new(bulb_x, 1.0))
    }

    /// Any arena: a closed outer boundary, solid box obstacles placed by isometries, and
    /// the bulb (used by the two task arenas and by tests that need a narrow corridor).
    pub fn new(
        outer: Polyline,
        obstacles: Vec<(Isometry2<f64>, Cuboid)>,
        bulb: Point2<f64>,
    ) -> Arena {
        Arena::build(outer, obstacles, bulb)
    }

    fn build(
        outer: Polyline,
        obstacles: Vec<(Isometry2<f64>, Cuboid)>,
        bulb: Point2<f64>,
    ) -> Arena {
        let mut walls: Vec<Wall> = outer.segments().map(|s| Wall { a: s.a, b: s.b }).collect();
        for (iso, cuboid) in &obstacles {
            walls.extend(cuboid_walls(iso, cuboid));
        }
        Arena {
            outer,
            obstacles,
            walls,
            bulb,
        }
    }

    /// Every wall edge (outer boundary first, then obstacle faces).
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// The bulb position.
    pub fn bulb(&self) -> Point2<f64> {
        self.bulb
    }

    /// Distance from `p` to the nearest wall and the nearest wall point.
    #[inline]
    pub fn nearest_wall(&self, p: Point2<f64>) -> (f64, Point2<f64>) {
        let mut best = (f64::INFINITY, p);
        for w in &self.walls {
            let c = w.closest_point(p);
            let d2 = (p - c).norm_squared();
            if d2 < best.0 {
                best = (d2, c);
            }
        }
        (best.0.sqrt(), best.1)
    }

    /// Whether `p` lies in the open floor (even-odd rule over all wall edges: inside the
    /// outer boundary and outside every obstacle).
    pub fn is_free(&self, p: Point2<f64>) -> bool {
        let mut inside = false;
        for w in &self.walls {
            let (a, b) = (w.a, w.b);
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Whether a disc of `radius` centred at `p` lies on the floor without touching a wall
    /// closer than `radius` (touching exactly is allowed).
    pub fn disc_clear(&self, p: Point2<f64>, radius: f64) -> bool {
        self.is_free(p) && self.nearest_wall(p).0 >= radius
    }

    /// Distance along the unit direction `dir` from `origin` to the first wall, if within
    /// `max`.
    #[inline]
    pub fn ray_distance(&self, origin: Point2<f64>, dir: Vector2<f64>, max: f64) -> Option<f64> {
        let mut best = f64::INFINITY;
        for w in &self.walls {
            if let Some(t) = w.intersect(origin, dir) {
                if t >= 0.0 && t < best {
                    best = t;
                }
            }
        }
        (best <= max).then_some(best)
    }

    /// The same query as [`Arena::ray_distance`], answered by parry's ray casts on the shapes.
    pub fn ray_distance_parry(
        &self,
        origin: Point2<f64>,
        dir: Vector2<f64>,
        max: f64,
    ) -> Option<f64> {
        let ray = Ray::new(origin, dir);
        let mut best = self
            .outer
            .cast_ray(&Isometry2::identity(), &ray, max, false);
        for (iso, cuboid) in &self.obstacles {
            if let Some(t) = cuboid.cast_ray(iso, &ray, max, true) {
                best = Some(best.map_or(t, |b: f64| b.min(t)));
            }
        }
        best
    }

    /// Whether a wall or obstacle lies strictly between `from` and `to` (a wall that `to`
    /// itself lies on does not count, so a bulb mounted on a wall is visible).
    #[inline]
    pub fn line_blocked(&self, from: Point2<f64>, to: Point2<f64>) -> bool {
        let d = to - from;
        self.walls.iter().any(|w| {
            w.intersect(from, d)
                .is_some_and(|t| (0.0..1.0 - 1e-9).contains(&t))
        })
    }
}
