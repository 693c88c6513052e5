//! A point of the sequencing MILP built greedily, without a solver: its T bounds the MILP's
//! optimum from above, so where it lies below the bound's other parts the MILP cannot raise
//! the bound and need not be solved.
//!
//! Two constructions serve the locations one at a time, and the point with the least T is
//! kept: PTCFA's coalitions in the order they formed, each with members among PTCFA's; and
//! list scheduling, which serves next the location that could be served earliest, with members
//! among all UAVs, once plainly and [`RESTARTS`] times with seeded noise on both choices.
//! A location takes members one at a time, among the UAVs that may serve it and still hold
//! something it lacks: the one that delays its arrival least, and of those the one that hands
//! over most; each hands over what it can of each type, within what it has left. The
//! location's arrival is the latest of its earliest reach, its members' reaches, and, for
//! every location a member served before, that arrival plus the straight leg between them.
//! Each such sum is rounded up to the next float, so every row of the MILP as its module docs
//! write it holds exactly, not only up to rounding (the rows microlp is handed fold their big-M
//! constants in floating point, which moves them by about 10⁻¹³ s: far inside its tolerances
//! and `DOMINATED_MARGIN`), with the order bits set by the order the locations were served in:
//!
//! - a_j ≥ reach_kj·y_kj and a_j ≥ earliest_j, by construction;
//! - for a UAV serving i before j, a_j − a_i ≥ leg_ij, and the other big-M row reads
//!   a_i − a_j ≥ earliest_i − upper (up to the rounding of its M), which holds with room to
//!   spare as every arrival is at most T, far below `upper` where the point is used;
//! - T ≥ min(reach_ki, reach_kj) + leg_ij for such a pair, as a_j ≥ a_i + leg_ij ≥ reach_ki +
//!   leg_ij;
//! - flows within min(requirement, capacity), requirements met, capacities kept, a member at
//!   every location.
//!
//! Both may fail where the MILP has points (capacities spent early) or give a point above the
//! other parts where a lower one exists: the caller then solves the MILP.

use super::{earliest, leg_time};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use uav_coalitions::Scenario;

/// List schedules tried with noise on the order and the members, beside the plain one.
const RESTARTS: u64 = 256;
/// The noise's relative size on each candidate's arrival.
const NOISE: f64 = 0.3;

/// A point of the MILP: each location's arrival, its members with what each hands over by
/// type (the y's and flows), and the order the locations were served in (the order bits).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Point {
    /// T: the latest arrival.
    pub time: f64,
    pub arrival: Vec<f64>,
    /// By location: each member and what it hands over, by type.
    pub members: Vec<Vec<(usize, Vec<u32>)>>,
    /// The locations in the order they were served: a UAV serving two serves the earlier in
    /// it first (the order bits).
    pub order: Vec<usize>,
}

/// The least of the points built from PTCFA's coalitions (`ptcfa`: each location with its
/// members, in the order they formed) and by list scheduling (each step serves the location
/// that could be served earliest, with members picked greedily), the latter plain and with
/// seeded noise on its choices; `None` where none is built. `useful[k][j]`: whether UAV k may
/// be a member at location j (the MILP's y variables); `upper` bounds every arrival.
pub(crate) fn least_point(
    scenario: &Scenario,
    reach: &[Vec<f64>],
    useful: &[Vec<bool>],
    upper: f64,
    ptcfa: &[(usize, Vec<usize>)],
) -> Option<Point> {
    let mut from_ptcfa = Build::new(scenario, reach, useful);
    let ptcfa_point = ptcfa
        .iter()
        .try_for_each(|(j, members)| {
            let step = from_ptcfa.serve(*j, members, &mut || 1.0)?;
            from_ptcfa.commit(step);
            Some(())
        })
        .and_then(|()| from_ptcfa.finish(upper));
    let everyone: Vec<usize> = (0..scenario.uavs.len()).collect();
    let listed = |noise: &mut dyn FnMut() -> f64| {
        let mut build = Build::new(scenario, reach, useful);
        (0..scenario.locations.len())
            .try_for_each(|_| {
                let step = (0..scenario.locations.len())
                    .filter_map(|j| {
                        let step = build.serve(j, &everyone, noise)?;
                        Some((step.at * noise(), step))
                    })
                    .min_by(|x, y| x.0.total_cmp(&y.0).then(x.1.location.cmp(&y.1.location)))?
                    .1;
                build.commit(step);
                Some(())
            })
            .and_then(|()| build.finish(upper))
    };
    let mut best = ptcfa_point;
    let mut keep = |point: Option<Point>| {
        if let Some(point) = point {
            if best.as_ref().is_none_or(|b| point.time < b.time) {
                best = Some(point);
            }
        }
    };
    keep(listed(&mut || 1.0));
    for restart in 0..RESTARTS {
        let mut rng = ChaCha8Rng::seed_from_u64(restart);
        keep(listed(&mut || 1.0 + NOISE * rng.random::<f64>()));
    }
    best
}

