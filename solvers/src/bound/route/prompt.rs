//! The prompt parts of the route relaxations ([`prompt_bounds`]): walks whose legs into
//! one-member coalitions are prompt ([`PromptLegs`]), with a budget for the others, the
//! prompt routes ([`super::prompt_routes`]) and the prize walks ([`super::prizes`]); the
//! argument is in the parent module's docs.

use super::finite_legs::FiniteLegs;
use super::prizes::prize_walks;
use super::prompt_routes::prompt_routes;
use super::walks::{members_needed, not_from, offer};
use crate::bound::contradiction;
use uav_coalitions::legs::{LegBounds, PromptLegs};
use uav_coalitions::reach::shaded;
use uav_coalitions::{Scenario, SolveError};

/// Free legs a chain counts before it stops counting (its state then means "at least this
/// many"): the tables grow with it, and where few coalitions have several members the budget
/// 2·(V − M) is small.
pub const FREE_LEG_CAP: usize = 3;

/// What the prompt relaxations proved, seconds; `None` where not computed: the prompt walks,
/// the prompt routes and the prize walks (module `prizes`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PromptBounds {
    pub walks: Option<f64>,
    pub routes: Option<f64>,
    pub prizes: Option<f64>,
}

/// UAV k's least chains of q arrivals with f free legs (f saturating at [`FREE_LEG_CAP`]),
/// `[f][q − 1]`, grown while at or below `limit` (as [`super::walks::walk_times`]).
fn prompt_walk_times(tables: &FiniteLegs, k: usize, m: usize, limit: f64) -> Vec<Vec<f64>> {
    let (legs, prompt) = (tables.legs, tables.prompt);
    let n = legs.states();
    let cap = FREE_LEG_CAP;
    let width = m * n;
    // One step's two least values per (free legs, location, state) whose previous stops
    // differ, by `[f·M·S + j·S + b]`.
    let empty = [(f64::INFINITY, m); 2];
    let mut current = vec![empty; (cap + 1) * width];
    let mut next = current.clone();
    for j in 0..m {
        for b in 0..n {
            offer(&mut current[j * n + b], prompt.first_time(k, j, b), m);
            offer(&mut current[width + j * n + b], legs.first_time(k, j, b), m);
        }
    }
    let mut times = vec![Vec::with_capacity(m); cap + 1];
    for step in 0..m {
        let mut any = false;
        for (f, chains) in current.chunks(width).enumerate() {
            let least = chains.iter().map(|c| c[0].0).fold(f64::INFINITY, f64::min);
            any |= least <= limit;
            times[f].push(least);
        }
        if step + 1 == m || !any {
            break;
        }
        next.fill(empty);
        for (index, chains) in current.iter().enumerate() {
            let (f, v) = (index / width, index % width);
            let (a, from) = (v / n, v % n);
            let free = (f + 1).min(cap);
            for b in (0..m).filter(|&b| b != a) {
                let value = not_from(chains, b);
                if !value.is_finite() || value > limit {
                    continue;
                }
                // The prompt legs keep the free legs' count, the others spend one; only the
                // states a leg lands in (+∞ is never below a chain), each cell offered one leg
                // of each kind, the prompt one first.
                for (cells, free_leg) in [(f * width + b * n, false), (free * width + b * n, true)]
                {
                    let (states, times) = tables.from(a, from, b, free_leg);
                    for (&to, &leg) in states.iter().zip(times) {
                        offer(&mut next[cells + usize::from(to)], value + leg, a);
                    }
                }
            }
        }
        std::mem::swap(&mut current, &mut next);
    }
    times
}

/// The most arrivals a UAV whose chains are `w` (`[f][q − 1]`) makes by `t` with at most `f`
/// free legs: the least chain of q arrivals over f′ ≤ f, made nondecreasing in q (a chain's
/// arrivals come in increasing time, so its q-th is at least every shorter chain's least), so
/// that the count is a prefix.
fn stops_within(w: &[Vec<f64>], f: usize, t: f64) -> usize {
    let longest = w.iter().map(Vec::len).max().unwrap_or(0);
    let mut floor = f64::NEG_INFINITY;
    let mut stops = 0;
    for q in 0..longest {
        let least = w[..=f]
            .iter()
            .filter_map(|chains| chains.get(q))
            .copied()
            .fold(f64::INFINITY, f64::min);
        floor = floor.max(least);
        if floor > t {
            break;
        }
        stops = q + 1;
    }
    stops
}

