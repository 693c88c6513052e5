//! Trajectory pieces: straight lines and circular arcs flown at constant speed, the search-flight
//! rule, and exact detection instants (circle–segment and circle–arc intersections).

use crate::geometry::{angle_of, normalize_angle, Pose, Turn, TwoSegmentPath};
use nalgebra::{Point2, Vector2};
use std::f64::consts::{PI, TAU};

/// Distance tolerance for "on the boundary", metres.
const BOUNDARY_TOLERANCE: f64 = 1e-7;

/// Most turns [`SearchRule::piece_from`] takes at once at one instant, each too short to take
/// any time there, before it returns the piece that follows them.
const MAX_INSTANT_TURNS: usize = 8;

/// Most search pieces [`SearchRule::advance`] follows. Each piece of a flight that re-enters
/// the zone is at least a fraction of the zone long, so a mission within the engine's horizon
/// needs far fewer; past it [`FlightError::PieceLimit`] says so.
pub const MAX_ADVANCE_PIECES: usize = 1_000_000;

/// Why a search flight could not be followed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FlightError {
    #[error("search flight from t = {from} s needed more than {MAX_ADVANCE_PIECES} pieces to reach t = {to} s")]
    PieceLimit { from: f64, to: f64 },
}

/// The geometric part of a piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    Line {
        start: Point2<f64>,
        heading: f64,
    },
    Arc {
        center: Point2<f64>,
        radius: f64,
        /// Angle of `start − center`.
        start_angle: f64,
        /// +1 counter-clockwise, −1 clockwise.
        sign: f64,
    },
}

impl Motion {
    /// The pose after flying `s` metres of this motion from its start, computed from its
    /// parameters.
    pub fn pose_after(&self, s: f64) -> Pose {
        match *self {
            Motion::Line { start, heading } => {
                let (sin, cos) = heading.sin_cos();
                Pose {
                    position: start + s * Vector2::new(cos, sin),
                    heading,
                }
            }
            Motion::Arc {
                center,
                radius,
                start_angle,
                sign,
            } => {
                let angle = start_angle + sign * s / radius;
                let (sin, cos) = angle.sin_cos();
                Pose {
                    position: center + radius * Vector2::new(cos, sin),
                    heading: normalize_angle(angle + sign * PI / 2.0),
                }
            }
        }
    }
}

/// A piece of trajectory flown from `start_time` to `end_time` (possibly infinite) at `speed`.
/// The end is stored, not the duration, so that pieces chained end to start and coalition
/// arrivals land on exactly the computed instants.
///
/// The start pose is stored too: an arc's pose rebuilt from its centre and angle can differ
/// from the pose it was started from in the last bit, and a Dubins longest path from a target
/// exactly ahead changes by a whole loop with it. So every reader of a piece's start (the
/// engine at a formation, the plan simulator, the bounds) gets the one pose the piece was
/// started from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub motion: Motion,
    /// The pose at `start_time`.
    pub start_pose: Pose,
    pub start_time: f64,
    pub end_time: f64,
    pub speed: f64,
}

impl Piece {
    /// A piece whose start pose is its motion's own, computed from its parameters.
    pub fn new(motion: Motion, start_time: f64, end_time: f64, speed: f64) -> Piece {
        Piece {
            motion,
            start_pose: motion.pose_after(0.0),
            start_time,
            end_time,
            speed,
        }
    }

    pub fn end_time(&self) -> f64 {
        self.end_time
    }

    pub fn duration(&self) -> f64 {
        self.end_time - self.start_time
    }

    /// Pose at absolute time `t` (clamped to the piece's start): the stored start pose where
    /// nothing has been flown yet.
    pub fn pose_at(&self, t: f64) -> Pose {
        let s = (t - self.start_time).max(0.0) * self.speed;
        if s == 0.0 {
            return self.start_pose;
        }
        self.motion.pose_after(s)
    }

    /// Pose at the end of the piece (finite pieces only).
    pub fn end_pose(&self) -> Pose {
        self.pose_at(self.end_time())
    }