/// A point under construction: each location's arrival (NaN until served) and members, what
/// each UAV has left, and the locations it serves.
struct Build<'s> {
    scenario: &'s Scenario,
    reach: &'s [Vec<f64>],
    useful: &'s [Vec<bool>],
    earliest: Vec<f64>,
    arrival: Vec<f64>,
    members: Vec<Vec<(usize, Vec<u32>)>>,
    order: Vec<usize>,
    left: Vec<Vec<u32>>,
    served: Vec<Vec<usize>>,
}

/// One location served: when, and by whom, with what each member hands over.
struct Step {
    location: usize,
    at: f64,
    members: Vec<(usize, Vec<u32>)>,
}

impl<'s> Build<'s> {
    fn new(scenario: &'s Scenario, reach: &'s [Vec<f64>], useful: &'s [Vec<bool>]) -> Self {
        let (uavs, locations) = (scenario.uavs.len(), scenario.locations.len());
        Build {
            scenario,
            reach,
            useful,
            earliest: earliest(scenario, reach, useful),
            arrival: vec![f64::NAN; locations],
            members: vec![Vec::new(); locations],
            order: Vec::with_capacity(locations),
            left: scenario.uavs.iter().map(|u| u.capacity.clone()).collect(),
            served: vec![Vec::new(); uavs],
        }
    }

    /// Location `j` served next by members among `candidates` (module docs), each chosen by
    /// its arrival times `noise()`; `None` where `j` is served already or they cannot give it
    /// what it needs.
    fn serve(
        &self,
        j: usize,
        candidates: &[usize],
        noise: &mut dyn FnMut() -> f64,
    ) -> Option<Step> {
        if !self.arrival[j].is_nan() {
            return None;
        }
        let mut need = self.scenario.locations[j].requirement.clone();
        let needs_any = need.iter().any(|&r| r > 0);
        let mut at = self.earliest[j];
        let mut members: Vec<(usize, Vec<u32>)> = Vec::new();
        // The earliest UAV k could arrive at j: its reach, and every location it serves before
        // j plus the leg, rounded up.
        let ready = |k: usize| {
            self.served[k]
                .iter()
                .map(|&i| (self.arrival[i] + leg_time(self.scenario, i, j)).next_up())
                .fold(self.reach[k][j], f64::max)
        };
        while members.is_empty() || need.iter().any(|&r| r > 0) {
            let left = |k: usize| &self.left[k];
            let gives =
                |k: usize| !needs_any || need.iter().zip(left(k)).any(|(&r, &c)| r > 0 && c > 0);
            // The UAV that delays the arrival least, and of those the one that gives most.
            let given =
                |k: usize| -> u32 { need.iter().zip(left(k)).map(|(&r, &c)| r.min(c)).sum() };
            let (_, k) = candidates
                .iter()
                .copied()
                .filter(|&k| self.useful[k][j] && !members.iter().any(|&(m, _)| m == k) && gives(k))
                .map(|k| (ready(k).max(at) * noise(), k))
                .min_by(|x, y| {
                    x.0.total_cmp(&y.0)
                        .then(given(y.1).cmp(&given(x.1)))
                        .then(x.1.cmp(&y.1))
                })?;
            at = at.max(ready(k));
            let handed: Vec<u32> = need.iter().zip(left(k)).map(|(&r, &c)| r.min(c)).collect();
            for (r, h) in need.iter_mut().zip(&handed) {
                *r -= h;
            }
            members.push((k, handed));
        }
        Some(Step {
            location: j,
            at,
            members,
        })
    }

    fn commit(&mut self, step: Step) {
        let j = step.location;
        self.arrival[j] = step.at;
        for (k, handed) in &step.members {
            self.served[*k].push(j);
            for (c, h) in self.left[*k].iter_mut().zip(handed) {
                *c -= h;
            }
        }
        self.members[j] = step.members;
        self.order.push(j);
    }