/// Whether UAVs whose chains are `walks` (`[k][f][q − 1]`) can make `members` stops by `t`
/// with at most 2·(stops − M) free legs in all (parent module docs).
fn walks_pass(walks: &[Vec<Vec<f64>>], t: f64, members: usize, m: usize) -> bool {
    let cap = FREE_LEG_CAP;
    let total = cap * walks.len();
    // best[F]: the most stops with F free legs at most in all.
    let mut best = vec![0usize; total + 1];
    for w in walks {
        let stops: Vec<usize> = (0..=cap).map(|f| stops_within(w, f, t)).collect();
        let mut next = vec![0usize; total + 1];
        for (budget, slot) in next.iter_mut().enumerate() {
            for (f, &q) in stops.iter().enumerate().take(budget.min(cap) + 1) {
                *slot = (*slot).max(best[budget - f] + q);
            }
        }
        best = next;
    }
    best.iter()
        .enumerate()
        .any(|(free, &stops)| stops >= members && free + 2 * m <= 2 * stops)
}

/// Both prompt relaxations, for a scenario with full knowledge; `limit` a real (prompt)
/// mission's time, which a bound above it contradicts (an error).
pub(crate) fn prompt_bounds(
    scenario: &Scenario,
    legs: &LegBounds,
    prompt: &PromptLegs,
    limit: f64,
) -> Result<PromptBounds, SolveError> {
    let m = scenario.locations.len();
    let Some(needed) = (0..m)
        .map(|j| members_needed(scenario, j))
        .collect::<Option<Vec<usize>>>()
    else {
        return Ok(PromptBounds {
            walks: None,
            routes: None,
            prizes: None,
        });
    };
    // Stops and states are held as u16 (far above the locations the walks run for).
    let Some(tables) = FiniteLegs::new(legs, prompt, m) else {
        return Ok(PromptBounds {
            walks: None,
            routes: None,
            prizes: None,
        });
    };
    let members: usize = needed.iter().sum();
    let walks: Vec<Vec<Vec<f64>>> = (0..scenario.uavs.len())
        .map(|k| prompt_walk_times(&tables, k, m, limit))
        .collect();
    let mut candidates: Vec<f64> = walks
        .iter()
        .flatten()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    candidates.sort_by(f64::total_cmp);
    candidates.dedup();
    // Monotone in t: more stops only help.
    let walk = candidates
        .iter()
        .copied()
        .find(|&t| walks_pass(&walks, t, members, m))
        .map(shaded);
    match walk {
        Some(value) if value > limit => {
            return Err(contradiction(format!(
                "the prompt walks bound {value} s exceeds a real mission's {limit} s"
            )))
        }
        // A real mission's own stops and spendings pass at its time.
        None if limit.is_finite() => {
            return Err(contradiction(format!(
                "no prompt walks pass up to a real mission's {limit} s"
            )))
        }
        _ => {}
    }
    let routes = match prompt_routes(scenario, legs, prompt) {
        Some(Some(value)) => Some(shaded(value)),
        // A real mission's own member sets give every location what it requires.
        Some(None) if limit.is_finite() => {
            return Err(contradiction(format!(
                "the prompt routes find no member sets that give every location what it requires on finite chains, yet a real mission of {limit} s exists"
            )))
        }
        _ => None,
    };
    if let Some(value) = routes.filter(|&v| v > limit) {
        return Err(contradiction(format!(
            "the prompt routes bound {value} s exceeds a real mission's {limit} s"
        )));
    }
    let prizes = match walk {
        Some(start) => prize_walks(&tables, scenario.uavs.len(), &needed, start, limit)?,
        None => None,
    };
    if let Some(value) = prizes.filter(|&v| v > limit) {
        return Err(contradiction(format!(
            "the prize walks bound {value} s exceeds a real mission's {limit} s"
        )));
    }
    Ok(PromptBounds {
        walks: walk,
        routes,
        prizes,
    })
}

#[cfg(test)]
mod tests {
    use super::super::cases::{binding_capacities, scenario};
    use super::*;
    use crate::{Ocfa, Oracle, OracleOptions, Ptcfa};
    use uav_coalitions::legs::HeadingIntervals;
    use uav_coalitions::{generate, GeneratorSettings, Objective, SolveContext, Solver};

