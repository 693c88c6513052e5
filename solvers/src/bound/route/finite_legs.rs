//! The finite entries of the leg tables the prompt walks and the prize walks extend chains
//! along ([`FiniteLegs`]): most arrival states of a leg are out of its reach (+∞), above all
//! the exact-bearing states of every location but the one it comes from, so both labellings
//! read only the states a leg lands in, in the tables' own order.

use uav_coalitions::legs::{LegBounds, PromptLegs};

/// The leg tables of a [`LegBounds`] and its [`PromptLegs`], both read by the labellings, with
/// the finite legs of each run (from location, from state, to location, prompt or free) kept
/// apart: their arrival states in increasing order and their times.
pub(super) struct FiniteLegs<'a> {
    pub legs: &'a LegBounds,
    pub prompt: &'a PromptLegs,
    locations: usize,
    /// Where run r's entries start in `states` and `times`; one more at the end.
    starts: Vec<usize>,
    states: Vec<u16>,
    times: Vec<f64>,
}

impl<'a> FiniteLegs<'a> {
    /// The finite legs of both tables; stops and states are held as `u16`, so `None` where
    /// there are more of them.
    pub fn new(legs: &'a LegBounds, prompt: &'a PromptLegs, locations: usize) -> Option<Self> {
        let n = legs.states();
        if locations >= usize::from(u16::MAX) || n >= usize::from(u16::MAX) {
            return None;
        }
        let runs = locations * n * locations * 2;
        let (mut starts, mut states, mut times) = (Vec::with_capacity(runs + 1), vec![], vec![]);
        starts.push(0);
        for a in 0..locations {
            for from in 0..n {
                for b in 0..locations {
                    for table in [prompt.leg_times(a, from, b), legs.leg_times(a, from, b)] {
                        for (to, &leg) in table.iter().enumerate() {
                            // No leg lands there: +∞ is never below a label.
                            if leg != f64::INFINITY {
                                states.push(to as u16);
                                times.push(leg);
                            }
                        }
                        starts.push(times.len());
                    }
                }
            }
        }
        Some(FiniteLegs {
            legs,
            prompt,
            locations,
            starts,
            states,
            times,
        })
    }

    /// The finite legs from location `a` in state `from` to location `b`, prompt ones
    /// (`free` false) or free ones: arrival states (increasing) and times.
    pub fn from(&self, a: usize, from: usize, b: usize, free: bool) -> (&[u16], &[f64]) {
        let (m, n) = (self.locations, self.legs.states());
        let run = ((a * n + from) * m + b) * 2 + usize::from(free);
        let range = self.starts[run]..self.starts[run + 1];
        (&self.states[range.clone()], &self.times[range])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use uav_coalitions::legs::HeadingIntervals;
    use uav_coalitions::{generate, GeneratorSettings};

    /// Every finite entry of both tables is kept, in order, and nothing else.
    #[test]
    fn the_finite_legs_are_the_tables_finite_entries_in_order() {
        for (uavs, locations, intervals, seed) in [(2, 4, 4, 1), (3, 6, 16, 2), (1, 1, 8, 3)] {
            let s = generate(&GeneratorSettings::new(uavs, locations).unwrap(), seed).unwrap();
            let legs = LegBounds::new(&s, HeadingIntervals::new(intervals).unwrap()).unwrap();
            let prompt = PromptLegs::new(&s, &legs).unwrap();
            let finite = FiniteLegs::new(&legs, &prompt, locations).unwrap();
            let (mut kept, mut infinite) = (0, 0);
            for a in 0..locations {
                for from in 0..legs.states() {
                    for b in 0..locations {
                        for free in [false, true] {
                            let table = if free {
                                legs.leg_times(a, from, b)
                            } else {
                                prompt.leg_times(a, from, b)
                            };
                            let expected: Vec<(u16, f64)> = table
                                .iter()
                                .enumerate()
                                .filter(|(_, &leg)| leg != f64::INFINITY)
                                .map(|(to, &leg)| (to as u16, leg))
                                .collect();
                            let (states, times) = finite.from(a, from, b, free);
                            let found: Vec<(u16, f64)> =
                                states.iter().copied().zip(times.iter().copied()).collect();
                            assert_eq!(found, expected, "{a} {from} {b} {free}");
                            kept += found.len();
                            infinite += table.len() - found.len();
                        }
                    }
                }
            }
            // Both kinds occur wherever there are legs at all.
            if locations > 1 {
                assert!(kept > 0 && infinite > 0, "{kept} {infinite}");
            }
        }
    }
}
