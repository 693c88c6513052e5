//! The leg tables of a scenario by heading state ([`LegBounds`]), built level by level so that
//! refining the intervals never lowers an entry.

use super::{
    behind_region, contains, contains_within, departure, exit_detour, first_piece_region,
    landed_detour_behind, landing, leg_floor, pointing_margin, position_scale, straight_way,
    CoupledLanding, CoupledRelease, Departure, ExitSegments, HeadingIntervals, Landing,
    BOUNDARY_MARGIN,
};
use crate::flight::SearchRule;
use crate::geometry::{angle_of, shortest_distance_to_point, GeometryError};
use crate::reach::{earliest_arrival_bound, loop_length, shaded};
use crate::Scenario;
use nalgebra::Point2;
use std::f64::consts::PI;

/// Every leg bound of a scenario, in seconds, by heading state.
///
/// A UAV at location i is in one of S = N + M − 1 heading states: state q < N holds the
/// headings of interval q except those within the rounding margin of a bearing from i to
/// another location; state N + t holds the headings within that margin of the bearing to the
/// t-th other location (in index order). Every heading is in some state, so a mission's route
/// is a path through the states. A leg that departs from an interval state never points at its
/// target (those headings are in the exact states), so it cannot fly straight; one that
/// departs from an exact state can, towards that location only.
#[derive(Debug, Clone)]
pub struct LegBounds {
    intervals: HeadingIntervals,
    locations: usize,
    /// Legs by `[((i·S + a)·M + j)·S + b]`.
    legs: Vec<f64>,
    /// First legs by `[(k·M + j)·S + b]`.
    first: Vec<f64>,
    /// The headings of each location's exact states, by `[i·(M − 1) + t]` (the same at every
    /// level), so that [`LegBounds::state_of`] computes no bearing.
    exact_headings: Vec<(f64, f64)>,
}

/// The headings of state `state` at location `i` (module docs of [`LegBounds`]), and whether
/// it is an exact bearing.
pub(super) fn state_headings(
    scenario: &Scenario,
    level: HeadingIntervals,
    i: usize,
    state: usize,
) -> ((f64, f64), bool) {
    let n = level.count();
    if state < n {
        return (level.interval(state), false);
    }
    let t = state - n;
    let other = if t < i { t } else { t + 1 };
    let (from, to) = (
        scenario.locations[i].position,
        scenario.locations[other].position,
    );
    let bearing = angle_of(to - from);
    let search = SearchRule::for_scenario(scenario);
    let margin = pointing_margin(position_scale(&search, &from, &to), (to - from).norm());
    ((bearing - margin.min(PI), bearing + margin.min(PI)), true)
}

impl LegBounds {
    /// The tables of `scenario` (validated by the caller) with `intervals` heading intervals,
    /// built one level after another from a single interval; each entry is the largest of its
    /// own floor and its coarser parent's (module docs), so refining never lowers one.
    pub fn new(scenario: &Scenario, intervals: HeadingIntervals) -> Result<Self, GeometryError> {
        let m = scenario.locations.len();
        let k = scenario.uavs.len();
        let mut legs: Vec<f64> = Vec::new();
        let mut first: Vec<f64> = vec![f64::NEG_INFINITY; k * m * m];
        // The first legs' earliest arrival (with waiting) and free-heading distance, the same
        // at every level, by `[k·M + j]`.
        let search = SearchRule::for_scenario(scenario);
        let (radius, speed) = (scenario.min_turn_radius, scenario.speed);
        let mut first_floors = Vec::with_capacity(k * m);
        for uav in &scenario.uavs {
            for l in &scenario.locations {
                let to = l.position;
                let reach = earliest_arrival_bound(&search, &uav.pose, 0.0, &to, radius)?.time;
                let shortest = shaded(shortest_distance_to_point(&uav.pose, &to, radius)? / speed);
                first_floors.push(reach.max(shortest));
            }
        }
        let exact = ExactSides::new(scenario)?;
        let mut count = 1;
        loop {
            let level = HeadingIntervals::new(count)?;
            let (next_legs, next_first) =
                level_tables(scenario, level, &legs, &first, &first_floors, &exact)?;
            legs = next_legs;
            first = next_first;
            if count == intervals.count() {
                break;
            }
            count *= 2;
        }
        let exact_headings = (0..m)
            .flat_map(|i| (0..m.saturating_sub(1)).map(move |t| (i, t)))
            .map(|(i, t)| state_headings(scenario, intervals, i, intervals.count() + t).0)
            .collect();
        Ok(LegBounds {
            intervals,
            locations: m,
            legs,
            first,
            exact_headings,
        })
    }

