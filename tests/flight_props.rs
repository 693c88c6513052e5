//! Property tests of the flight pieces: exact detection instants against dense sampling of the
//! flown piece, on lines and arcs, including the degenerate cases (a point on the path, on the
//! arc's centre, exactly at sensor range at the start).

use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use std::f64::consts::TAU;
use uav_coalitions::flight::{Motion, Piece};

const SAMPLES: usize = 4000;

fn piece_strategy() -> impl Strategy<Value = Piece> {
    let line =
        (-500.0..500.0f64, -500.0..500.0f64, 0.0..TAU).prop_map(|(x, y, heading)| Motion::Line {
            start: Point2::new(x, y),
            heading,
        });
    let arc = (
        -500.0..500.0f64,
        -500.0..500.0f64,
        1.0..300.0f64,
        0.0..TAU,
        any::<bool>(),
    )
        .prop_map(|(x, y, radius, start_angle, ccw)| Motion::Arc {
            center: Point2::new(x, y),
            radius,
            start_angle,
            sign: if ccw { 1.0 } else { -1.0 },
        });
    (
        prop_oneof![line, arc],
        0.0..100.0f64,
        0.1..200.0f64,
        1.0..40.0f64,
    )
        .prop_map(|(motion, start_time, duration, speed)| {
            Piece::new(motion, start_time, start_time + duration, speed)
        })
}

/// A point to detect: anywhere, on the flown path itself, or the arc's centre.
fn point_strategy(piece: Piece) -> impl Strategy<Value = Point2<f64>> {
    let centre = match piece.motion {
        Motion::Arc { center, .. } => center,
        Motion::Line { start, .. } => start,
    };
    prop_oneof![
        (-800.0..800.0f64, -800.0..800.0f64).prop_map(|(x, y)| Point2::new(x, y)),
        (0.0..1.0f64).prop_map(move |f| {
            let t = piece.start_time + f * (piece.end_time - piece.start_time);
            piece.pose_at(t).position
        }),
        Just(centre),
    ]
}

fn distance_at(piece: &Piece, point: &Point2<f64>, t: f64) -> f64 {
    (piece.pose_at(t).position - point).norm()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, failure_persistence: None, ..ProptestConfig::default() })]

    /// The detection instant is when the flown point first comes within range: at it the
    /// distance is (within rounding) at most the range, and no sample before it is inside.
    #[test]
    fn detection_instants_match_dense_sampling(
        (piece, point) in piece_strategy().prop_flat_map(|p| (Just(p), point_strategy(p))),
        range in prop_oneof![1.0..400.0f64, Just(0.0), Just(1e-9)],
        exactly_at_start in any::<bool>(),
    ) {
        // Optionally put the start exactly at sensor range.
        let range = if exactly_at_start {
            distance_at(&piece, &point, piece.start_time)
        } else {
            range
        };
        // At grazing contact (range 0, or the path tangent to the range circle) the instant is
        // a square root of a difference that cancels: it is accurate to √ε of the piece's scale,
        // not to ε. The tolerance says so rather than hiding it.
        let arc_scale = match piece.motion {
            Motion::Arc { center, radius, .. } => radius + (center - point).norm(),
            Motion::Line { .. } => 0.0,
        };
        let scale = (piece.pose_at(piece.start_time).position - point).norm()
            + piece.length()
            + range
            + arc_scale;
        let tolerance = 1e-9 * (1.0 + range) + 1e-7 * scale;
        let step = (piece.end_time - piece.start_time) / SAMPLES as f64;
        let first_sample = (0..=SAMPLES)
            .map(|i| piece.start_time + step * i as f64)
            .find(|&t| distance_at(&piece, &point, t) <= range - tolerance);
        match piece.first_within(&point, range) {
            Some(t) => {
                prop_assert!(t >= piece.start_time && t <= piece.end_time);
                prop_assert!(distance_at(&piece, &point, t) <= range + tolerance,
                    "at {t} the distance is {}, range {range}", distance_at(&piece, &point, t));
                if let Some(s) = first_sample {
                    prop_assert!(t <= s + 1e-9, "detected at {t}, but inside already at {s}");
                }
                // No sample clearly before the instant is inside.
                let before = (0..=SAMPLES)
                    .map(|i| piece.start_time + step * i as f64)
                    .take_while(|&s| s < t - step)
                    .find(|&s| distance_at(&piece, &point, s) <= range - tolerance);
                prop_assert!(before.is_none(), "inside at {before:?}, detected only at {t}");
            }
            None => prop_assert!(first_sample.is_none(),
                "never detected, but inside at {first_sample:?}"),
        }
    }
}

/// The arc's centre as the point: every flown point is exactly one radius away.
#[test]
fn the_arc_centre_is_detected_exactly_when_the_range_reaches_the_radius() {
    let piece = Piece::new(
        Motion::Arc {
            center: Point2::new(10.0, 20.0),
            radius: 50.0,
            start_angle: 1.0,
            sign: -1.0,
        },
        3.0,
        30.0,
        10.0,
    );
    assert_eq!(
        piece.first_within(&Point2::new(10.0, 20.0), 50.0),
        Some(3.0)
    );
    assert_eq!(piece.first_within(&Point2::new(10.0, 20.0), 49.999), None);
    let line = Piece::new(
        Motion::Line {
            start: Point2::new(0.0, 0.0),
            heading: 0.0,
        },
        0.0,
        10.0,
        10.0,
    );
    // A point behind the start, out of range, is never reached.
    assert_eq!(
        line.first_within(&(Point2::new(0.0, 0.0) - Vector2::new(5.0, 0.0)), 1.0),
        None
    );
}
