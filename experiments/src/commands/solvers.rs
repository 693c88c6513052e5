//! `uavc solvers`: every registered solver with its kind, description and parameters.

use crate::output::Table;
use clap::Args;
use serde_json::json;
use uav_coalitions_solvers::registry::SolverDescriptor;
use uav_coalitions_solvers::Registry;

#[derive(Args, Debug)]
pub struct SolversArgs {
    /// Print a JSON array, one object per solver.
    #[arg(long)]
    json: bool,
}

/// One solver as JSON: name, kind, description, flags and parameters with defaults and docs.
pub fn describe(d: &SolverDescriptor) -> serde_json::Value {
    let parameters: Vec<serde_json::Value> = d
        .parameters
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "type": p.ty.as_str(),
                "default": d.defaults().get(p.name),
                "doc": p.summary(),
            })
        })
        .collect();
    json!({
        "name": d.name(),
        "kind": d.info.kind.as_str(),
        "description": d.info.description,
        "needs_full_knowledge": d.info.needs_full_knowledge,
        "seeded": d.info.seeded,
        "parameters": parameters,
    })
}

pub fn run(args: SolversArgs, registry: &Registry) -> anyhow::Result<()> {
    if args.json {
        let all: Vec<serde_json::Value> = registry.iter().map(describe).collect();
        outln!("{}", serde_json::to_string_pretty(&all)?);
        return Ok(());
    }
    for d in registry.iter() {
        let mut traits = vec![d.info.kind.as_str()];
        if d.info.needs_full_knowledge {
            traits.push("needs full knowledge");
        }
        if d.info.seeded {
            traits.push("seeded");
        }
        outln!(
            "{} ({}): {}",
            d.name(),
            traits.join(", "),
            d.info.description
        );
        if d.parameters.is_empty() {
            outln!("  no parameters");
            continue;
        }
        let mut table =
            Table::new(&["parameter", "type", "default", "doc"]).left_aligned(&[0, 1, 3]);
        for p in d.parameters {
            let default = match d.defaults().get(p.name) {
                None | Some(serde_json::Value::Null) => "none".to_string(),
                Some(v) => v.to_string(),
            };
            table.row(vec![
                format!("{}.{}", d.name(), p.name),
                p.ty.as_str().to_string(),
                default,
                p.summary().to_string(),
            ]);
        }
        for line in table.render().lines() {
            outln!("  {line}");
        }
    }
    outln!();
    outln!(
        "Set a parameter with --set SOLVER.PARAM=VALUE (VALUE none leaves an optional one \
         without a value), in a manifest's [solver.NAME] table, or sweep it as NAME.PARAM; \
         results store it as the column NAME_PARAM."
    );
    Ok(())
}