    /// First absolute time in `[start_time, end_time]` at which the flown point is within `range`
    /// of `point`, if any.
    pub fn first_within(&self, point: &Point2<f64>, range: f64) -> Option<f64> {
        let local = match self.motion {
            Motion::Line { start, heading } => {
                let (sin, cos) = heading.sin_cos();
                let u = Vector2::new(cos, sin);
                let w = start - point;
                let b = w.dot(&u);
                let c = w.norm_squared() - range * range;
                if c <= 0.0 {
                    Some(0.0)
                } else {
                    let disc = b * b - c;
                    if disc < 0.0 {
                        None
                    } else {
                        let s = -b - disc.sqrt();
                        (s >= 0.0).then_some(s / self.speed)
                    }
                }
            }
            Motion::Arc {
                center,
                radius,
                start_angle,
                sign,
            } => {
                let w = point - center;
                let d = w.norm();
                if d == 0.0 {
                    (radius <= range).then_some(0.0)
                } else {
                    // |flown − point|² = d² + r² − 2 r d cos(θ − ψ) ≤ R²  ⇔  cos(θ − ψ) ≥ k
                    let k = (d * d + radius * radius - range * range) / (2.0 * radius * d);
                    if k > 1.0 {
                        None
                    } else if k <= -1.0 {
                        Some(0.0)
                    } else {
                        let half = k.acos();
                        let psi = angle_of(w);
                        // offset in (−π, π]
                        let mut offset = normalize_angle(start_angle - psi);
                        if offset > PI {
                            offset -= TAU;
                        }
                        if offset.abs() <= half {
                            Some(0.0)
                        } else {
                            let travel = if sign > 0.0 {
                                normalize_angle(-half - offset)
                            } else {
                                normalize_angle(offset - half)
                            };
                            Some(travel * radius / self.speed)
                        }
                    }
                }
            }
        }?;
        (self.start_time + local <= self.end_time).then_some(self.start_time + local)
    }

    /// Length flown over the piece (infinite pieces: infinite).
    pub fn length(&self) -> f64 {
        self.duration() * self.speed
    }
}

/// The pieces of a two-segment path flown from `start_time` at `speed`, ending exactly at
/// `arrival` (so that all members of a coalition arrive at the same instant).
pub fn path_pieces(path: &TwoSegmentPath, start_time: f64, arrival: f64, speed: f64) -> Vec<Piece> {
    let mut pieces = Vec::with_capacity(2);
    let arc_time = path.arc_length() / speed;
    if path.turn != Turn::Straight && path.omega > 0.0 {
        let center = path.center.expect("arcs have centres");
        pieces.push(Piece {
            motion: Motion::Arc {
                center,
                radius: path.radius,
                start_angle: angle_of(path.start.position - center),
                sign: path.turn.sign(),
            },
            start_pose: path.start,
            start_time,
            end_time: (start_time + arc_time).min(arrival),
            speed,
        });
    }
    let line_start = start_time + if pieces.is_empty() { 0.0 } else { arc_time };
    let line = Motion::Line {
        start: path.exit,
        heading: path.incoming_heading,
    };
    pieces.push(Piece {
        motion: line,
        start_pose: line.pose_after(0.0),
        start_time: line_start.min(arrival),
        end_time: arrival,
        speed,
    });
    pieces
}

/// The search-flight rule for a square fly zone `[low, high]²`: straight while inside,
/// a counter-clockwise minimum-radius turn while outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRule {
    pub low: f64,
    pub high: f64,
    pub turn_radius: f64,
    pub speed: f64,
}

impl SearchRule {
    /// The search flight of `scenario`'s UAVs.
    pub fn for_scenario(scenario: &crate::Scenario) -> Self {
        let (low, high) = scenario.fly_zone();
        SearchRule {
            low,
            high,
            turn_radius: scenario.min_turn_radius,
            speed: scenario.speed,
        }
    }

    fn inside(&self, p: &Point2<f64>) -> bool {
        let lo = self.low - BOUNDARY_TOLERANCE;
        let hi = self.high + BOUNDARY_TOLERANCE;
        (lo..=hi).contains(&p.x) && (lo..=hi).contains(&p.y)
    }

    /// The search piece that starts at `pose` at time `t`: straight to the zone's boundary while
    /// inside, a counter-clockwise `turn_radius` arc until re-entry while outside (or heading out
    /// on the boundary). An arc that never re-enters lasts for ever.
    pub fn piece_from(&self, pose: &Pose, t: f64) -> Piece {
        self.piece_within(pose, t, 0)
    }