    pub fn intervals(&self) -> HeadingIntervals {
        self.intervals
    }

    /// Heading states per location: the intervals, then one exact bearing per other location.
    pub fn states(&self) -> usize {
        self.intervals.count() + self.locations.saturating_sub(1)
    }

    /// The state a UAV at location `i` with `heading` is in: the first exact state whose
    /// headings hold it, else its interval.
    pub fn state_of(&self, i: usize, heading: f64) -> usize {
        let n = self.intervals.count();
        let others = self.locations.saturating_sub(1);
        let exact = &self.exact_headings[i * others..(i + 1) * others];
        match exact.iter().position(|&bearing| contains(bearing, heading)) {
            Some(t) => n + t,
            None => self.intervals.index_of(heading),
        }
    }

    /// Seconds at least, from a release at location `i` in heading state `from` to an arrival
    /// at location `j` in heading state `to` (`i ≠ j`).
    pub fn leg_time(&self, i: usize, from: usize, j: usize, to: usize) -> f64 {
        let (s, m) = (self.states(), self.locations);
        self.legs[((i * s + from) * m + j) * s + to]
    }

    /// [`Self::leg_time`] from `i` in state `from` to `j`, for every arrival state in turn.
    pub fn leg_times(&self, i: usize, from: usize, j: usize) -> &[f64] {
        let (s, m) = (self.states(), self.locations);
        let start = ((i * s + from) * m + j) * s;
        &self.legs[start..start + s]
    }

    /// Seconds at least, from UAV `k`'s start to its first coalition's arrival at location `j`
    /// in heading state `to`.
    pub fn first_time(&self, k: usize, j: usize, to: usize) -> f64 {
        self.first[(k * self.locations + j) * self.states() + to]
    }
}

/// The sides of the exact-bearing states, which hold the same headings at every level: the
/// departure from location i in its t-th exact state towards j, and the landing at j from i in
/// j's t-th exact state, by `[(i·M + j)·(M − 1) + t]`; and each location's first-piece regions
/// of its exact states, by `[i·(M − 1) + t]`.
///
/// An entry between two exact states, or a first leg landing in one, is therefore the same
/// floor at every level, and the largest of it and its parent's is the parent's: from the
/// second level on it is copied, bit for bit what computing it again would give.
struct ExactSides {
    departures: Vec<Departure>,
    landings: Vec<Landing>,
    regions: Vec<Option<Vec<Point2<f64>>>>,
}

impl ExactSides {
    fn new(scenario: &Scenario) -> Result<Self, GeometryError> {
        let search = SearchRule::for_scenario(scenario);
        let radius = scenario.min_turn_radius;
        let m = scenario.locations.len();
        let exact = m.saturating_sub(1);
        // The exact states are the same at every level; the first level indexes them.
        let level = HeadingIntervals::new(1)?;
        let headings = |i: usize, t: usize| state_headings(scenario, level, i, 1 + t).0;
        let position = |j: usize| scenario.locations[j].position;
        let mut departures = Vec::with_capacity(m * m * exact);
        let mut landings = Vec::with_capacity(m * m * exact);
        for i in 0..m {
            for j in 0..m {
                for t in 0..exact {
                    if i == j {
                        // Never read: a leg joins two distinct locations.
                        departures.push(Departure::default());
                        landings.push(Landing::default());
                        continue;
                    }
                    let (from, to) = (position(i), position(j));
                    departures.push(departure(&search, &from, headings(i, t), &to, radius)?);
                    landings.push(landing(&search, &from, &to, headings(j, t), radius)?);
                }
            }
        }
        let regions = (0..m)
            .flat_map(|i| (0..exact).map(move |t| (i, t)))
            .map(|(i, t)| first_piece_region(&search, &position(i), headings(i, t)))
            .collect();
        Ok(ExactSides {
            departures,
            landings,
            regions,
        })
    }
}

