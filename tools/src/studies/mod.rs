//! The paper's two studies as library code anyone can rerun: the
//! Nth-level hierarchy (Fig. 7) and the sensitivity sweep (Fig. 6).
//!
//! The numerical parts (`hierarchy`, `sweep`, `correlation`, `sampling`,
//! `evaluate`, `maps`) know nothing of files or terminals; `plots` draws
//! PNGs, and `hierarchy_command` (with `hierarchy_fit_command`) / `sweep_command` are the `sma-actuator
//! hierarchy` and `sma-actuator sweep` subcommands (options, printing, CSV,
//! PNG), kept here so that the binary only dispatches to them.

pub mod correlation;
pub mod evaluate;
pub mod hierarchy;
pub mod hierarchy_command;
pub mod hierarchy_fit;
pub mod hierarchy_fit_command;
pub mod law;
pub mod maps;
pub mod plots;
pub mod sampling;
pub mod sweep;
pub mod sweep_command;

pub mod files;

pub use evaluate::{evaluate, Evaluation, Peaks, Status, OVERHEAT_LIMIT};
pub use hierarchy::{HierarchyRow, HierarchyStudy};
pub use hierarchy_command::{run_hierarchy_command, HierarchyArgs};
pub use law::LawOption;
pub use sweep::{SweepConfig, SweepSample, FACTORS};
pub use sweep_command::{run_sweep_command, SweepArgs};
