//! `gbdem preset`: print a built-in material file.

use anyhow::Result;

use crate::cli::PresetArgs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &PresetArgs) -> Result<()> {
    match &args.name {
        None => {
            for name in gbdem_config::preset_names() {
                println!("{name}");
            }
            Ok(())
        }
        Some(name) => match gbdem_config::preset(name) {
            Some(text) => {
                print!("{text}");
                Ok(())
            }
            None => Err(input(format!(
                "unknown preset `{name}`; the presets are: {}",
                gbdem_config::preset_names().join(", ")
            ))),
        },
    }
}