/// One level's leg and first-leg tables (seconds), each entry at least its parent's in the
/// previous level's tables (`legs`, `first`, at half the intervals; `legs` empty at the first
/// level).
fn level_tables(
    scenario: &Scenario,
    level: HeadingIntervals,
    legs: &[f64],
    first: &[f64],
    first_floors: &[f64],
    exact: &ExactSides,
) -> Result<(Vec<f64>, Vec<f64>), GeometryError> {
    let search = SearchRule::for_scenario(scenario);
    let radius = scenario.min_turn_radius;
    let speed = scenario.speed;
    let m = scenario.locations.len();
    let n = level.count();
    let states = n + m.saturating_sub(1);
    let parent_n = (n / 2).max(1);
    let parent_states = parent_n + m.saturating_sub(1);
    let parent = |state: usize| {
        if state < n {
            state / 2
        } else {
            state - n + parent_n
        }
    };
    let position = |j: usize| scenario.locations[j].position;
    // Every location's state headings at this level, computed once.
    let table_of_headings: Vec<Vec<((f64, f64), bool)>> = (0..m)
        .map(|i| {
            (0..states)
                .map(|a| state_headings(scenario, level, i, a))
                .collect()
        })
        .collect();
    let headings = |i: usize, state: usize| table_of_headings[i][state];
    // Each location's landing states as the couplings read them, and the boundary behind it
    // for a straight landing, by `[j·S + b]`: the same for every release.
    let landings_at: Vec<CoupledLanding> = (0..m)
        .flat_map(|j| (0..states).map(move |b| (j, b)))
        .map(|(j, b)| CoupledLanding::new(headings(j, b).0))
        .collect();
    let behind: Vec<Option<Vec<Point2<f64>>>> = (0..m)
        .flat_map(|j| (0..states).map(move |b| (j, b)))
        .map(|(j, b)| behind_region(&search, &position(j), headings(j, b).0))
        .collect();
    let exacts = m.saturating_sub(1);
    // From the second level on, a first leg landing in an exact state, and an entry between
    // two exact states, are copied from the parent level (see `ExactSides`).
    let copied_landing = |b: usize| !legs.is_empty() && b >= n;
    let copied = |a: usize, b: usize| a >= n && copied_landing(b);
    let mut table = vec![0.0; m * states * m * states];
    let mut regions: Vec<Option<Vec<Point2<f64>>>> = Vec::with_capacity(n);
    for i in 0..m {
        regions.clear();
        regions.extend((0..n).map(|a| first_piece_region(&search, &position(i), headings(i, a).0)));
        let exits: Vec<Option<ExitSegments>> = (0..states)
            .map(|a| ExitSegments::new(&search, &position(i), headings(i, a).0))
            .collect();
        let region = |a: usize| {
            if a < n {
                regions[a].as_deref()
            } else {
                exact.regions[i * exacts + a - n].as_deref()
            }
        };
        let releases: Vec<Option<CoupledRelease>> = (0..states)
            .map(|a| {
                region(a).map(|region| CoupledRelease::new(region, &position(i), headings(i, a).0))
            })
            .collect();
        for j in (0..m).filter(|&j| j != i) {
            let (from, to) = (position(i), position(j));
            let sides = (i * m + j) * exacts;
            let targets: Vec<_> = releases
                .iter()
                .map(|release| {
                    release
                        .as_ref()
                        .map(|release| (release, release.toward(&to)))
                })
                .collect();
            let departures: Vec<Departure> = (0..states)
                .map(|a| {
                    if a >= n {
                        return Ok(exact.departures[sides + a - n]);
                    }
                    let mut side = departure(&search, &from, headings(i, a).0, &to, radius)?;
                    // An interval state holds no heading that points at a location.
                    side.pointing = false;
                    Ok(side)
                })
                .collect::<Result<_, GeometryError>>()?;
            let landings: Vec<Landing> = (0..states)
                .map(|b| {
                    if b >= n {
                        return Ok(exact.landings[sides + b - n]);
                    }
                    landing(&search, &from, &to, headings(j, b).0, radius)
                })
                .collect::<Result<_, _>>()?;
            for a in 0..states {
                for b in 0..states {
                    if copied(a, b) {
                        table[((i * states + a) * m + j) * states + b] = legs
                            [((i * parent_states + parent(a)) * m + j) * parent_states + parent(b)];
                        continue;
                    }
                    let arrival = headings(j, b).0;
                    let (departure, landing) = (&departures[a], &landings[b]);
                    let coarser = if legs.is_empty() {
                        f64::NEG_INFINITY
                    } else {
                        legs[((i * parent_states + parent(a)) * m + j) * parent_states + parent(b)]
                    };
                    let straight = straight_way(departure, landing);
                    let coupled =
                        targets[a]
                            .as_ref()
                            .map_or(departure.loop_floor, |(release, target)| {
                                release.floor(
                                    target,
                                    &landings_at[j * states + b],
                                    radius,
                                    departure.loop_floor,
                                    straight,
                                )
                            });
                    let turning = coupled.max(departure.loop_floor).max(landing.turn_floor);
                    // The detour with its landing matters only where it is the least way, and
                    // where the floor could pass its parent's: whatever the detour, the floor is
                    // at most `ceiling` (`leg_floor`), and the entry is at least the parent's.
                    let cap = straight.min(turning);
                    let ceiling = shaded(cap.max(landing.free).max(departure.straight) / speed);
                    let detour = match &exits[a] {
                        Some(exits) if departure.detour < cap && ceiling > coarser => {
                            let behind = behind[j * states + b].as_deref();
                            let landed = landed_detour_behind(
                                exits,
                                &to,
                                arrival,
                                radius,
                                departure.loop_floor,
                                cap,
                                behind,
                            );
                            shaded(landed).max(departure.detour)
                        }
                        _ => departure.detour,
                    };
                    let floor = shaded(leg_floor(departure, landing, turning, detour) / speed);
                    table[((i * states + a) * m + j) * states + b] = floor.max(coarser);
                }
            }
        }
    }
    let mut firsts = Vec::with_capacity(scenario.uavs.len() * m * states);
    for (k, uav) in scenario.uavs.iter().enumerate() {
        let start = uav.pose;
        let heading = (start.heading, start.heading);
        // The new couplings read the heading reduced as its direction has it (a huge heading
        // loses its margins otherwise).
        let reduced = angle_of(start.direction());
        let reduced = (reduced, reduced);
        let region = first_piece_region(&search, &start.position, heading);
        let release = region
            .as_deref()
            .map(|region| CoupledRelease::new(region, &start.position, reduced));
        let exits = ExitSegments::new(&search, &start.position, reduced);
        for j in 0..m {
            let to = position(j);
            let d = (to - start.position).norm();
            let reach_or_shortest = first_floors[k * m + j];
            // Formed on the first search piece at a non-pointing instant: a turning-away path
            // no shorter than L̃ at the start (F̃ never decreases), stretched to land as it
            // does; pointing at the start: straight, landing along the start heading; later: at
            // least the exit detour.
            let coupled = release.as_ref().map(|release| {
                let loop_length = loop_length(&start, &to, radius).unwrap_or(d);
                let margin = pointing_margin(position_scale(&search, &start.position, &to), d);
                let pointing = contains_within(heading, angle_of(to - start.position), margin);
                let detour = exit_detour(&search, &start.position, heading, &to)
                    .map_or(d, |v| v - BOUNDARY_MARGIN);
                (release, release.toward(&to), loop_length, pointing, detour)
            });
            for b in 0..states {
                if copied_landing(b) {
                    firsts.push(first[(k * m + j) * parent_states + parent(b)]);
                    continue;
                }
                let coarser = first[(k * m + j) * parent_states + parent(b)];
                let arrival = headings(j, b).0;
                let landed = landing(&search, &start.position, &to, arrival, radius)?;
                let mut value = reach_or_shortest.max(shaded(landed.free / speed));
                if let Some((release, target, loop_length, pointing, detour)) = &coupled {
                    let straight = if *pointing && contains(arrival, start.heading) {
                        d
                    } else {
                        f64::INFINITY
                    };
                    let coupled = release.floor(
                        target,
                        &landings_at[j * states + b],
                        radius,
                        shaded(*loop_length),
                        straight,
                    );
                    let turning = shaded(coupled).max(landed.turn_floor);
                    let cap = straight.min(turning);
                    // As in the leg table: the landed detour is computed only where the entry
                    // could pass its parent's.
                    let ceiling = value.max(shaded(cap.max(d) / speed));
                    let detour = match &exits {
                        Some(exits) if *detour < cap && ceiling > coarser => {
                            let behind = behind[j * states + b].as_deref();
                            let loop_floor = shaded(*loop_length);
                            landed_detour_behind(
                                exits, &to, arrival, radius, loop_floor, cap, behind,
                            )
                            .max(*detour)
                        }
                        _ => *detour,
                    };
                    let least = straight.min(turning).min(detour).max(d);
                    value = value.max(shaded(least / speed));
                }
                firsts.push(value.max(coarser));
            }
        }
    }
    Ok((table, firsts))
}
