//! One module per group of subcommands.

pub mod bench;
pub mod introspect;
pub mod reproduce;
pub mod robot;
pub mod robustness;
pub mod locomotion;
pub mod sim;
pub mod strategy;
pub mod sweep;

use crate::CliError;

/// Prints `value` as one line of JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    let text = serde_json::to_string(value).map_err(|e| CliError::Run(format!("serialising JSON: {e}")))?;
    outln!("{text}");
    Ok(())
}

/// The settings document of `--config FILE` (none: the command's defaults), checked; the sections a
/// command reading only `used` leaves alone are named on standard error.
pub fn load_settings(path: Option<&std::path::Path>, command: &str, used: &[&str]) -> Result<quadgait_harness::Settings, CliError> {
    let Some(path) = path else {
        return Ok(quadgait_harness::Settings::default());
    };
    let settings = quadgait_harness::Settings::load(path).map_err(|e| CliError::Input(format!("--config {e}")))?;
    if let Some(note) = settings.unused_note(command, used) {
        eprintln!("{note}");
    }
    Ok(settings)
}

/// A settings error as the CLI reports it: bad input, naming --config.
pub fn settings_error(e: quadgait_harness::SettingsError) -> CliError {
    CliError::Input(format!("--config {e}"))
}

/// Refuses, before any work, an output folder that cannot be made: one whose path passes through a file.
/// Creates nothing, so a later input error leaves no empty folder behind.
pub fn check_output_dir(argument: &str, path: &std::path::Path) -> Result<(), CliError> {
    match path.ancestors().find(|a| !a.as_os_str().is_empty() && a.exists()) {
        Some(existing) if !existing.is_dir() => {
            Err(CliError::Input(format!("{argument}: {}: {} is a file, not a folder", path.display(), existing.display())))
        }
        _ => Ok(()),
    }
}

/// Refuses, before any work, an output file that cannot be written: its folder is missing or is a file,
/// or the path is a folder. Creates nothing.
pub fn check_output_file(argument: &str, path: &std::path::Path) -> Result<(), CliError> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let reason = if path.is_dir() {
        Some("is a folder".to_string())
    } else if !parent.is_dir() {
        Some(format!("folder {} does not exist", parent.display()))
    } else {
        None
    };
    reason.map_or(Ok(()), |r| Err(CliError::Input(format!("{argument}: {}: {r}", path.display()))))
}
