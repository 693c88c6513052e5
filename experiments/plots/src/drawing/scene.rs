//! A mission as polylines in metres at one instant, from the report's recorded pieces.

use uav_coalitions::engine::FlightKind;
use uav_coalitions::flight::{Motion, Piece};
use uav_coalitions::geometry::Pose;
use uav_coalitions::{MissionReport, Scenario};

/// Why a mission cannot be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DrawError {
    #[error("the solver '{0}' reported no recorded flight: it must run the engine with SolveContext::engine_options()")]
    NotRecorded(String),
    #[error("--until must be a finite time ≥ 0 s, got {0}")]
    BadTime(f64),
}

/// Degrees of arc between two samples of a drawn arc.
const ARC_STEP_DEG: f64 = 4.0;

/// The points of `piece` flown between `from` and `to` (absolute times, clamped to the piece).
pub fn piece_points(piece: &Piece, from: f64, to: f64) -> Vec<(f64, f64)> {
    let start = from.max(piece.start_time);
    let end = to.min(piece.end_time);
    // Nothing flown in the window (or a NaN bound).
    if end.partial_cmp(&start).is_none_or(|o| o.is_lt()) {
        return Vec::new();
    }
    let samples = match piece.motion {
        Motion::Line { .. } => 1,
        Motion::Arc { radius, .. } => {
            let angle = (end - start) * piece.speed / radius;
            (angle.to_degrees() / ARC_STEP_DEG).ceil().max(1.0) as usize
        }
    };
    (0..=samples)
        .map(|k| {
            let t = if k == samples {
                end
            } else {
                start + (end - start) * k as f64 / samples as f64
            };
            let p = piece.pose_at(t).position;
            (p.x, p.y)
        })
        .collect()
}

/// One member's flight in one coalition, as flown until the drawing's time.
#[derive(Debug, Clone, PartialEq)]
pub struct CoalitionFlight {
    /// Index into the report's coalitions.
    pub coalition: usize,
    pub uav: usize,
    pub points: Vec<(f64, f64)>,
    /// Whether the flight had reached the location by the drawing's time.
    pub arrived: bool,
}

/// A mission as polylines in metres, at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub time: f64,
    /// When the last recorded piece ends.
    pub end_time: f64,
    /// Each UAV's search flight, one polyline a piece.
    pub search: Vec<Vec<(f64, f64)>>,
    pub coalitions: Vec<CoalitionFlight>,
    /// Each UAV's pose at `time`.
    pub poses: Vec<Pose>,
    /// The coalitions formed by `time` (indices into the report's coalitions).
    pub formed: Vec<usize>,
    /// (x low, x high, y low, y high) of everything drawn, padded.
    pub extent: (f64, f64, f64, f64),
}

impl Scene {
    /// The scene of `report`'s recorded pieces up to `until` (`None`: the whole mission).
    pub fn of(
        scenario: &Scenario,
        report: &MissionReport,
        until: Option<f64>,
    ) -> Result<Scene, DrawError> {
        if let Some(t) = until {
            if !(t.is_finite() && t >= 0.0) {
                return Err(DrawError::BadTime(t));
            }
        }
        if report.trajectories.iter().all(Vec::is_empty) {
            return Err(DrawError::NotRecorded(report.solver.clone()));
        }
        let end_time = report
            .trajectories
            .iter()
            .flat_map(|t| t.last().map(|(p, _)| p.end_time))
            .fold(0.0, f64::max);
        let time = until.unwrap_or(end_time).min(end_time);
        let mut search = Vec::new();
        let mut coalitions = Vec::new();
        let mut poses = Vec::new();
        for (uav, pieces) in report.trajectories.iter().enumerate() {
            let mut pose = scenario.uavs[uav].pose;
            for (piece, kind) in pieces.iter().filter(|(p, _)| p.start_time <= time) {
                let points = piece_points(piece, piece.start_time, time);
                pose = piece.pose_at(time.min(piece.end_time));
                match kind {
                    FlightKind::Search => search.push(points),
                    FlightKind::Coalition => {
                        // The coalition this member flew in: the last one it joined before the
                        // piece began (a member released at one location may join the next
                        // coalition at that very instant).
                        let coalition = (0..report.coalitions.len())
                            .filter(|&c| {
                                let c = &report.coalitions[c];
                                c.members.contains(&uav) && c.formed_at <= piece.start_time + 1e-9
                            })
                            .max_by(|&a, &b| {
                                report.coalitions[a]
                                    .formed_at
                                    .total_cmp(&report.coalitions[b].formed_at)
                            });
                        if let Some(coalition) = coalition {
                            let arrival = report.coalitions[coalition].arrival;
                            match coalitions.iter_mut().find(|f: &&mut CoalitionFlight| {
                                f.coalition == coalition && f.uav == uav
                            }) {
                                Some(flight) => {
                                    flight.points.extend(points.into_iter().skip(1));
                                    flight.arrived = time >= arrival;
                                }
                                None => coalitions.push(CoalitionFlight {
                                    coalition,
                                    uav,
                                    points,
                                    arrived: time >= arrival,
                                }),
                            }
                        }
                    }
                }
            }
            poses.push(pose);
        }
        let formed = (0..report.coalitions.len())
            .filter(|&c| report.coalitions[c].formed_at <= time)
            .collect();
        let extent = extent(scenario, report);
        Ok(Scene {
            time,
            end_time,
            search,
            coalitions,
            poses,
            formed,
            extent,
        })
    }
}

