use super::*;
use std::f64::consts::FRAC_PI_2;

fn rule() -> SearchRule {
    SearchRule {
        low: 100.0,
        high: 900.0,
        turn_radius: 50.0,
        speed: 10.0,
    }
}

#[test]
fn a_turn_whose_reentry_is_lost_to_rounding_still_re_enters() {
    let r = rule();
    // A line that grazes the top wall ends on it heading out by about 1.2e-8 rad; computed
    // from its centre, the turn that brings it back has its crossing rounded into a
    // tangency and would circle inside the zone for ever.
    let start = Pose::new(700.0, 899.9999988, PI - 1.2e-8);
    let first = r.piece_from(&start, 0.0);
    let end = first.end_pose();
    assert_eq!(end.position.y, 900.0);
    let outward = end.direction().y;
    assert!(outward > 0.0 && outward < 1e-7, "{outward}");
    let turn = r.piece_from(&end, first.end_time());
    assert!(matches!(turn.motion, Motion::Arc { .. }), "{turn:?}");
    let expected = 2.0 * outward.asin() * 50.0 / 10.0;
    assert!((turn.duration() - expected).abs() < 1e-12, "{turn:?}");
    // It re-enters heading in and flies on almost along the wall to the far corner.
    let line = r.piece_from(&turn.end_pose(), turn.end_time());
    assert!(matches!(line.motion, Motion::Line { .. }), "{line:?}");
    let corner = line.end_pose();
    assert!((corner.position.x - 100.0).abs() < 1e-6, "{corner:?}");
    // It flew from x = 600 heading in by the angle it came out at.
    let descent = 900.0 - corner.position.y;
    assert!((descent - 500.0 * outward).abs() < 1e-9, "{corner:?}");
    // A turn whose re-entry is found keeps it: heading out by 1e-3 rad.
    let out = Pose::new(600.0, 900.0, PI - 1e-3);
    let arc = r.piece_from(&out, 0.0);
    assert!(matches!(arc.motion, Motion::Arc { .. }));
    assert!(
        (arc.duration() - 2e-3 * 50.0 / 10.0).abs() < 1e-6,
        "{}",
        arc.duration()
    );
}

#[test]
fn a_turn_that_runs_further_out_along_a_wall_loops_back_in() {
    let r = rule();
    // On the left wall heading out by 1e-9 rad with the turn pointing further out: the
    // centre rounds onto the line r outside the wall, and computed from it the loop never
    // comes back.
    let pose = Pose::new(100.0, 500.0, FRAC_PI_2 + 1e-9);
    let piece = r.piece_from(&pose, 0.0);
    let loop_time = (TAU - 2e-9) * 50.0 / 10.0;
    assert!((piece.duration() - loop_time).abs() < 1e-9, "{piece:?}");
    let back = piece.end_pose();
    assert!((back.position.x - 100.0).abs() < 1e-7, "{back:?}");
    assert!(back.direction().x > 0.0, "{back:?}");
}