    /// The finished point, or `None` where a location is unserved or an arrival is above
    /// `upper` (the MILP's bound on every arrival).
    fn finish(self, upper: f64) -> Option<Point> {
        if self.arrival.iter().any(|&a| a.is_nan() || a > upper) {
            return None;
        }
        let time = self.arrival.iter().copied().fold(0.0, f64::max);
        Some(Point {
            time,
            arrival: self.arrival,
            members: self.members,
            order: self.order,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{binaries, sequencing_bound, useful, MAX_BINARIES};
    use super::*;
    use crate::bound::{mission_upper_bound, reach_times, BoundMethod};
    use uav_coalitions::{generate, GeneratorSettings};

    /// Whether `a + b ≤ c` holds exactly (not only after rounding the sum).
    fn sum_at_most(a: f64, b: f64, c: f64) -> bool {
        // Knuth's two-sum: s + e is a + b exactly.
        let s = a + b;
        let bb = s - a;
        let e = (a - (s - bb)) + (b - bb);
        s < c || (s == c && e <= 0.0)
    }

    /// Every row of the MILP (`model`), checked on `point`: exactly where the construction
    /// promises it, with room for the big M's rounding in the one row that switches off.
    fn satisfies(
        scenario: &Scenario,
        reach: &[Vec<f64>],
        useful: &[Vec<bool>],
        upper: f64,
        point: &Point,
    ) -> Result<(), String> {
        let uavs = scenario.uavs.len();
        let earliest = earliest(scenario, reach, useful);
        let a = &point.arrival;
        if point.time != a.iter().copied().fold(0.0, f64::max) || point.time > upper {
            return Err(format!("T {} against the arrivals {a:?}", point.time));
        }
        let mut used = vec![vec![0u32; scenario.resource_types()]; uavs];
        let mut serves: Vec<Vec<usize>> = vec![Vec::new(); uavs];
        let mut order = point.order.clone();
        order.sort_unstable();
        if order != (0..scenario.locations.len()).collect::<Vec<_>>() {
            return Err(format!(
                "the order {:?} is not every location once",
                point.order
            ));
        }
        for &j in &point.order {
            let location = &scenario.locations[j];
            if !(a[j] >= earliest[j] && a[j] <= upper) || point.members[j].is_empty() {
                return Err(format!("location {j}: arrival {} or no member", a[j]));
            }
            let mut supplied = vec![0u32; location.requirement.len()];
            for (k, handed) in &point.members[j] {
                let capacity = &scenario.uavs[*k].capacity;
                if !useful[*k][j] || a[j] < reach[*k][j] {
                    return Err(format!(
                        "UAV {k} at {j}: not useful, or arrives before its reach"
                    ));
                }
                for (c, &h) in handed.iter().enumerate() {
                    let (r, cap) = (location.requirement[c], capacity[c]);
                    if h > 0 && (r == 0 || cap == 0 || h > r.min(cap)) {
                        return Err(format!("UAV {k} hands {h} of type {c} to {j}"));
                    }
                    supplied[c] += h;
                    used[*k][c] += h;
                }
                serves[*k].push(j);
            }
            if supplied
                .iter()
                .zip(&location.requirement)
                .any(|(s, r)| s < r)
            {
                return Err(format!("location {j} short: {supplied:?}"));
            }
        }
        for (k, uav) in scenario.uavs.iter().enumerate() {
            if used[k].iter().zip(&uav.capacity).any(|(u, c)| u > c) {
                return Err(format!("UAV {k} hands over more than it holds"));
            }
            for (p, &i) in serves[k].iter().enumerate() {
                for &j in &serves[k][p + 1..] {
                    // i served before j: a_j − a_i ≥ leg; the other row, with its M, switched
                    // off; and T ≥ min(reach) + leg.
                    let leg = leg_time(scenario, i, j);
                    let big = leg + upper - earliest[i];
                    if !sum_at_most(a[i], leg, a[j])
                        || a[i] - a[j] < leg - big + 1e-9 * upper
                        || !sum_at_most(reach[k][i].min(reach[k][j]), leg, point.time)
                    {
                        return Err(format!("UAV {k}: {i} at {} then {j} at {}", a[i], a[j]));
                    }
                }
            }
        }
        Ok(())
    }

    /// On 200 small instances: every point built satisfies every row of the MILP, and none is
    /// below the MILP's proven optimum; most instances have one.
    #[test]
    fn points_satisfy_the_milp_and_none_is_below_its_optimum() {
        let (mut built, mut compared) = (0, 0);
        for (uavs, locations) in [
            (2, 3),
            (3, 4),
            (4, 4),
            (5, 5),
            (2, 7),
            (3, 8),
            (5, 3),
            (2, 5),
        ] {
            for seed in 0..25 {
                let settings = GeneratorSettings::new(uavs, locations).unwrap();
                let scenario = generate(&settings, seed).unwrap();
                if binaries(&scenario) > MAX_BINARIES {
                    continue;
                }
                let (reach, _) = reach_times(&scenario, BoundMethod::DlpSequencing).unwrap();
                let Some(ptcfa) = mission_upper_bound(&scenario).unwrap() else {
                    continue;
                };
                let useful = useful(&scenario);
                let found = least_point(&scenario, &reach, &useful, ptcfa.time, &ptcfa.coalitions);
                let Some(point) = found else { continue };
                built += 1;
                satisfies(&scenario, &reach, &useful, ptcfa.time, &point)
                    .unwrap_or_else(|e| panic!("{uavs}x{locations} seed {seed}: {e}"));
                let milp = sequencing_bound(&scenario, &reach, ptcfa.time, None)
                    .unwrap()
                    .unwrap();
                if milp.optimal {
                    compared += 1;
                    assert!(
                        point.time >= milp.value - 1e-6,
                        "{uavs}x{locations} seed {seed}: a point at {} below the optimum {}",
                        point.time,
                        milp.value
                    );
                }
            }
        }
        assert!(
            built >= 150 && compared >= 75,
            "{built} points, {compared} compared"
        );
    }
}
