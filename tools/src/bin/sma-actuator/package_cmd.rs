//! `sma-actuator package`: gathers the parts of the `.fmu` and zips them.

use clap::Args;
use sma_actuator::fmi2::{variables::VARIABLES, GUID, MODEL_DESCRIPTION_XML};
use sma_actuator_tools::package::{self, Contents};
use std::error::Error;
use std::path::{Path, PathBuf};

/// The cdylib cargo builds for the crate.
const CDYLIB: &str = "libsma_actuator.so";

/// Options of `package`.
#[derive(Args, Debug)]
pub struct PackageArgs {
    /// Where to write the archive.
    #[arg(
        long,
        value_name = "PATH",
        default_value = "target/fmu/SmaBipennateActuator.fmu"
    )]
    pub out: PathBuf,
    /// The FMU shared library [default: libsma_actuator.so next to this
    /// executable, i.e. in the same target/release or target/debug].
    #[arg(long, value_name = "PATH")]
    pub so: Option<PathBuf>,
    /// Modelling notes for documentation/index.html: an HTML fragment, or
    /// Markdown if the name ends in .md [default: docs/modelling.html, else
    /// docs/modelling.md; a placeholder pointing to the README if neither].
    #[arg(long, value_name = "PATH")]
    pub modelling: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: &PackageArgs) -> Result<(), Box<dyn Error>> {
    let so = match &args.so {
        Some(p) => p.clone(),
        None => beside_executable()?,
    };
    let binary = std::fs::read(&so).map_err(|e| {
        format!(
            "cannot read the FMU library {}: {e} (run `cargo build --release` first, or pass --so)",
            so.display()
        )
    })?;
    let modelling = read_modelling(args.modelling.as_deref())?;
    let documentation = package::documentation_html(VARIABLES, GUID, modelling.as_deref());
    package::write_fmu(
        &args.out,
        &Contents {
            model_description: MODEL_DESCRIPTION_XML,
            binary: &binary,
            documentation: &documentation,
        },
    )?;
    println!(
        "wrote {} ({} from {}, {} variables, GUID {GUID})",
        args.out.display(),
        package::binary_entry(),
        so.display(),
        VARIABLES.len()
    );
    Ok(())
}

/// `libsma_actuator.so` in the folder of the running executable: cargo puts
/// the bin and the cdylib of one profile side by side.
fn beside_executable() -> Result<PathBuf, Box<dyn Error>> {
    let exe = std::env::current_exe()?;
    let dir = exe.parent().ok_or("the executable has no folder")?;
    Ok(dir.join(CDYLIB))
}

/// Where the modelling notes are looked for when `--modelling` is not given.
const MODELLING: [&str; 2] = ["docs/modelling.html", "docs/modelling.md"];

/// The modelling notes as HTML, or `None` (with a note) when there are none.
/// A path given explicitly must exist.
fn read_modelling(given: Option<&Path>) -> Result<Option<String>, Box<dyn Error>> {
    let path = match given {
        Some(p) => p.to_path_buf(),
        None => match MODELLING.iter().map(PathBuf::from).find(|p| p.exists()) {
            Some(p) => p,
            None => {
                eprintln!(
                    "note: neither {} found; documentation/index.html gets a placeholder",
                    MODELLING.join(" nor ")
                );
                return Ok(None);
            }
        },
    };
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read the modelling notes {}: {e}", path.display()))?;
    let markdown = path.extension().is_some_and(|e| e == "md");
    Ok(Some(if markdown {
        package::markdown_fragment(&text)
    } else {
        text
    }))
}
