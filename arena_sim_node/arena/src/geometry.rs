//! The two arenas (MODEL.md §6, §7) as parry2d shapes, plus the fast queries the
//! simulation runs every step (disc clearance, ray casts, line-of-sight).
//!
//! parry2d defines the shapes: the outer boundary is a closed [`Polyline`], the phototaxis
//! box a [`Cuboid`]. At construction their edges are copied into a small flat list of
//! [`Wall`] segments; the per-step queries loop over that list (8 segments), which is
//! several times faster than parry's general BVH query for so few edges (measured in
//! `benches/world.rs`). [`Arena::ray_distance_parry`] answers the same ray query through
//! parry and the tests check that both agree.
//!
//! Each wall also keeps its direction, squared length and bounding box (`Edge`), so a
//! query first skips the walls whose box is clearly out of its reach (by more than
//! `SLACK`, far above any rounding): the answers are those of testing every wall,
//! bit for bit (`tests/sensors.rs` checks them against a plain loop).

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

/// Margin, m, by which a wall's bounding box must miss a query's reach to be skipped:
/// rounding in the queries is ~1e-16 m on coordinates of ~1 m.
const SLACK: f64 = 1e-9;

/// A wall as the queries read it: its first end, direction `b − a`, squared length and
/// bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Edge {
    a: Point2<f64>,
    e: Vector2<f64>,
    len2: f64,
    lo: Point2<f64>,
    hi: Point2<f64>,
}

impl Edge {
    fn new(w: &Wall) -> Edge {
        let e = w.b - w.a;
        Edge {
            a: w.a,
            e,
            len2: e.norm_squared(),
            lo: Point2::new(w.a.x.min(w.b.x), w.a.y.min(w.b.y)),
            hi: Point2::new(w.a.x.max(w.b.x), w.a.y.max(w.b.y)),
        }
    }

    /// Whether every point of the wall is more than `reach` + [`SLACK`] from `p` along x
    /// or along y (so farther than `reach`, whatever the rounding).
    #[inline(always)]
    fn beyond(&self, p: Point2<f64>, reach: f64) -> bool {
        let r = reach + SLACK;
        p.x < self.lo.x - r || p.x > self.hi.x + r || p.y < self.lo.y - r || p.y > self.hi.y + r
    }

    /// Whether the wall's bounding box and the box from `lo` to `hi` are more than
    /// [`SLACK`] apart.
    #[inline(always)]
    fn apart(&self, lo: Point2<f64>, hi: Point2<f64>) -> bool {
        hi.x < self.lo.x - SLACK
            || lo.x > self.hi.x + SLACK
            || hi.y < self.lo.y - SLACK
            || lo.y > self.hi.y + SLACK
    }

    /// Squared distance from `p` to the wall and the wall point nearest to `p`
    /// ([`Wall::closest_point`]).
    #[inline(always)]
    fn nearest(&self, p: Point2<f64>) -> (f64, Point2<f64>) {
        let c = segment_point_nearest(self.a, self.e, self.len2, p);
        ((p - c).norm_squared(), c)
    }

    /// [`Wall::intersect`].
    #[inline(always)]
    fn intersect(&self, o: Point2<f64>, d: Vector2<f64>) -> Option<f64> {
        line_hit(self.a, self.e, o, d)
    }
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
        segment_point_nearest(self.a, e, e.norm_squared(), p)
    }

    /// Where the line `o + t·d` meets this wall: `(t, s)` with `s ∈ [0, 1]` along the wall,
    /// or `None` when parallel or missing the wall.
    #[inline]
    pub fn intersect(&self, o: Point2<f64>, d: Vector2<f64>) -> Option<f64> {
        line_hit(self.a, self.b - self.a, o, d)
    }
}

/// The point of the wall from `a` along `e` (squared length `len2`) nearest to `p`.
#[inline(always)]
fn segment_point_nearest(
    a: Point2<f64>,
    e: Vector2<f64>,
    len2: f64,
    p: Point2<f64>,
) -> Point2<f64> {
    let s = if len2 > 0.0 {
        ((p - a).dot(&e) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + e * s
}

/// Where the line `o + t·d` meets the wall from `a` along `e`: `t`, if it meets it at
/// `a + s·e` with `s ∈ [0, 1]` and is not parallel to it.
#[inline(always)]
fn line_hit(a: Point2<f64>, e: Vector2<f64>, o: Point2<f64>, d: Vector2<f64>) -> Option<f64> {
    let den = cross(d, e);
    if den.abs() < 1e-15 {
        return None;
    }
    let ao = a - o;
    let t = cross(ao, e) / den;
    let s = cross(ao, d) / den;
    if (0.0..=1.0).contains(&s) {
        Some(t)
    } else {
        None
    }
}

/// An arena: its walls, its obstacles and the bulb.
///
/// ```
/// use snn_arena::geometry::Arena;
/// use snn_arena::Task;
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
    /// `walls` as the queries read them.
    edges: Vec<Edge>,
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
            edges: walls.iter().map(Edge::new).collect(),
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
        for edge in &self.edges {
            let (d2, c) = edge.nearest(p);
            if d2 < best.0 {
                best = (d2, c);
            }
        }
        (best.0.sqrt(), best.1)
    }

    /// Whether a wall lies closer than `radius` to `p`: `nearest_wall(p).0 < radius`, with
    /// the walls clearly out of reach skipped (a square root is monotonic, so the
    /// nearest is closer than `radius` exactly when one of them is).
    #[inline]
    pub fn wall_within(&self, p: Point2<f64>, radius: f64) -> bool {
        self.edges
            .iter()
            .any(|edge| !edge.beyond(p, radius) && edge.nearest(p).0.sqrt() < radius)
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
        self.is_free(p) && !self.wall_within(p, radius)
    }

    /// Distance along the unit direction `dir` from `origin` to the first wall, if within
    /// `max`.
    #[inline]
    pub fn ray_distance(&self, origin: Point2<f64>, dir: Vector2<f64>, max: f64) -> Option<f64> {
        // A wall whose every point is farther than max·|dir| is hit, if at all, beyond
        // max: skipped, it leaves the answer as it is (|dir| ≤ |x| + |y|).
        let reach = max * (dir.x.abs() + dir.y.abs());
        let mut best = f64::INFINITY;
        for edge in &self.edges {
            if edge.beyond(origin, reach) {
                continue;
            }
            if let Some(t) = edge.intersect(origin, dir) {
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
        // A crossing lies in both segments' boxes.
        let lo = Point2::new(from.x.min(to.x), from.y.min(to.y));
        let hi = Point2::new(from.x.max(to.x), from.y.max(to.y));
        self.edges.iter().any(|edge| {
            !edge.apart(lo, hi)
                && edge
                    .intersect(from, d)
                    .is_some_and(|t| (0.0..1.0 - 1e-9).contains(&t))
        })
    }
}
