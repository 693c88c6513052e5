//! Forming one coalition (radius stretching, the flight to the location, the resources): each
//! member's DLP, the common length D*, the stretched radii, the arrival instant and the resource
//! hand-over. Shared by the event engine and the full-knowledge plan simulator, so every solver
//! is measured by the same code.

use crate::flight::FlightError;
use crate::geometry::{
    dubins_longest_path, reachable_lengths, stretch_dlp, GeometryError, Pose, ReachableLengths,
    StretchedPath, STRETCH_TOLERANCE,
};
use crate::scenario::Scenario;
use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// One coalition of a mission (the paper's Table 2 row). Indices are 0-based.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoalitionRecord {
    pub location: usize,
    /// Members in ascending index order.
    pub members: Vec<usize>,
    /// The UAV that detected the location.
    pub leader: usize,
    pub detected_at: f64,
    pub formed_at: f64,
    pub arrival: f64,
    /// The common length D*, metres.
    pub path_length: f64,
    /// D*/v, seconds.
    pub coalition_time: f64,
}

/// One member entering a coalition: its index, its pose at the formation instant and its
/// remaining resources.
#[derive(Debug, Clone, PartialEq)]
pub struct Joining<'a> {
    pub uav: usize,
    pub pose: Pose,
    pub remaining: &'a [u32],
}

/// A formed coalition: who flies which path and who gives what.
#[derive(Debug, Clone, PartialEq)]
pub struct Formation {
    pub location: usize,
    /// Members in hand-over order: ascending DLP length at r_min, then index.
    pub members: Vec<usize>,
    /// Each member's DLP length at r_min (same order).
    pub base_lengths: Vec<f64>,
    /// Each member's path stretched to the common length (same order).
    pub paths: Vec<StretchedPath>,
    /// The common length D*, metres.
    pub common_length: f64,
    pub formed_at: f64,
    /// `formed_at + common_length / speed`.
    pub arrival: f64,
    /// Units of each type each member gives, member after member in the same order, one entry
    /// per resource type apiece ([`Formation::given_by`]): one buffer, not one per member.
    pub given: Vec<u32>,
}

/// What one member of a formation leaves the coalition with: what it gives and where it is
/// released (at the location, with its own path's incoming heading).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Release<'f> {
    pub uav: usize,
    pub path: &'f StretchedPath,
    pub given: &'f [u32],
    pub pose: Pose,
}

impl Formation {
    /// Each member's release, in hand-over order. The engine and the plan simulator both apply
    /// a formation through this, so their states stay bit-identical.
    pub fn releases(&self, target: Point2<f64>) -> impl Iterator<Item = Release<'_>> {
        self.members
            .iter()
            .zip(&self.paths)
            .enumerate()
            .map(move |(i, (&uav, path))| Release {
                uav,
                path,
                given: self.given_by(i),
                pose: Pose {
                    position: target,
                    heading: path.path.incoming_heading,
                },
            })
    }

    /// The units of each type the `member`-th member (in hand-over order) gives; like indexing,
    /// it panics past the last member.
    pub fn given_by(&self, member: usize) -> &[u32] {
        let types = self.given.len() / self.members.len().max(1);
        &self.given[member * types..(member + 1) * types]
    }

    /// The trace row of this formation.
    pub fn record(&self, detected_at: f64, leader: usize, speed: f64) -> CoalitionRecord {
        let mut members = self.members.clone();
        members.sort_unstable();
        CoalitionRecord {
            location: self.location,
            members,
            leader,
            detected_at,
            formed_at: self.formed_at,
            arrival: self.arrival,
            path_length: self.common_length,
            coalition_time: self.common_length / speed,
        }
    }
}

/// The resource hand-over of one member: its remaining resources lose what it gives.
pub fn hand_over(remaining: &mut [u32], given: &[u32]) {
    for (have, &g) in remaining.iter_mut().zip(given) {
        *have -= g;
    }
}

