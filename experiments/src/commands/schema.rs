//! `uavc schema`: the JSON Schema of the scenario file.

pub fn run() -> anyhow::Result<()> {
    out!("{}", uav_coalitions::scenario::SCENARIO_SCHEMA);
    Ok(())
}
