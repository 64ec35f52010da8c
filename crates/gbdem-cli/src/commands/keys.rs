//! `gbdem keys`: the material-file key reference ([`gbdem_config::reference`]).

use anyhow::Result;

use crate::cli::KeysArgs;
use crate::exit::input;

/// Run the command.
pub fn run(args: &KeysArgs) -> Result<()> {
    use gbdem_config::reference::{reference_markdown, reference_text};
    if args.markdown {
        print!("{}", reference_markdown());
        return Ok(());
    }
    let text = reference_text(args.filter.as_deref());
    if text.is_empty() {
        return Err(input(format!(
            "no material-file key contains `{}`; `gbdem keys` lists them all",
            args.filter.as_deref().unwrap_or_default()
        )));
    }
    print!("{text}");
    Ok(())
}