/// The extent of the whole mission (the same at every instant, so an animation keeps its
/// frame): the search area and every recorded piece, padded by 4 %.
fn extent(scenario: &Scenario, report: &MissionReport) -> (f64, f64, f64, f64) {
    let mut b = (0.0f64, scenario.side, 0.0f64, scenario.side);
    for pieces in &report.trajectories {
        for (piece, _) in pieces {
            for (x, y) in piece_points(piece, piece.start_time, piece.end_time) {
                b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
            }
        }
    }
    let pad = 0.04 * (b.1 - b.0).max(b.3 - b.2);
    (b.0 - pad, b.1 + pad, b.2 - pad, b.3 + pad)
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver};
    use uav_coalitions_solvers::Ptcfa;

    fn mission(uavs: usize, locations: usize) -> (Scenario, MissionReport) {
        let scenario = generate(&GeneratorSettings::new(uavs, locations).unwrap(), 7).unwrap();
        let context = SolveContext::new(Objective::MissionTime).with_trajectories(true);
        let report = Ptcfa.solve(&scenario, &context).unwrap();
        (scenario, report)
    }

    #[test]
    fn coalition_paths_end_where_the_engine_recorded_the_arrivals() {
        let (scenario, report) = mission(6, 5);
        let scene = Scene::of(&scenario, &report, None).unwrap();
        assert_eq!(scene.end_time, report.mission_time);
        for (c, record) in report.coalitions.iter().enumerate() {
            let location = scenario.locations[record.location].position;
            for &uav in &record.members {
                let flight = scene
                    .coalitions
                    .iter()
                    .find(|f| f.coalition == c && f.uav == uav)
                    .expect("every member's flight is drawn");
                // The recorded piece that ends at the arrival.
                let (piece, _) = report.trajectories[uav]
                    .iter()
                    .find(|(p, kind)| {
                        *kind == FlightKind::Coalition && (p.end_time - record.arrival).abs() < 1e-9
                    })
                    .expect("a recorded arrival");
                let recorded = piece.end_pose().position;
                let drawn = *flight.points.last().unwrap();
                assert_eq!(drawn, (recorded.x, recorded.y), "coalition {c}, UAV {uav}");
                assert!((recorded - location).norm() < 1e-6);
                assert!(flight.arrived);
            }
        }
    }

    #[test]
    fn until_cuts_the_mission() {
        let (scenario, report) = mission(6, 5);
        for share in [0.0, 0.25, 0.6] {
            let t = report.mission_time * share;
            let scene = Scene::of(&scenario, &report, Some(t)).unwrap();
            let formed: Vec<usize> = (0..report.coalitions.len())
                .filter(|&c| report.coalitions[c].formed_at <= t)
                .collect();
            assert_eq!(scene.formed, formed);
            assert!(scene
                .coalitions
                .iter()
                .all(|f| formed.contains(&f.coalition)));
            // A flight still under way ends where its UAV is at that instant.
            for f in scene.coalitions.iter().filter(|f| !f.arrived) {
                let now = scene.poses[f.uav].position;
                assert_eq!(*f.points.last().unwrap(), (now.x, now.y));
            }
        }
        assert_eq!(
            Scene::of(&scenario, &report, Some(-1.0)),
            Err(DrawError::BadTime(-1.0))
        );
        let unrecorded = Ptcfa
            .solve(&scenario, &SolveContext::new(Objective::MissionTime))
            .unwrap();
        assert!(matches!(
            Scene::of(&scenario, &unrecorded, None),
            Err(DrawError::NotRecorded(_))
        ));
    }
}
