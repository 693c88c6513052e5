//! A preview: the cost of a schedule's plan with its tail replaced, formed coalition by
//! coalition on one reused simulator, each coalition whose members the change left where the
//! schedule has them counted again from its kept formation ([`Origins`]), and stopped on its
//! lower bound (the arguments are in the parent module's docs).

use super::cost::{Cost, FinalShortfall, Totals};
use super::Schedule;
use uav_coalitions::plan::{PlanSimulator, PlannedCoalition};
use uav_coalitions::Objective;

impl<'s> Schedule<'s> {
    /// The cost of the plan made of this schedule's first `from` coalitions followed by `tail`,
    /// when every coalition of the tail forms and the cost's search value is strictly below
    /// `threshold` (if any); `None` otherwise. `shortfall` is what the finished plan leaves
    /// unserved; with pruning on, the preview stops as soon as its lower bound (see the module
    /// docs) reaches the threshold.
    pub(super) fn preview<'a>(
        &self,
        from: usize,
        tail: impl Iterator<Item = TailCoalition<'a>>,
        objective: Objective,
        shortfall: &FinalShortfall,
        threshold: Option<f64>,
    ) -> Option<Cost> {
        let mut counts = self.previews.get();
        let start = &self.states[from];
        let scenario = start.scenario();
        let (locations, speed) = (scenario.locations.len(), scenario.speed);
        let mut scratch = self.scratch.borrow_mut();
        let Scratch { sim, origin } = &mut *scratch;
        // Only the members of a coalition formed afresh are read from it (parent module docs).
        let sim = sim.get_or_insert_with(|| start.scoring_copy());
        origin.clear();
        origin.resize(start.uavs().len(), UNTOUCHED);
        let mut totals = Totals::of(start, self.arrivals[from]);
        let reached = |totals: &Totals| {
            threshold.is_some_and(|t| {
                Cost::from_parts(totals, locations, objective, shortfall).search_value() >= t
            })
        };
        for (location, members, source) in tail {
            if self.prune && reached(&totals) {
                counts.pruned += 1;
                self.previews.set(counts);
                return None;
            }
            counts.formations += 1;
            let reused =
                self.origins
                    .reusable(&self.coalitions, (location, members, source), from, origin);
            if let Some(i) = reused {
                totals.add(self.formed(i), speed);
                for &k in members {
                    origin[k] = i;
                }
                continue;
            }
            for &k in members {
                match origin[k] {
                    UNTOUCHED => sim.copy_uav_from(start, k),
                    MOVED => {}
                    after => sim.copy_uav_from(&self.states[after + 1], k),
                }
                origin[k] = MOVED;
            }
            match sim.push_shared(location, members).as_ref() {
                Ok(formed) => totals.add(formed, speed),
                Err(_) => {
                    counts.infeasible += 1;
                    self.previews.set(counts);
                    return None;
                }
            }
        }
        counts.scored += 1;
        self.previews.set(counts);
        // The plan finished: it serves exactly what the shortfall assumed.
        let cost = Cost::from_parts(&totals, locations, objective, shortfall);
        (!reached(&totals)).then_some(cost)
    }
}

/// One coalition of a previewed tail: its location, its members, and the index of the
/// schedule's coalition it is unchanged, when the caller knows it is one (a preview then looks
/// nothing up to find it).
pub type TailCoalition<'a> = (usize, &'a [usize], Option<usize>);

/// A UAV in a preview whose state no coalition of the tail has changed.
const UNTOUCHED: usize = usize::MAX;
/// A UAV in a preview moved by a coalition formed afresh.
const MOVED: usize = usize::MAX - 1;
/// No earlier coalition: a member's `prior` where the coalition is its first.
const NONE: usize = usize::MAX;

/// What a preview runs on: a simulator that holds the true state of the UAVs a coalition formed
/// afresh has moved ([`MOVED`]), and each UAV's origin ([`UNTOUCHED`], [`MOVED`] or the
/// schedule's coalition whose state it has). A coalition formed afresh takes its other members'
/// states from the schedule first; the rest of the simulator is never read.
#[derive(Debug, Default)]
pub(super) struct Scratch<'s> {
    sim: Option<PlanSimulator<'s>>,
    origin: Vec<usize>,
}

/// For each coalition of a schedule, the last earlier coalition of each member (`prior`), and
/// each location's coalition.
#[derive(Debug, Clone, Default)]
pub(super) struct Origins {
    /// `prior[start[i] + m]`: the last coalition before i that coalition i's m-th member joins,
    /// or [`NONE`].
    prior: Vec<usize>,
    start: Vec<usize>,
    /// `coalition_of[j]`: the coalition serving location j, or [`NONE`].
    coalition_of: Vec<usize>,
    /// Scratch: each UAV's last coalition so far.
    last: Vec<usize>,
}

impl Origins {
    pub(super) fn rebuild(
        &mut self,
        coalitions: &[PlannedCoalition],
        uavs: usize,
        locations: usize,
    ) {
        self.prior.clear();
        self.start.clear();
        self.last.clear();
        self.last.resize(uavs, NONE);
        self.coalition_of.clear();
        self.coalition_of.resize(locations, NONE);
        for (i, c) in coalitions.iter().enumerate() {
            self.start.push(self.prior.len());
            self.coalition_of[c.location] = i;
            for &k in &c.members {
                self.prior.push(self.last[k]);
                self.last[k] = i;
            }
        }
    }

    /// The schedule's coalition whose formation a tail coalition (`location`, `members`, and
    /// the schedule's coalition it is, if known) is again, given each UAV's origin in a preview
    /// from position `from` (see the parent module's docs).
    fn reusable(
        &self,
        coalitions: &[PlannedCoalition],
        (location, members, source): TailCoalition<'_>,
        from: usize,
        origin: &[usize],
    ) -> Option<usize> {
        let i = match source {
            Some(i) => {
                debug_assert!(
                    coalitions[i].location == location && coalitions[i].members == members
                );
                i
            }
            None => {
                let i = *self.coalition_of.get(location)?;
                if i == NONE || !same_members(&coalitions[i].members, members) {
                    return None;
                }
                i
            }
        };
        if i < from {
            return None;
        }
        let priors = &self.prior[self.start[i]..self.start[i] + members.len()];
        members
            .iter()
            .zip(priors)
            .all(|(&k, &prior)| match origin[k] {
                UNTOUCHED => prior == NONE || prior < from,
                MOVED => false,
                after => after == prior,
            })
            .then_some(i)
    }
}

/// Whether two member lists are equal, element by element: they hold a few UAVs, for which a
/// call to the C library's `memcmp` costs more than the comparison.
fn same_members(a: &[usize], b: &[usize]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x == y)
}