#[test]
fn search_flight_along_a_wall_never_stalls_whatever_the_rounding() {
    // Every wall, both turn senses, angles from a rounding unit to 1e-3 rad, on the wall and
    // a little inside or outside it, in a small and a very large zone: the flight goes on in
    // few pieces and stays within a loop of the zone until short of the corner ahead, and
    // never stalls past it. From on the wall it re-enters; a turn that never does circles
    // outside the zone.
    for (low, high, radius) in [
        (100.0, 900.0, 50.0),
        (100.0, 999_900.0, 50.0),
        (0.0, 1e7, 3.0),
    ] {
        let r = SearchRule {
            low,
            high,
            turn_radius: radius,
            speed: 10.0,
        };
        let middle = 0.5 * (low + high);
        for wall in 0..4 {
            // A point on the wall and the heading along it counter-clockwise round the zone;
            // reversed, a turn that points out runs further out.
            let (x, y, along) = match wall {
                0 => (low, middle, -FRAC_PI_2),
                1 => (high, middle, FRAC_PI_2),
                2 => (middle, low, 0.0),
                _ => (middle, high, PI),
            };
            let senses = [(0.0, 1.0), (0.0, -1.0), (PI, 1.0), (PI, -1.0)];
            for exponent in [-16.0, -15.0, -12.0, -9.0, -7.5, -6.0, -5.0, -3.0] {
                for (reverse, sense) in senses {
                    for offset in [0.0, 1e-13, -1e-13, 5e-8, -5e-8] {
                        let (dx, dy) = match wall {
                            0 | 1 => (offset, 0.0),
                            _ => (0.0, offset),
                        };
                        let heading = along + reverse + sense * 10f64.powf(exponent);
                        let pose = Pose::new(x + dx, y + dy, heading);
                        let (later, piece) = r
                            .advance(&pose, 0.0, 0.45 * (high - low) / 10.0)
                            .unwrap_or_else(|e| panic!("{pose:?}: {e}"));
                        // An arc that lasts for ever must circle outside the zone: from just
                        // beyond a wall, a turn further out may never come back.
                        if let Motion::Arc { center, radius, .. } = piece.motion {
                            if !piece.end_time().is_finite() {
                                let gap = |c: f64| (low - c).max(c - high).max(0.0);
                                let away = gap(center.x).hypot(gap(center.y));
                                assert!(away >= radius - 1e-6, "{pose:?}: {piece:?}");
                            }
                        }
                        assert!(
                            piece.end_time().is_finite() || offset != 0.0,
                            "{pose:?}: {piece:?}"
                        );
                        let slack = 2.0 * radius + 1e-6;
                        for c in [later.position.x, later.position.y] {
                            assert!(c >= low - slack && c <= high + slack, "{pose:?}: {later:?}");
                        }
                        // Past the corner ahead it goes on too, though a turn there may touch
                        // the zone at one point and circle for ever.
                        if let Err(e) = r.advance(&pose, 0.0, 0.55 * (high - low) / 10.0) {
                            panic!("{pose:?} past the corner: {e}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn straight_until_the_boundary_then_turn_back_in() {
    let r = rule();
    let p = r.piece_from(&Pose::new(500.0, 500.0, 0.0), 0.0);
    assert!((p.duration() - 40.0).abs() < 1e-9);
    let arc = r.piece_from(&p.end_pose(), p.end_time());
    assert!(matches!(arc.motion, Motion::Arc { .. }));
    // Heading +x at x = 900 turning left: a half circle brings it back to x = 900 heading −x.
    assert!(
        (arc.duration() - PI * 50.0 / 10.0).abs() < 1e-6,
        "{}",
        arc.duration()
    );
    let back = arc.end_pose();
    assert!((back.position.x - 900.0).abs() < 1e-6);
    let line = r.piece_from(&back, arc.end_time());
    assert!(matches!(line.motion, Motion::Line { .. }));
}

#[test]
fn line_detection_is_exact() {
    let p = Piece::new(
        Motion::Line {
            start: Point2::new(0.0, 0.0),
            heading: 0.0,
        },
        5.0,
        105.0,
        10.0,
    );
    let t = p.first_within(&Point2::new(500.0, 30.0), 50.0).unwrap();
    // Enters range at x = 500 − 40.
    assert!((t - (5.0 + 46.0)).abs() < 1e-9);
    assert!(p.first_within(&Point2::new(500.0, 60.0), 50.0).is_none());
}

#[test]
fn arc_detection_is_exact() {
    for sign in [1.0, -1.0] {
        let p = Piece::new(
            Motion::Arc {
                center: Point2::new(0.0, 0.0),
                radius: 50.0,
                start_angle: 0.0,
                sign,
            },
            0.0,
            f64::INFINITY,
            10.0,
        );
        let target = Point2::new(0.0, 100.0 * sign);
        let t = p.first_within(&target, 60.0).unwrap();
        let d = (p.pose_at(t).position - target).norm();
        assert!((d - 60.0).abs() < 1e-6, "{d}");
        // Slightly earlier it was out of range.
        assert!((p.pose_at(t - 1e-3).position - target).norm() > 60.0);
    }
}

#[test]
fn a_flight_along_a_wall_into_a_corner_turns_there() {
    // Heading π is out of the top wall by sin π ≈ 1.2e-16 in floating point: at the corner the
    // re-entry from the pose would be a sweep of 2.4e-16 that ends where it starts; the half
    // turn the crossing test finds stands.
    let r = rule();
    for pose in [
        Pose::new(500.0, 900.0, PI),
        Pose::new(100.0, 500.0, 1.5 * PI),
        Pose::new(900.0, 500.0, FRAC_PI_2),
    ] {
        let (_, piece) = r.advance(&pose, 0.0, 100.0).unwrap();
        assert!(piece.end_time().is_finite(), "{pose:?}: {piece:?}");
        let corner = r.piece_from(&pose, 0.0);
        let turn = r.piece_from(&corner.end_pose(), corner.end_time());
        let half_turn = PI * 50.0 / 10.0;
        assert!(
            (turn.duration() - half_turn).abs() < 1e-9,
            "{pose:?}: {turn:?}"
        );
    }
}

#[test]
fn a_turn_from_just_beyond_a_wall_re_enters_where_the_geometry_says() {
    // 5e-8 m below the bottom wall heading out by 1e-6 rad at r = 0.1 m: the dip the turn makes
    // is far deeper than that of a UAV on the wall, so it sweeps about 1e-3 rad, not 2e-6.
    let r = SearchRule {
        turn_radius: 0.1,
        ..rule()
    };
    let (alpha, beyond): (f64, f64) = (1e-6, 5e-8);
    let pose = Pose::new(500.0, 100.0 - beyond, TAU - alpha);
    let piece = r.piece_from(&pose, 0.0);
    let half = (0.5 * alpha).sin();
    let sweep = alpha + 2.0 * (half * half + beyond / 0.2).sqrt().asin();
    assert!((sweep - 1.0e-3).abs() < 1e-5, "{sweep}");
    let expected = sweep * 0.1 / 10.0;
    assert!(
        (piece.duration() - expected).abs() < 1e-3 * expected,
        "{piece:?}"
    );
    let end = piece.end_pose();
    assert!((end.position.y - 100.0).abs() < 1e-9, "{end:?}");
    assert!(end.direction().y > 0.0, "{end:?}");
}
