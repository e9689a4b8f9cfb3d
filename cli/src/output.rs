//! Where a subcommand's output goes: JSON to stdout, or files into `--out DIR`.

use anyhow::{Context as _, Result};
use clap::Args;
use std::path::{Path, PathBuf};

/// The output option every subcommand shares.
#[derive(Args)]
pub struct OutputArgs {
    /// Write the JSON into this directory instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl OutputArgs {
    /// The `--out` directory, if any.
    pub fn dir(&self) -> Option<&Path> {
        self.out.as_deref()
    }
}

/// `value` as pretty JSON: on stdout (with a newline) if there is no `dir`, else into
/// `dir/name`.
pub fn emit(dir: Option<&Path>, name: &str, value: &impl serde::Serialize) -> Result<()> {
    let json = serde_json::to_string_pretty(value).context("writing JSON")?;
    match dir {
        None => {
            use std::io::Write as _;
            let mut stdout = std::io::stdout().lock();
            match writeln!(stdout, "{json}").and_then(|()| stdout.flush()) {
                // A reader that stopped early (`scatter ... | head`) is not an error.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                other => other.context("writing to stdout"),
            }
        }
        Some(dir) => write(dir, name, json),
    }
}

/// Writes `contents` into `dir/name`, making `dir` if it is missing.
pub fn write(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("making {}", dir.display()))?;
    let path = dir.join(name);
    std::fs::write(&path, contents).with_context(|| format!("writing {}", path.display()))
}