    /// [`SearchRule::piece_from`], after `turns` turns taken at once at `t`.
    fn piece_within(&self, pose: &Pose, t: f64, turns: usize) -> Piece {
        if let Some(line) = self.line_from(pose, t) {
            return line;
        }
        let r = self.turn_radius;
        let (sin, cos) = pose.heading.sin_cos();
        let center = Point2::new(pose.position.x - r * sin, pose.position.y + r * cos);
        let start_angle = angle_of(pose.position - center);
        let motion = Motion::Arc {
            center,
            radius: r,
            start_angle,
            sign: 1.0,
        };
        let mut sweep = self.reentry_angle(&center, start_angle);
        // On a wall, heading out along it, the crossing test can lose a re-entry to rounding
        // (`wall_reentry`); the sweep the geometry gives there stands in for it, where the
        // flight can go on straight from its end.
        if let Some((exact, slack)) = self.wall_reentry(pose) {
            if sweep.is_none_or(|a| a > exact + slack)
                && self.line_from(&motion.pose_after(exact * r), t).is_some()
            {
                sweep = Some(exact);
            }
        }
        let end_time = sweep.map_or(f64::INFINITY, |a| t + a * r / self.speed);
        // A turn too short to take any time at `t` would end where it starts, and the flight
        // would stall there; it is taken at once (a heading change of less than a rounding unit
        // of `t` times speed / r) and the flight goes on from where it ends.
        if let Some(a) = sweep.filter(|_| end_time == t) {
            let end = motion.pose_after(a * r);
            if let Some(line) = self.line_from(&end, t) {
                return line;
            }
            if turns < MAX_INSTANT_TURNS && end != *pose {
                return self.piece_within(&end, t, turns + 1);
            }
        }
        Piece {
            motion,
            start_pose: *pose,
            start_time: t,
            end_time,
            speed: self.speed,
        }
    }

    /// The straight piece from `pose` at `t` to the zone's boundary; `None` unless `pose` is
    /// inside the zone (within its tolerance) with more than the tolerance to fly.
    fn line_from(&self, pose: &Pose, t: f64) -> Option<Piece> {
        if !self.inside(&pose.position) {
            return None;
        }
        let exit = self.exit_distance(pose);
        (exit > BOUNDARY_TOLERANCE).then(|| Piece {
            motion: Motion::Line {
                start: pose.position,
                heading: pose.heading,
            },
            start_pose: *pose,
            start_time: t,
            end_time: t + exit / self.speed,
            speed: self.speed,
        })
    }

    /// The re-entry sweep of the counter-clockwise turn from a UAV at a wall heading out of the
    /// zone by an angle α, with the slack within which the crossing test's own sweep agrees with
    /// it; `None` where no wall is so, or where the turn does not cross that wall's segment.
    /// Taken from the pose, it keeps the crossing that the test computed from the turning
    /// circle's centre misses when α is small: the centre rounds onto the line r from the wall,
    /// the crossing becomes a tangency, and the turn would circle for ever, inside the zone
    /// when it turns back in.
    ///
    /// With e the UAV's distance beyond the wall (negative inside, within the boundary
    /// tolerance), the point's distance beyond it after a sweep φ is e + r(cos(α ∓ φ) − cos α),
    /// − where the turn points back in. It crosses back after
    /// φ = α + 2 asin √(sin²(α/2) + e/2r) turning back in (2α on the wall), and after
    /// φ = 2π − α − 2 asin √(sin²(α/2) − e/2r) turning further out (2π − 2α on the wall); a
    /// negative radicand means it never crosses. Along the wall it has then moved
    /// r(sin α − sin(α − φ)) or r(sin(α + φ) − sin α).
    fn wall_reentry(&self, pose: &Pose) -> Option<(f64, f64)> {
        let u = pose.direction();
        let p = pose.position;
        let r = self.turn_radius;
        let walls = [
            (p.x, self.low, Vector2::new(-1.0, 0.0)),
            (p.x, self.high, Vector2::new(1.0, 0.0)),
            (p.y, self.low, Vector2::new(0.0, -1.0)),
            (p.y, self.high, Vector2::new(0.0, 1.0)),
        ];
        let mut best: Option<(f64, f64)> = None;
        for (coordinate, wall, outward) in walls {
            let out = u.dot(&outward);
            let beyond = (coordinate - wall) * (outward.x + outward.y);
            if beyond.abs() > BOUNDARY_TOLERANCE || out <= 0.0 || out >= 1.0 {
                continue;
            }
            let tangent = u - out * outward;
            let length = tangent.norm();
            if length == 0.0 {
                continue;
            }
            let tangent = tangent / length;
            let alpha = out.asin();
            let half = (0.5 * alpha).sin();
            let turning_in = Vector2::new(-u.y, u.x).dot(&outward) < 0.0;
            let (sweep, moved) = if turning_in {
                let radicand = half * half + beyond / (2.0 * r);
                if !(0.0..=1.0).contains(&radicand) {
                    continue;
                }
                let sweep = alpha + 2.0 * radicand.sqrt().asin();
                (sweep, r * (out - (alpha - sweep).sin()))
            } else {
                let radicand = half * half - beyond / (2.0 * r);
                if !(0.0..=1.0).contains(&radicand) {
                    continue;
                }
                let sweep = TAU - alpha - 2.0 * radicand.sqrt().asin();
                (sweep, r * ((alpha + sweep).sin() - out))
            };
            let along = (p + moved * tangent).coords.dot(&tangent.abs());
            if along < self.low - BOUNDARY_TOLERANCE || along > self.high + BOUNDARY_TOLERANCE {
                continue;
            }
            if best.is_none_or(|(least, _)| sweep < least) {
                best = Some((sweep, 0.5 * sweep.min(TAU - sweep) + 1e-12));
            }
        }
        best
    }

