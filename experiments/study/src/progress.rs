//! What a long solve says while it runs ([`SolveProgress`], the `ProgressSink` of `uavc
//! solve`): nothing for the first [`QUIET_FOR`], then the incumbent, the bound where known and
//! the time on stderr, as a line redrawn in place on a terminal and as a line every
//! [`LINE_EVERY`] elsewhere (a batch job's log). It also keeps every improvement, for
//! `--trace`. A run with `traces = true` keeps each unit's improvements through
//! [`recording`] instead.

use std::cell::RefCell;
use std::sync::Mutex;
use std::time::{Duration, Instant};
use uav_coalitions::{Progress, ProgressSink};

/// A solve shorter than this prints nothing while it runs.
pub const QUIET_FOR: Duration = Duration::from_secs(2);
/// How often a line is printed off a terminal.
pub const LINE_EVERY: Duration = Duration::from_secs(5);
/// How often the line is redrawn on a terminal.
const REDRAW_EVERY: Duration = Duration::from_millis(200);

/// One improvement of the incumbent, as `--trace` writes it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TracePoint {
    pub seconds: f64,
    pub evaluations: u64,
    pub best: f64,
    pub bound: Option<f64>,
}

/// The progress sink of one solve.
pub struct SolveProgress {
    solver: String,
    on_terminal: bool,
    state: Mutex<State>,
}

struct State {
    last_print: Option<Instant>,
    printed_in_place: bool,
    trace: Vec<TracePoint>,
}

impl SolveProgress {
    pub fn new(solver: &str) -> Self {
        SolveProgress {
            solver: solver.to_string(),
            on_terminal: std::io::IsTerminal::is_terminal(&std::io::stderr()),
            state: Mutex::new(State {
                last_print: None,
                printed_in_place: false,
                trace: Vec::new(),
            }),
        }
    }

    /// The improvements seen so far, in order.
    pub fn trace(&self) -> Vec<TracePoint> {
        self.state.lock().expect("progress lock").trace.clone()
    }

    /// End the line redrawn in place, if one was drawn.
    pub fn finish(&self) {
        let mut state = self.state.lock().expect("progress lock");
        if state.printed_in_place {
            eprintln!();
            state.printed_in_place = false;
        }
    }

    fn line(&self, update: &Progress) -> String {
        let best = update
            .best
            .map_or("none yet".to_string(), |b| format!("{b:.2}"));
        let bound = update
            .bound
            .map_or(String::new(), |b| format!(", bound {b:.2}"));
        format!(
            "{}: best {best}{bound}, {} evaluations, {:.1} s",
            self.solver,
            update.evaluations,
            update.elapsed.as_secs_f64()
        )
    }
}

impl ProgressSink for SolveProgress {
    fn update(&self, update: &Progress) {
        let mut state = self.state.lock().expect("progress lock");
        if update.improved {
            let tie = |best: f64| state.trace.last().is_some_and(|last| best >= last.best);
            if let Some(best) = update.best.filter(|&b| !tie(b)) {
                state.trace.push(TracePoint {
                    seconds: update.elapsed.as_secs_f64(),
                    evaluations: update.evaluations,
                    best,
                    bound: update.bound,
                });
            }
        }
        if update.elapsed < QUIET_FOR {
            return;
        }
        let every = if self.on_terminal {
            REDRAW_EVERY
        } else {
            LINE_EVERY
        };
        if state.last_print.is_some_and(|t| t.elapsed() < every) {
            return;
        }
        state.last_print = Some(Instant::now());
        let line = self.line(update);
        if self.on_terminal {
            eprint!("\r\x1b[2K{line}");
            state.printed_in_place = true;
        } else {
            eprintln!("{line}");
        }
    }
}

thread_local! {
    /// The improvements of the solve running on this thread, while [`recording`].
    static RECORDED: RefCell<Option<Vec<TracePoint>>> = const { RefCell::new(None) };
}

