//! Moves along the UAVs' routes, and the descent that applies them to ALNS's new best plans.
//!
//! Where a few UAVs serve many locations, a plan is mostly each UAV's route (the coalitions it
//! joins, in plan order), and every leg is a Dubins longest path whose length depends on the
//! heading the UAV arrives with: the order of a route matters more than who serves what. The
//! destroy-and-repair operators re-insert locations one at a time with fresh members; these
//! moves keep a coalition's members while they change its place, reverse a stretch of one
//! route, or trade UAVs between routes.
//!
//! Every move is scored as a whole plan by [`Schedule::tail_cost_if_below`], incrementally from
//! the first coalition it changes and pruned on the same proven bound as the insertions, on a
//! view of the changed plan that copies nothing; a move is taken only when the plan's search
//! value strictly drops, so a descent always ends.

use super::schedule::{Schedule, TailCoalition};
use uav_coalitions::plan::PlannedCoalition;
use uav_coalitions::Objective;

operators! {
    /// The route moves of [`descend`], in the order it tries them.
    Move {
        /// One coalition, with its members, moved to another position of the plan (or-opt).
        Relocate => "relocate",
        /// Two coalitions, with their members, exchange their positions.
        Swap => "swap",
        /// A stretch of one UAV's route flown in reverse order (2-opt): the coalitions at its
        /// positions, with their members, take each other's places.
        Reverse => "2-opt",
        /// UAVs traded between routes: one member of a coalition replaced by another UAV, a UAV
        /// joining or leaving a coalition, or two UAVs exchanged in every coalition from some
        /// position on (a cross-exchange of the tails of their routes).
        Exchange => "exchange",
    }
}

/// One neighbour of a plan, as the positions and UAVs it touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Step {
    /// Take the coalition at `from` out and put it back at index `to` of the shortened plan.
    Relocate { from: usize, to: usize },
    /// Exchange the coalitions at `first < second`.
    Swap { first: usize, second: usize },
    /// Reverse the coalitions at `uav`'s positions `start..=end` (indices into its route).
    Reverse {
        uav: usize,
        start: usize,
        end: usize,
    },
    /// In the coalition at `at`, member `out` replaced by `into` (not a member).
    Replace { at: usize, out: usize, into: usize },
    /// UAV `into` joins the coalition at `at`.
    Join { at: usize, into: usize },
    /// Member `out` leaves the coalition at `at` (which keeps at least one member).
    Leave { at: usize, out: usize },
    /// UAVs `a` and `b` exchanged in every coalition from `from` on that holds one of them.
    CrossTail { a: usize, b: usize, from: usize },
}

impl Step {
    /// The first position of the plan the step changes; `stops` is the route of a
    /// [`Step::Reverse`]'s UAV (unread for the other steps).
    fn first_position(self, stops: &[usize]) -> usize {
        match self {
            Step::Relocate { from, to } => from.min(to),
            Step::Swap { first, .. } => first,
            Step::Reverse { start, .. } => stops[start],
            Step::Replace { at, .. } | Step::Join { at, .. } | Step::Leave { at, .. } => at,
            Step::CrossTail { from, .. } => from,
        }
    }
}

/// The positions of the coalitions `uav` joins, in plan order.
fn route(coalitions: &[PlannedCoalition], uav: usize) -> Vec<usize> {
    (0..coalitions.len())
        .filter(|&i| coalitions[i].members.contains(&uav))
        .collect()
}

