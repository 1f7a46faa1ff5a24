//! `simulate --fmu`: the actuator through its packaged `.fmu`, loaded and
//! driven the way any FMI 2.0 importer does it: unzip the linux64 binary,
//! dlopen it, instantiate with the archive's GUID, set parameters, initialize,
//! then fmi2SetReal / fmi2DoStep / fmi2GetReal at each communication point.

use crate::plant::{Plant, Res};
use fmi2_importer::{self as importer, Instance, Options, Status};
use sma_actuator::fmi2::variables::VARIABLES;
use sma_actuator::fmi2::GUID;
use sma_actuator_tools::package;
use sma_model::params::{Field, PARAMETERS};
use sma_model::{Inputs, Outputs, Parameters};
use std::path::{Path, PathBuf};

/// The value reference of a variable of this interface.
fn vr(name: &str) -> Res<u32> {
    VARIABLES
        .iter()
        .find(|v| v.name == name)
        .map(|v| v.value_reference)
        .ok_or_else(|| format!("the FMU has no variable `{name}`").into())
}

/// A folder removed (with its content) on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> Res<Self> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let dir =
            std::env::temp_dir().join(format!("sma-actuator-fmu-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(dir.join("resources"))?;
        Ok(Self(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// One FMU instance being stepped. Field order is drop order: the instance
/// is freed before the extracted files go.
pub struct Fmu {
    instance: Instance<'static>,
    time: f64,
    input_vrs: Vec<u32>,
    output_vrs: Vec<u32>,
    source: PathBuf,
    _dir: TempDir,
}

impl Fmu {
    /// Extracts and loads the `.fmu`, instantiates it, sets `params` (and the
    /// tolerance) and initializes it at t = 0.
    pub fn load(fmu: &Path, params: &Parameters, rtol: f64, limit_action: i32) -> Res<Self> {
        check_guid(fmu)?;
        let dir = TempDir::new()?;
        let so = package::extract_binary(fmu, &dir.0)?;
        // The library stays loaded for the life of the process (leaked), as
        // importers usually keep a dlopen'ed FMU: it lets the instance hold
        // a 'static borrow of it.
        let lib: &'static importer::Fmu = Box::leak(Box::new(importer::Fmu::load(&so)?));
        let uri = format!("file://{}", dir.0.join("resources").display());
        let options = Options {
            resource_location: Some(&uri),
            ..Options::co_simulation("sma-actuator", GUID)
        };
        let instance = lib.instantiate_with(&options).map_err(|log| {
            let text: Vec<String> = log.iter().map(|m| m.text()).collect();
            format!("fmi2Instantiate returned NULL: {}", text.join("; "))
        })?;
        let mut plant = Self {
            instance,
            time: 0.0,
            input_vrs: Inputs::NAMES.iter().map(|n| vr(n)).collect::<Res<_>>()?,
            output_vrs: Outputs::NAMES.iter().map(|n| vr(n)).collect::<Res<_>>()?,
            source: fmu.to_path_buf(),
            _dir: dir,
        };
        plant.initialize(params, rtol, limit_action)?;
        Ok(plant)
    }

    /// Parameters in the instantiated state; the ambient temperature, an
    /// input of the FMU whose value at initialization is the initial wire
    /// temperature, in initialization mode; then on to t = 0.
    fn initialize(&mut self, params: &Parameters, rtol: f64, limit_action: i32) -> Res<()> {
        let reals = params.reals();
        let (inputs, parameters): (Vec<_>, Vec<_>) = reals
            .iter()
            .partition(|(name, _)| *name == "ambient_temperature");
        self.set_reals(&parameters)?;
        // Every count of the parameter table (branches, levels, the law,
        // the convection model, the pack), by its FMU name.
        for spec in PARAMETERS {
            if let Field::Count { get, .. } = spec.field {
                let value = i32::try_from(get(params))?;
                let status = self.instance.set_integer(&[vr(spec.name)?], &[value]);
                self.check(status, &format!("fmi2SetInteger({})", spec.name))?;
            }
        }
        let status = self
            .instance
            .set_integer(&[vr("limit_action")?], &[limit_action]);
        self.check(status, "fmi2SetInteger(limit_action)")?;
        self.set_reals(&[&("relative_tolerance", rtol)])?;
        let status = self.instance.setup_experiment(None, 0.0, None);
        self.check(status, "fmi2SetupExperiment")?;
        let status = self.instance.enter_initialization_mode();
        self.check(status, "fmi2EnterInitializationMode")?;
        self.set_reals(&inputs)?;
        let status = self.instance.exit_initialization_mode();
        self.check(status, "fmi2ExitInitializationMode")
    }

    /// fmi2SetReal of named values, one at a time so an error names it.
    fn set_reals(&mut self, values: &[&(&str, f64)]) -> Res<()> {
        for (name, value) in values {
            let status = self.instance.set_real(&[vr(name)?], &[*value]);
            self.check(status, &format!("fmi2SetReal({name})"))?;
        }
        Ok(())
    }

    /// OK and Warning go on; anything else is an error with the FMU's last
    /// log message.
    fn check(&self, status: Status, call: &str) -> Res<()> {
        match status {
            Status::Ok | Status::Warning => Ok(()),
            other => Err(format!(
                "{call} returned {other:?} at t = {} s: {}",
                self.time,
                self.instance.last_message().unwrap_or_default()
            )
            .into()),
        }
    }
}

/// The archive's GUID must be the one this program's variable table has,
/// or the value references below would not mean the same variables.
fn check_guid(fmu: &Path) -> Res<()> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let xml = package::read_entry(file, "modelDescription.xml")?;
    let xml = String::from_utf8_lossy(&xml);
    let guid = xml
        .split_once("guid=\"")
        .and_then(|(_, rest)| rest.split_once('"'))
        .map(|(g, _)| g)
        .ok_or("modelDescription.xml has no guid attribute")?;
    if guid != GUID {
        return Err(format!(
            "{} has GUID {guid}, this program expects {GUID}: package it again",
            fmu.display()
        )
        .into());
    }
    Ok(())
}

impl Plant for Fmu {
    fn set_inputs(&mut self, i: Inputs) -> Res<()> {
        let status = self.instance.set_real(&self.input_vrs, &i.values());
        self.check(status, "fmi2SetReal(the inputs)")
    }

    fn advance_to(&mut self, t: f64) -> Res<()> {
        let status = self.instance.do_step(self.time, t - self.time, true);
        self.check(status, "fmi2DoStep")?;
        self.time = t;
        Ok(())
    }

    fn outputs(&mut self) -> Res<Outputs> {
        let v = self
            .instance
            .get_real(&self.output_vrs)
            .map_err(|s| format!("fmi2GetReal returned {s:?}"))?;
        let v = v
            .try_into()
            .map_err(|_| "fmi2GetReal returned another number of values".to_string())?;
        Ok(Outputs::from_values(v))
    }

    fn describe(&self) -> String {
        format!(
            "FMU {} (fmi2DoStep at every communication point)",
            self.source.display()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_models_inputs_are_the_fmus_inputs_in_order() {
        let fmu: Vec<&str> = VARIABLES
            .iter()
            .filter(|v| v.causality == "input")
            .map(|v| v.name)
            .collect();
        assert_eq!(fmu, Inputs::NAMES);
    }
}