/// Why a coalition could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormationError {
    #[error("a coalition needs at least one member")]
    Empty,
    #[error("UAV {0} appears twice in one coalition")]
    DuplicateMember(usize),
    #[error("the members' resources do not cover location {location}'s requirement (type {resource_type} short by {short})")]
    NotCovered {
        location: usize,
        resource_type: usize,
        short: u32,
    },
    #[error("geometry: {0}")]
    Geometry(#[from] GeometryError),
    #[error(transparent)]
    Flight(#[from] FlightError),
}

/// Whether `resources` (summed per type over the given UAVs) covers `requirement`.
pub fn covers<'a>(requirement: &[u32], resources: impl IntoIterator<Item = &'a [u32]>) -> bool {
    // What is still short per type, on the stack for the usual few types (this runs for every
    // candidate coalition of the planners).
    const ON_STACK: usize = 8;
    let mut stack = [0u64; ON_STACK];
    let mut heap = Vec::new();
    let short: &mut [u64] = if requirement.len() <= ON_STACK {
        &mut stack[..requirement.len()]
    } else {
        heap.resize(requirement.len(), 0);
        &mut heap
    };
    for (s, &r) in short.iter_mut().zip(requirement) {
        *s = u64::from(r);
    }
    for r in resources {
        for (s, &have) in short.iter_mut().zip(r) {
            *s = s.saturating_sub(u64::from(have));
        }
    }
    short.iter().all(|&s| s == 0)
}

/// For every subset of `holdings` (bit i of the index for `holdings[i]`, at most 16 of them),
/// whether it covers `requirement`: exactly [`covers`] of each subset, with each subset's
/// shortfall found from the subset without its lowest member. What is short of a type after
/// saturating subtractions of non-negative amounts is max(0, r − their sum) whatever their
/// order, so the one subtraction per subset gives the same shortfall as all of them.
pub fn covering_masks(requirement: &[u32], holdings: &[&[u32]]) -> Vec<bool> {
    assert!(
        holdings.len() <= 16,
        "covering_masks: {} holdings",
        holdings.len()
    );
    let types = requirement.len();
    let subsets = 1usize << holdings.len();
    let mut short = vec![0u64; subsets * types];
    for (s, &r) in short.iter_mut().zip(requirement) {
        *s = u64::from(r);
    }
    let mut covering = Vec::with_capacity(subsets);
    covering.push(short[..types].iter().all(|&s| s == 0));
    for mask in 1..subsets {
        let rest = mask & (mask - 1);
        let lowest = mask.trailing_zeros() as usize;
        let (done, todo) = short.split_at_mut(mask * types);
        let row = &mut todo[..types];
        row.copy_from_slice(&done[rest * types..(rest + 1) * types]);
        // As in `covers`, a holding shorter than the requirement gives nothing of the types past
        // its end.
        for (s, &have) in row.iter_mut().zip(holdings[lowest]) {
            *s = s.saturating_sub(u64::from(have));
        }
        covering.push(row.iter().all(|&s| s == 0));
    }
    covering
}

/// The fewest UAVs whose `holdings` (each UAV's amounts per type) can cover `requirement`: for
/// each type it requires, the fewest whose largest amounts of that type reach it, the largest
/// over the types (1 for a requirement of nothing, since a coalition has a member); `None` when
/// all of them together cannot. A lower bound on the size of every covering coalition.
pub fn fewest_members<'a>(
    requirement: &[u32],
    holdings: impl IntoIterator<Item = &'a [u32]> + Clone,
) -> Option<usize> {
    let mut needed = 1;
    let mut amounts: Vec<u64> = Vec::new();
    for (c, &r) in requirement.iter().enumerate() {
        if r == 0 {
            continue;
        }
        amounts.clear();
        amounts.extend(holdings.clone().into_iter().map(|h| u64::from(h[c])));
        amounts.sort_unstable_by(|a, b| b.cmp(a));
        let mut sum = 0;
        let count = amounts.iter().position(|&amount| {
            sum += amount;
            sum >= u64::from(r)
        })?;
        needed = needed.max(count + 1);
    }
    Some(needed)
}