/// Every neighbour of `schedule`'s plan under `kind`, in a fixed order.
fn neighbours(kind: Move, schedule: &Schedule<'_>) -> Vec<Step> {
    let coalitions = schedule.coalitions();
    let scenario = schedule.last().scenario();
    let uavs = scenario.uavs.len();
    let length = coalitions.len();
    let mut steps = Vec::new();
    match kind {
        Move::Relocate => {
            for from in 0..length {
                for to in 0..length {
                    if to != from {
                        steps.push(Step::Relocate { from, to });
                    }
                }
            }
        }
        Move::Swap => {
            for first in 0..length {
                // Adjacent coalitions with disjoint members commute (the same mission), so of
                // adjacent pairs only those that share a member are swapped.
                for second in first + 1..length {
                    let disjoint = !coalitions[first]
                        .members
                        .iter()
                        .any(|k| coalitions[second].members.contains(k));
                    if second > first + 1 || !disjoint {
                        steps.push(Step::Swap { first, second });
                    }
                }
            }
        }
        Move::Reverse => {
            // Stretches of two are swaps; reverse three or more of one route.
            for uav in 0..uavs {
                let stops = route(coalitions, uav).len();
                for start in 0..stops {
                    for end in start + 2..stops {
                        steps.push(Step::Reverse { uav, start, end });
                    }
                }
            }
        }
        Move::Exchange => {
            for (at, c) in coalitions.iter().enumerate() {
                // A newcomer that holds nothing the location needs cannot stand in for a member
                // that gives (and for one that gives nothing, a join and a leave do as well).
                let requirement = &scenario.locations[c.location].requirement;
                let state = schedule.state_before(at);
                let useful = |k: usize| {
                    requirement.iter().all(|&r| r == 0)
                        || requirement
                            .iter()
                            .zip(state.remaining(k).iter())
                            .any(|(&r, &h)| r > 0 && h > 0)
                };
                let newcomers: Vec<usize> = (0..uavs)
                    .filter(|&k| !c.members.contains(&k) && useful(k))
                    .collect();
                for &out in &c.members {
                    for &into in &newcomers {
                        steps.push(Step::Replace { at, out, into });
                    }
                    if c.members.len() > 1 {
                        steps.push(Step::Leave { at, out });
                    }
                }
                // Any UAV may join: one that gives nothing still flies there, which places it
                // for its next coalition.
                for into in (0..uavs).filter(|k| !c.members.contains(k)) {
                    steps.push(Step::Join { at, into });
                }
            }
            for a in 0..uavs {
                for b in a + 1..uavs {
                    // A cut just before each coalition that holds one of them but not both
                    // (a cut anywhere else repeats one of these).
                    let cuts = (0..length).filter(|&i| {
                        let m = &coalitions[i].members;
                        m.contains(&a) != m.contains(&b)
                    });
                    for from in cuts {
                        steps.push(Step::CrossTail { a, b, from });
                    }
                }
            }
        }
    }
    steps
}

/// The plan after `step`, and the first position it changes: the moves written out plainly on
/// a copy of the whole plan, against which [`TailView`] is checked.
#[cfg(test)]
fn apply(step: Step, coalitions: &[PlannedCoalition]) -> (Vec<PlannedCoalition>, usize) {
    let mut plan = coalitions.to_vec();
    let first = match step {
        Step::Relocate { from, to } => {
            let moved = plan.remove(from);
            plan.insert(to, moved);
            from.min(to)
        }
        Step::Swap { first, second } => {
            plan.swap(first, second);
            first
        }
        Step::Reverse { uav, start, end } => {
            let stops = route(coalitions, uav);
            let slots = &stops[start..=end];
            for (&slot, &source) in slots.iter().zip(slots.iter().rev()) {
                plan[slot] = coalitions[source].clone();
            }
            slots[0]
        }
        Step::Replace { at, out, into } => {
            for k in &mut plan[at].members {
                if *k == out {
                    *k = into;
                }
            }
            at
        }
        Step::Join { at, into } => {
            plan[at].members.push(into);
            at
        }
        Step::Leave { at, out } => {
            plan[at].members.retain(|&k| k != out);
            at
        }
        Step::CrossTail { a, b, from } => {
            for c in &mut plan[from..] {
                if c.members.contains(&a) != c.members.contains(&b) {
                    for k in &mut c.members {
                        if *k == a {
                            *k = b;
                        } else if *k == b {
                            *k = a;
                        }
                    }
                }
            }
            from
        }
    };
    (plan, first)
}

/// A step's plan from the first position it changes on, as positions of the plan it changes
/// and the member lists it rewrites: previewing a move copies no coalition (the view is written
/// out only for a move that is taken).
#[derive(Debug, Default)]
struct TailView {
    slots: Vec<Slot>,
    /// The rewritten member lists, end to end.
    members: Vec<usize>,
    /// Scratch: a UAV's route.
    stops: Vec<usize>,
}

/// One position of a [`TailView`].
#[derive(Debug, Clone, Copy)]
enum Slot {
    /// The plan's coalition at this index, as it is.
    Kept(usize),
    /// The plan's coalition at `source` with the members at `start..end` of the view's buffer.
    Rewritten {
        source: usize,
        start: usize,
        end: usize,
    },
}

