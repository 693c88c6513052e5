//! `[[chart]]` blocks from a file of their own (`uavc plot --style`), laid over a stored
//! experiment's charts: a block whose `name` is one of the manifest's charts replaces the keys it
//! gives and keeps the others; a block with a new name adds a chart (and then needs `x`, `y`
//! and `series`). Every block is checked as a manifest's chart is, errors pointing into the file.
//!
//! ```toml
//! [[chart]]
//! name = "fig13_mission_time"
//! width = "8.5cm"
//! height = "5cm"
//! legend = "lower-right"
//! ```

use super::checks::check_chart;
use super::raw::Context;
use super::{ChartSpec, Experiment, ManifestError};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ChartFile {
    #[serde(default)]
    chart: Vec<Spanned<toml::Table>>,
}

/// The key a serde message names ("unknown field `widht`", "missing field `x`", "… in
/// `width`"), as `chart.KEY`.
fn named_key(message: &str) -> String {
    let named = if message.starts_with("unknown field") || message.starts_with("missing field") {
        message.split('`').nth(1)
    } else {
        message
            .rsplit_once(" in `")
            .and_then(|(_, rest)| rest.split('`').next())
    };
    named.map_or_else(|| "chart".to_string(), |k| format!("chart.{k}"))
}

/// Lay the `[[chart]]` blocks of `text` (the file `file`) over `experiment`'s charts; returns
/// the names of the charts they set, in file order.
pub fn override_charts(
    experiment: &mut Experiment,
    file: &str,
    text: &str,
) -> Result<Vec<String>, ManifestError> {
    let cx = Context { file, text };
    let raw: ChartFile = toml::from_str(text).map_err(|e| {
        let message = e.message().to_string();
        let key = if message.contains("unknown field") {
            message.split('`').nth(1).unwrap_or("chart").to_string()
        } else {
            "chart".to_string()
        };
        cx.error(e.span().unwrap_or(0..0), &key, message)
    })?;
    if raw.chart.is_empty() {
        return Err(cx.error(0..0, "chart", "the file has no [[chart]] block"));
    }
    // The manifest's own chart tables as written, so that a block changes only what it gives.
    let stored: toml::Table = toml::from_str(&experiment.source).unwrap_or_default();
    let written: Vec<toml::Table> = stored
        .get("chart")
        .and_then(toml::Value::as_array)
        .map(|blocks| {
            blocks
                .iter()
                .filter_map(|b| b.as_table().cloned())
                .collect()
        })
        .unwrap_or_default();
    let mut names = Vec::new();
    for block in &raw.chart {
        let span = block.span();
        let Some(name) = block.get_ref().get("name").and_then(toml::Value::as_str) else {
            return Err(cx.error(span, "chart.name", "is missing: it names the chart to set"));
        };
        let mut merged = written
            .iter()
            .find(|b| b.get("name").and_then(toml::Value::as_str) == Some(name))
            .cloned()
            .unwrap_or_default();
        for (key, value) in block.get_ref() {
            merged.insert(key.clone(), value.clone());
        }
        let spec: ChartSpec = toml::Value::Table(merged).try_into().map_err(|e| {
            let message = e.to_string().trim().replace('\n', " ");
            cx.error(span.clone(), &named_key(&message), message)
        })?;
        let spec = check_chart(&cx, span.clone(), &spec, experiment)?;
        match experiment.charts.iter_mut().find(|c| c.name == spec.name) {
            Some(existing) => *existing = spec,
            None => experiment.charts.push(spec),
        }
        names.push(name.to_string());
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::parse;
    use std::sync::Arc;
    use uav_coalitions_solvers::Registry;

    const MANIFEST: &str = r#"
name = "small"
repetitions = 2
solvers = ["ptcfa", "ocfa"]
[sweep]
uavs = [3, 4]
[[chart]]
name = "small_mission"
title = "Mission time"
x = "uavs"
y = "mission_time"
series = "solver"
"#;

    fn experiment() -> Experiment {
        parse("small.toml", MANIFEST, &Arc::new(Registry::builtin())).unwrap()
    }

    #[test]
    fn a_block_changes_only_what_it_gives() {
        let mut e = experiment();
        let text =
            "[[chart]]\nname = \"small_mission\"\nwidth = \"12cm\"\nlegend = \"lower-left\"\n";
        let names = override_charts(&mut e, "style.toml", text).unwrap();
        assert_eq!(names, vec!["small_mission"]);
        let chart = &e.charts[0];
        assert_eq!(chart.width.unwrap().cm, 12.0);
        assert_eq!(chart.title, "Mission time", "kept from the manifest");
        assert_eq!(chart.y, "mission_time");
    }

    #[test]
    fn a_new_name_adds_a_chart_that_must_be_whole() {
        let mut e = experiment();
        let text = "[[chart]]\nname = \"small_compute\"\nx = \"uavs\"\ny = \"compute_ms\"\nseries = \"solver\"\nlog_y = true\n";
        override_charts(&mut e, "style.toml", text).unwrap();
        assert_eq!(e.charts.len(), 2);
        let err = override_charts(
            &mut e,
            "style.toml",
            "[[chart]]\nname = \"other\"\ny = \"compute_ms\"\n",
        )
        .unwrap_err();
        assert_eq!(err.key, "chart.x", "{err}");
    }

    #[test]
    fn bad_blocks_name_their_key_and_line() {
        let mut e = experiment();
        let cases = [
            (
                "[[chart]]\nname = \"small_mission\"\nwidth = \"12\"\n",
                "chart.width",
            ),
            (
                "[[chart]]\nname = \"small_mission\"\nlegend = \"inside\"\n",
                "chart.legend",
            ),
            (
                "[[chart]]\nname = \"small_mission\"\nfont_size = 100\n",
                "chart.font_size",
            ),
            (
                "[[chart]]\nname = \"small_mission\"\ny_range = [5, 1]\n",
                "chart.y_range",
            ),
            (
                "[[chart]]\nname = \"small_mission\"\ny = \"speed\"\n",
                "chart.y",
            ),
            (
                "[[chart]]\nname = \"small_mission\"\nwidht = \"8cm\"\n",
                "chart.widht",
            ),
            ("[[chart]]\nwidth = \"8cm\"\n", "chart.name"),
            ("title = 3\n", "title"),
            ("", "chart"),
        ];
        for (text, key) in cases {
            let err = override_charts(&mut e, "style.toml", text).unwrap_err();
            assert_eq!(err.key, key, "{text:?}: {err}");
            assert_eq!(err.file, "style.toml");
        }
        let err = override_charts(
            &mut e,
            "style.toml",
            "[[chart]]\nname = \"small_mission\"\nwidth = \"12\"\n",
        )
        .unwrap_err();
        assert!(err.message.contains("no unit"), "{err}");
    }
}
