//! Text mutations for fuzzing the readers (the scenario reader here, the manifest parser in
//! `experiments/tests/manifest_fuzz.rs`, which includes this file by path).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Replacements that probe the reader's limits: extremes, wrong types, nesting.
pub const PROBES: &[&str] = &[
    "-1",
    "0",
    "1e309",
    "-1e309",
    "NaN",
    "null",
    "4294967296",
    "18446744073709551616",
    "1e-320",
    "\"x\"",
    "[]",
    "{}",
    "[[[[[[[[",
    "-0",
    "1000001",
    "true",
    "1e7",
    "10000001",
    "\u{feff}",
    "inf",
    "nan",
    "-inf",
    "9223372036854775807",
    "[1, \"a\"]",
    "{ x = 1 }",
    "\"\"\"",
    "'",
];

#[derive(Debug, Clone)]
pub enum Mutation {
    Delete {
        at: usize,
        len: usize,
    },
    Insert {
        at: usize,
        text: String,
    },
    /// Replace the `nth` number in the file with a probe.
    Probe {
        nth: usize,
        probe: usize,
    },
    Truncate {
        at: usize,
    },
    Duplicate {
        at: usize,
        len: usize,
    },
}

pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1..20usize).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), "[ -~]{1,8}").prop_map(|(at, text)| Mutation::Insert { at, text }),
        (any::<usize>(), 0..PROBES.len()).prop_map(|(nth, probe)| Mutation::Probe { nth, probe }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        (any::<usize>(), 1..200usize).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
    ]
}

/// The byte offset nearest `at` (modulo the length) that is a character boundary.
fn boundary(text: &str, at: usize) -> usize {
    let mut i = at % (text.len() + 1);
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

pub fn apply(text: &mut String, m: &Mutation) {
    match m {
        Mutation::Delete { at, len } => {
            let start = boundary(text, *at);
            let end = boundary(text, (start + len).min(text.len()));
            text.replace_range(start..end.max(start), "");
        }
        Mutation::Insert { at, text: inserted } => {
            let at = boundary(text, *at);
            text.insert_str(at, inserted);
        }
        Mutation::Probe { nth, probe } => {
            let numbers: Vec<(usize, usize)> = number_spans(text);
            if !numbers.is_empty() {
                let (start, end) = numbers[nth % numbers.len()];
                text.replace_range(start..end, PROBES[*probe]);
            }
        }
        Mutation::Truncate { at } => {
            let at = boundary(text, *at);
            text.truncate(at);
        }
        Mutation::Duplicate { at, len } => {
            let start = boundary(text, *at);
            let end = boundary(text, (start + len).min(text.len()));
            let copy = text[start..end.max(start)].to_string();
            text.insert_str(start, &copy);
        }
    }
}

/// Byte spans of the JSON numbers in `text`.
pub fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i] == b'-' || bytes[i].is_ascii_digit();
        if starts && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || b".eE+-".contains(&bytes[i])) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// A proptest configuration of `cases` cases that keeps no failure files.
pub fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

/// Feed `cases` texts made by `text_of` from `strategy` to `check`, counting the cases run and
/// those `accepts` takes; the tally is printed (`--nocapture`) and the count asserted.
pub fn long_run<S: Strategy>(
    cases: u32,
    strategy: S,
    text_of: impl Fn(S::Value) -> String,
    accepts: impl Fn(&str) -> bool,
    check: impl Fn(&str) -> Result<(), TestCaseError>,
) -> (usize, usize) {
    let (ran, accepted) = (AtomicUsize::new(0), AtomicUsize::new(0));
    TestRunner::new(config(cases))
        .run(&strategy, |value| {
            let text = text_of(value);
            ran.fetch_add(1, Ordering::Relaxed);
            if accepts(&text) {
                accepted.fetch_add(1, Ordering::Relaxed);
            }
            check(&text)
        })
        .unwrap();
    let tally = (ran.into_inner(), accepted.into_inner());
    eprintln!(
        "{} cases, {} accepted, {} refused with a typed error",
        tally.0,
        tally.1,
        tally.0 - tally.1
    );
    assert!(tally.0 >= cases as usize);
    tally
}