/// The common length every member can fly: max over members of L(r_min), raised past the gap of
/// any member whose target is exactly ahead (it can fly straight or a full loop, nothing
/// between). Iterates to a fixed point; D* only grows and each member can raise it once.
pub fn common_length(
    scenario: &Scenario,
    location: usize,
    poses: &[Pose],
) -> Result<f64, GeometryError> {
    let target = scenario.locations[location].position;
    let sets = poses
        .iter()
        .map(|p| reachable_lengths(p, &target, scenario.min_turn_radius))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(common_length_of(sets.iter().copied()))
}

/// The common length D* of members with these reachable lengths (see [`common_length`]).
///
/// Each pass is a maximum, which is exact and takes the members in any order.
fn common_length_of(sets: impl Iterator<Item = ReachableLengths> + Clone) -> f64 {
    let mut length = sets
        .clone()
        .map(|s| s.smallest_at_least(0.0, STRETCH_TOLERANCE))
        .fold(0.0, f64::max);
    for _ in 0..=sets.clone().count() {
        let raised = sets
            .clone()
            .map(|s| s.smallest_at_least(length, STRETCH_TOLERANCE))
            .fold(length, f64::max);
        if raised <= length {
            break;
        }
        length = raised;
    }
    length
}

/// Form a coalition for `location` at time `t` from `joining`.
pub fn form_coalition(
    scenario: &Scenario,
    location: usize,
    joining: &[Joining<'_>],
    t: f64,
) -> Result<Formation, FormationError> {
    if joining.is_empty() {
        return Err(FormationError::Empty);
    }
    for (i, a) in joining.iter().enumerate() {
        if joining[..i].iter().any(|b| b.uav == a.uav) {
            return Err(FormationError::DuplicateMember(a.uav));
        }
    }
    let target = scenario.locations[location].position;
    let r_min = scenario.min_turn_radius;
    // Each member's DLP at the minimum radius, computed once: it orders the members, gives
    // their reachable lengths and is the start of their stretching.
    let bases = joining
        .iter()
        .map(|j| dubins_longest_path(&j.pose, &target, r_min))
        .collect::<Result<Vec<_>, GeometryError>>()?;
    let mut order: Vec<(f64, usize)> = bases.iter().map(|b| b.length).zip(0..).collect();
    order.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(joining[a.1].uav.cmp(&joining[b.1].uav))
    });
    let d_star = common_length_of(bases.iter().map(ReachableLengths::of_dlp));
    let paths = order
        .iter()
        .map(|&(_, i)| stretch_dlp(&bases[i], d_star))
        .collect::<Result<Vec<_>, _>>()?;
    let requirement = &scenario.locations[location].requirement;
    let mut still: Vec<u32> = requirement.clone();
    let mut given = Vec::with_capacity(order.len() * requirement.len());
    for &(_, i) in &order {
        given.extend(
            still
                .iter_mut()
                .zip(joining[i].remaining)
                .map(|(s, &have)| {
                    let give = have.min(*s);
                    *s -= give;
                    give
                }),
        );
    }
    if let Some((resource_type, &short)) = still.iter().enumerate().find(|(_, &s)| s > 0) {
        return Err(FormationError::NotCovered {
            location,
            resource_type,
            short,
        });
    }
    Ok(Formation {
        location,
        members: order.iter().map(|&(_, i)| joining[i].uav).collect(),
        base_lengths: order.iter().map(|&(l, _)| l).collect(),
        paths,
        common_length: d_star,
        formed_at: t,
        arrival: t + d_star / scenario.speed,
        given,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Location, Uav};
    use nalgebra::Point2;

    fn scenario(uavs: Vec<(f64, f64, f64, Vec<u32>)>, loc: (f64, f64, Vec<u32>)) -> Scenario {
        Scenario::new(
            uavs.into_iter()
                .map(|(x, y, h, capacity)| Uav {
                    pose: Pose::new(x, y, h),
                    capacity,
                })
                .collect(),
            vec![Location {
                position: Point2::new(loc.0, loc.1),
                requirement: loc.2,
            }],
        )
        .unwrap()
    }

    #[test]
    fn covering_masks_decide_every_subset_as_covers_does() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut both = [0usize; 2];
        for _ in 0..300 {
            let types = rng.random_range(0..4);
            let uavs = rng.random_range(0..7);
            let requirement: Vec<u32> = (0..types).map(|_| rng.random_range(0..6)).collect();
            // Holdings of every length, shorter and longer than the requirement included.
            let holdings: Vec<Vec<u32>> = (0..uavs)
                .map(|_| {
                    let length = rng.random_range(0..=types + 1);
                    (0..length).map(|_| rng.random_range(0..4)).collect()
                })
                .collect();
            let lists: Vec<&[u32]> = holdings.iter().map(Vec::as_slice).collect();
            let covering = covering_masks(&requirement, &lists);
            assert_eq!(covering.len(), 1 << uavs);
            for (mask, &covered) in covering.iter().enumerate() {
                let subset = (0..uavs)
                    .filter(|&i| mask & (1 << i) != 0)
                    .map(|i| lists[i]);
                assert_eq!(
                    covered,
                    covers(&requirement, subset),
                    "{requirement:?} {holdings:?} {mask}"
                );
                both[usize::from(covered)] += 1;
            }
        }
        assert!(both[0] > 100 && both[1] > 100, "{both:?}");
    }

    #[test]
    fn members_arrive_together_and_give_in_eta_order() {
        let s = scenario(
            vec![
                (200.0, 500.0, 0.0, vec![2, 1]),
                (700.0, 700.0, 3.0, vec![2, 2]),
            ],
            (500.0, 500.0, vec![3, 1]),
        );
        let joining: Vec<Joining> = s
            .uavs
            .iter()
            .enumerate()
            .map(|(uav, u)| Joining {
                uav,
                pose: u.pose,
                remaining: &u.capacity,
            })
            .collect();
        let f = form_coalition(&s, 0, &joining, 10.0).unwrap();
        // UAV 0 flies straight 300 m: the nearer one gives first.
        assert_eq!(f.members, vec![0, 1]);
        assert_eq!(f.given, vec![2, 1, 1, 0]);
        assert_eq!((f.given_by(0), f.given_by(1)), (&[2, 1][..], &[1, 0][..]));
        for p in &f.paths {
            assert!((p.path.length - f.common_length).abs() < 1e-6);
        }
        assert!((f.arrival - 10.0 - f.common_length / 10.0).abs() < 1e-12);
    }

    #[test]
    fn straight_member_forces_a_loop_length() {
        // UAV 0 straight ahead at 300 m; UAV 1 (target 200 m behind) needs a little more:
        // D* jumps to 300 + 2π·50.
        let s = scenario(
            vec![
                (200.0, 500.0, 0.0, vec![1]),
                (500.0, 700.0, std::f64::consts::FRAC_PI_2, vec![1]),
            ],
            (500.0, 500.0, vec![2]),
        );
        let poses: Vec<Pose> = s.uavs.iter().map(|u| u.pose).collect();
        let l1 = dubins_longest_path(&poses[1], &s.locations[0].position, 50.0)
            .unwrap()
            .length;
        assert!(l1 > 300.0 && l1 < 300.0 + std::f64::consts::TAU * 50.0);
        let d = common_length(&s, 0, &poses).unwrap();
        assert!((d - (300.0 + std::f64::consts::TAU * 50.0)).abs() < 1e-9);
    }

    #[test]
    fn uncovered_requirement_is_an_error() {
        let s = scenario(vec![(200.0, 500.0, 0.0, vec![1])], (500.0, 500.0, vec![2]));
        let joining = [Joining {
            uav: 0,
            pose: s.uavs[0].pose,
            remaining: &s.uavs[0].capacity,
        }];
        assert!(matches!(
            form_coalition(&s, 0, &joining, 0.0),
            Err(FormationError::NotCovered { short: 1, .. })
        ));
    }
}