    /// Distance along the heading to the boundary of the zone, from a point inside it.
    fn exit_distance(&self, pose: &Pose) -> f64 {
        let u = pose.direction();
        let mut best = f64::INFINITY;
        for (p, d) in [(pose.position.x, u.x), (pose.position.y, u.y)] {
            let p = p.clamp(self.low, self.high);
            if d > 1e-15 {
                best = best.min((self.high - p) / d);
            } else if d < -1e-15 {
                best = best.min((self.low - p) / d);
            }
        }
        best.max(0.0)
    }

    /// Smallest counter-clockwise sweep (> 0) after which the point on the circle enters the zone.
    fn reentry_angle(&self, center: &Point2<f64>, start_angle: f64) -> Option<f64> {
        let r = self.turn_radius;
        let mut best: Option<f64> = None;
        // Lines x = const (axis 0) and y = const (axis 1), with the inward direction's sign.
        for (axis, value, inward) in [
            (0, self.low, 1.0),
            (0, self.high, -1.0),
            (1, self.low, 1.0),
            (1, self.high, -1.0),
        ] {
            let c = if axis == 0 { center.x } else { center.y };
            let ratio = (value - c) / r;
            if ratio.abs() > 1.0 {
                continue;
            }
            let base = if axis == 0 {
                ratio.acos()
            } else {
                ratio.asin()
            };
            let candidates = if axis == 0 {
                [base, -base]
            } else {
                [base, PI - base]
            };
            for theta in candidates {
                let (sin, cos) = theta.sin_cos();
                // Velocity of a counter-clockwise point: (−sin θ, cos θ).
                let velocity = if axis == 0 { -sin } else { cos };
                if velocity * inward <= 0.0 {
                    continue;
                }
                let other = if axis == 0 {
                    center.y + r * sin
                } else {
                    center.x + r * cos
                };
                if other < self.low - BOUNDARY_TOLERANCE || other > self.high + BOUNDARY_TOLERANCE {
                    continue;
                }
                let mut sweep = normalize_angle(theta - start_angle);
                if sweep < 1e-12 {
                    sweep += TAU;
                }
                best = Some(best.map_or(sweep, |b: f64| b.min(sweep)));
            }
        }
        best
    }

    /// Pose after flying search flight for `duration` seconds from `pose` at time `t`, and the
    /// piece containing that instant.
    pub fn advance(
        &self,
        pose: &Pose,
        t: f64,
        duration: f64,
    ) -> Result<(Pose, Piece), FlightError> {
        let end = t + duration;
        let mut piece = self.piece_from(pose, t);
        for _ in 0..MAX_ADVANCE_PIECES {
            if piece.end_time() >= end {
                return Ok((piece.pose_at(end), piece));
            }
            piece = self.piece_from(&piece.end_pose(), piece.end_time());
        }
        if piece.end_time() >= end {
            return Ok((piece.pose_at(end), piece));
        }
        Err(FlightError::PieceLimit { from: t, to: end })
    }
}

#[cfg(test)]
mod tests;