/// The sink of the runner's solves: it keeps each improvement of the solve running on the
/// calling thread. A solve reports from the thread that called it (no built-in solver spreads
/// one solve over threads), so the units running at once on a pool keep their traces apart.
pub struct TraceRecorder;

/// The one [`TraceRecorder`], to hand to a `SolveContext`.
pub static TRACE_RECORDER: TraceRecorder = TraceRecorder;

impl ProgressSink for TraceRecorder {
    fn update(&self, update: &Progress) {
        let Some(best) = update.best.filter(|_| update.improved) else {
            return;
        };
        RECORDED.with(|recorded| {
            if let Some(trace) = recorded.borrow_mut().as_mut() {
                // A tie with the incumbent (another plan of the same value) is no improvement.
                if trace.last().is_some_and(|last| best >= last.best) {
                    return;
                }
                trace.push(TracePoint {
                    seconds: update.elapsed.as_secs_f64(),
                    evaluations: update.evaluations,
                    best,
                    bound: update.bound,
                });
            }
        });
    }
}

/// Run `solve` with this thread's improvements recorded; its result and the improvements, in
/// order.
/// Nested calls (a solver that runs another unit's work on this thread) keep their traces
/// apart: the outer trace is put back when the inner ends.
pub fn recording<T>(solve: impl FnOnce() -> T) -> (T, Vec<TracePoint>) {
    let outer = RECORDED.with(|recorded| recorded.borrow_mut().replace(Vec::new()));
    let result = solve();
    let trace = RECORDED.with(|recorded| {
        let mut recorded = recorded.borrow_mut();
        let trace = recorded.take().unwrap_or_default();
        *recorded = outer;
        trace
    });
    (result, trace)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn improvements_are_traced_and_the_first_seconds_are_quiet() {
        let sink = SolveProgress::new("alns");
        let at = |s: f64, best: Option<f64>, improved: bool| Progress {
            elapsed: Duration::from_secs_f64(s),
            evaluations: (s * 100.0) as u64,
            best,
            bound: None,
            improved,
        };
        sink.update(&at(0.1, None, false));
        sink.update(&at(0.2, Some(50.0), true));
        sink.update(&at(0.3, Some(50.0), false));
        sink.update(&at(0.4, Some(40.0), true));
        let trace = sink.trace();
        assert_eq!(trace.len(), 2);
        assert_eq!((trace[0].best, trace[1].best), (50.0, 40.0));
        assert!(sink.state.lock().unwrap().last_print.is_none());
        assert_eq!(
            sink.line(&at(3.0, Some(40.0), false)),
            "alns: best 40.00, 300 evaluations, 3.0 s"
        );
    }

    #[test]
    fn the_recorder_keeps_each_threads_improvements_apart() {
        let at = |s: f64, best: f64| Progress {
            elapsed: Duration::from_secs_f64(s),
            evaluations: 1,
            best: Some(best),
            bound: None,
            improved: true,
        };
        // Outside `recording` nothing is kept.
        TRACE_RECORDER.update(&at(0.1, 9.0));
        let (sum, trace) = recording(|| {
            TRACE_RECORDER.update(&at(0.2, 50.0));
            TRACE_RECORDER.update(&Progress {
                improved: false,
                ..at(0.3, 50.0)
            });
            let other = std::thread::scope(|scope| {
                scope
                    .spawn(|| recording(|| TRACE_RECORDER.update(&at(0.1, 1.0))))
                    .join()
                    .unwrap()
            });
            assert_eq!(other.1.len(), 1, "the other thread's own");
            // A nested recording on this thread keeps its own and leaves the outer one.
            let nested = recording(|| TRACE_RECORDER.update(&at(0.35, 45.0)));
            assert_eq!(nested.1.len(), 1);
            TRACE_RECORDER.update(&at(0.38, 50.0)); // a tie: no improvement
            TRACE_RECORDER.update(&at(0.4, 40.0));
            2 + 2
        });
        assert_eq!(sum, 4);
        let bests: Vec<f64> = trace.iter().map(|p| p.best).collect();
        assert_eq!(bests, [50.0, 40.0]);
    }
}
