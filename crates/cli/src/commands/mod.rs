//! One module per group of subcommands.

pub mod introspect;
pub mod reproduce;
pub mod robustness;
pub mod locomotion;
pub mod sim;
pub mod strategy;
pub mod sweep;

use crate::CliError;

/// Prints `value` as one line of JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    let text = serde_json::to_string(value).map_err(|e| CliError::Run(format!("serialising JSON: {e}")))?;
    println!("{text}");
    Ok(())
}