    /// The prompt parts at most plain enumeration's optimum and every online rule's mission,
    /// where coalitions of several members are forced (every leg free), mixed, or as generated.
    #[test]
    fn prompt_parts_are_at_most_the_optimum_and_every_rule_with_shared_coalitions() {
        let mut cases = vec![
            // Every location needs both UAVs: all six legs go into two-member coalitions.
            scenario(
                &[
                    (200.0, 200.0, 0.3, &[1, 1, 1]),
                    (800.0, 300.0, 2.0, &[1, 1, 1]),
                ],
                &[
                    (300.0, 700.0, &[2, 0, 0]),
                    (600.0, 500.0, &[0, 2, 0]),
                    (450.0, 250.0, &[0, 0, 2]),
                ],
            ),
            // Mixed: some locations need two members, some one; a location dead ahead of a UAV
            // and one dead behind another.
            scenario(
                &[
                    (200.0, 500.0, 0.0, &[2, 1]),
                    (800.0, 500.0, 0.0, &[1, 2]),
                    (500.0, 800.0, 4.0, &[1, 2]),
                ],
                &[
                    (400.0, 500.0, &[3, 0]),
                    (650.0, 500.0, &[0, 1]),
                    (300.0, 300.0, &[1, 1]),
                    (700.0, 750.0, &[0, 3]),
                ],
            ),
            binding_capacities(),
        ];
        for (uavs, locations, seeds) in [(2, 5, 1..=4), (3, 4, 1..=3)] {
            let settings = GeneratorSettings {
                requirement_max: 3,
                capacity_max: Some(3),
                ..GeneratorSettings::new(uavs, locations).unwrap()
            };
            cases.extend(seeds.map(|seed| generate(&settings, seed).unwrap()));
        }
        let mut binding = 0;
        for (index, s) in cases.iter().enumerate() {
            let legs = LegBounds::new(s, HeadingIntervals::new(16).unwrap()).unwrap();
            let prompt = PromptLegs::new(s, &legs).unwrap();
            let context = SolveContext::new(Objective::MissionTime);
            let mut missions = vec![
                Ptcfa.solve(s, &context).unwrap().mission_time,
                Ocfa.solve(s, &context).unwrap().mission_time,
            ];
            let plain = Oracle::new(OracleOptions {
                prune: false,
                ..OracleOptions::default()
            })
            .unwrap()
            .search(s, Objective::MissionTime, None)
            .unwrap();
            assert!(plain.finished, "case {index}");
            missions.push(plain.value);
            let least = missions.iter().copied().fold(f64::INFINITY, f64::min);
            let found = prompt_bounds(s, &legs, &prompt, f64::INFINITY).unwrap();
            // A complete mission's own stops and spendings pass, so the walks find a time.
            assert!(found.walks.is_some(), "case {index}");
            assert!(found.prizes.is_some(), "case {index}");
            for value in [found.walks, found.routes, found.prizes]
                .into_iter()
                .flatten()
            {
                assert!(value <= least, "case {index}: {value} > {missions:?}");
            }
            let walks = super::super::route_bounds(s, &legs, f64::INFINITY)
                .unwrap()
                .unwrap();
            // Its legs are the routes' legs or prompt ones at least as long, on the same
            // capacities.
            let (routes, exact) = (found.routes.unwrap(), walks.routes.unwrap());
            assert!(routes >= exact, "case {index}: {routes} < {exact}");
            if found.walks.is_some_and(|v| v > walks.walks)
                || found.routes.zip(walks.routes).is_some_and(|(p, r)| p > r)
            {
                binding += 1;
            }
        }
        // Not a proof of anything: the parts must say more than the waiting ones somewhere.
        assert!(binding >= 1, "{binding}");
    }

    #[test]
    fn stops_count_chains_with_any_number_of_free_legs() {
        // One arrival with no free leg at 10 s; two with two free legs at 20 s; three with
        // three (the cap) at 30 s.
        let inf = f64::INFINITY;
        let w = vec![
            vec![10.0, inf, inf],
            vec![inf, inf, inf],
            vec![inf, 20.0, inf],
            vec![inf, inf, 30.0],
        ];
        assert_eq!(stops_within(&w, 0, 25.0), 1);
        assert_eq!(stops_within(&w, 1, 25.0), 1);
        assert_eq!(stops_within(&w, 2, 25.0), 2);
        assert_eq!(stops_within(&w, 3, 25.0), 2);
        assert_eq!(stops_within(&w, 3, 30.0), 3);
        assert_eq!(stops_within(&w, 3, 5.0), 0);
    }
}
