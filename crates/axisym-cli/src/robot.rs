//! `--robot R`: a preset name, else the path of a robot file.

use anyhow::{anyhow, Context, Result};
use axisym::{presets, robot_file, Manipulator};
use std::io::ErrorKind;

/// The preset names, comma-separated, for messages.
pub fn preset_list() -> String {
    presets::names().collect::<Vec<_>>().join(", ")
}

/// Resolves `--robot R`. A preset name wins over a file of the same name
/// (write `./NAME` for the file). Errors name the file and, for a file that
/// does not parse or describes no valid manipulator, the line, column and
/// field.
pub fn resolve(r: &str) -> Result<Manipulator> {
    if let Some(spec) = presets::spec(r) {
        return Manipulator::new(spec).with_context(|| format!("preset `{r}` is not valid"));
    }
    let text = match std::fs::read_to_string(r) {
        Ok(text) => text,
        Err(e) if e.kind() == ErrorKind::NotFound => {
            return Err(anyhow!(
                "`{r}` is neither a preset nor a robot file (no such file); the presets are: {}",
                preset_list()
            ))
        }
        Err(e) => return Err(anyhow!("cannot read robot file `{r}`: {e}")),
    };
    robot_file::parse(&text).map_err(|e| anyhow!("robot file `{r}`, {e}"))
}