impl TailView {
    /// The view of `step` on `coalitions`; returns the first position it changes.
    fn fill(&mut self, step: Step, coalitions: &[PlannedCoalition]) -> usize {
        self.members.clear();
        if let Step::Reverse { uav, .. } = step {
            self.stops.clear();
            self.stops
                .extend((0..coalitions.len()).filter(|&i| coalitions[i].members.contains(&uav)));
        }
        let first = step.first_position(&self.stops);
        self.slots.clear();
        self.slots.extend((first..coalitions.len()).map(Slot::Kept));
        let slots = &mut self.slots;
        let members = &mut self.members;
        let mut rewrite = |at: usize, list: &mut dyn FnMut(&mut Vec<usize>)| {
            let start = members.len();
            list(members);
            slots[at - first] = Slot::Rewritten {
                source: at,
                start,
                end: members.len(),
            };
        };
        match step {
            Step::Relocate { from, to } => {
                let moved = slots.remove(from - first);
                slots.insert(to - first, moved);
            }
            Step::Swap { first: a, second } => slots.swap(a - first, second - first),
            Step::Reverse { start, end, .. } => {
                let picked = &self.stops[start..=end];
                for (&slot, &source) in picked.iter().zip(picked.iter().rev()) {
                    slots[slot - first] = Slot::Kept(source);
                }
            }
            Step::Replace { at, out, into } => rewrite(at, &mut |list| {
                list.extend(
                    coalitions[at]
                        .members
                        .iter()
                        .map(|&k| if k == out { into } else { k }),
                )
            }),
            Step::Join { at, into } => rewrite(at, &mut |list| {
                list.extend_from_slice(&coalitions[at].members);
                list.push(into);
            }),
            Step::Leave { at, out } => rewrite(at, &mut |list| {
                list.extend(coalitions[at].members.iter().copied().filter(|&k| k != out))
            }),
            Step::CrossTail { a, b, from } => {
                for (at, coalition) in coalitions.iter().enumerate().skip(from) {
                    let m = &coalition.members;
                    if m.contains(&a) != m.contains(&b) {
                        rewrite(at, &mut |list| {
                            list.extend(m.iter().map(|&k| match k {
                                k if k == a => b,
                                k if k == b => a,
                                k => k,
                            }))
                        });
                    }
                }
            }
        }
        first
    }

    /// The view's coalitions as a plan's.
    fn to_coalitions(&self, coalitions: &[PlannedCoalition]) -> Vec<PlannedCoalition> {
        self.iter(coalitions)
            .map(|(location, members, _)| PlannedCoalition {
                location,
                members: members.to_vec(),
            })
            .collect()
    }

    /// The view's coalitions in plan order, each with the plan's index where it is the plan's
    /// coalition unchanged.
    fn iter<'a>(
        &'a self,
        coalitions: &'a [PlannedCoalition],
    ) -> impl Iterator<Item = TailCoalition<'a>> + 'a {
        self.slots.iter().map(move |&slot| match slot {
            Slot::Kept(i) => (
                coalitions[i].location,
                coalitions[i].members.as_slice(),
                Some(i),
            ),
            Slot::Rewritten { source, start, end } => {
                (coalitions[source].location, &self.members[start..end], None)
            }
        })
    }
}

/// Improve `schedule` by first-improvement descent over the route moves: each pass tries the
/// kinds in [`Move::ALL`] order and takes the first neighbour whose search value is strictly
/// lower, until a pass finds none or `exhausted` (checked before every neighbour) says the
/// budget is spent. Returns how many moves of each kind were taken, in [`Move::ALL`] order.
pub fn descend(
    schedule: &mut Schedule<'_>,
    objective: Objective,
    exhausted: &dyn Fn(&Schedule<'_>) -> bool,
) -> Vec<u64> {
    let mut taken = vec![0; Move::ALL.len()];
    let mut view = TailView::default();
    'pass: loop {
        let current = schedule.cost(objective).search_value();
        for (index, &kind) in Move::ALL.iter().enumerate() {
            for step in neighbours(kind, schedule) {
                if exhausted(schedule) {
                    break 'pass;
                }
                let first = view.fill(step, schedule.coalitions());
                let previewed = view.iter(schedule.coalitions());
                if schedule
                    .tail_cost_if_below(previewed, first, objective, current)
                    .is_some()
                {
                    let tail = view.to_coalitions(schedule.coalitions());
                    schedule.replace_tail(&tail, first);
                    taken[index] += 1;
                    continue 'pass;
                }
            }
        }
        break;
    }
    taken
}

#[cfg(test)]
mod tests;
