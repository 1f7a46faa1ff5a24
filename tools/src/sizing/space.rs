//! The design space: module designs (wire diameter, length, branches,
//! pennation angle, hierarchy levels) and packs of them (modules, their
//! wiring, the lever ratio).
//!
//! Every module is a Table 1 muscle with its geometry changed; its material
//! is Table 1's whatever the diameter (the paper's NiTi, not a catalogue
//! alloy). The bias spring of each module keeps the paper's design rule:
//! the preload that gives the wire Table 1's initial stress (26.4 MPa), on
//! a spring predisplaced by Table 1's x0 (85 mm).

use super::request::Request;
use sma_model::kinetics::Transformation;
use sma_model::params::default_levels;
use sma_model::Parameters;

/// Flexinol wire diameters (m) the default search draws from: Dynalloy's
/// standard sizes from 0.25 mm up (thinner wires cool faster but carry a
/// few newtons; a damper needs tens).
pub const FLEXINOL_DIAMETERS: [f64; 4] = [0.25e-3, 0.31e-3, 0.38e-3, 0.51e-3];

/// One muscle's geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Module {
    /// d (m).
    pub diameter: f64,
    /// l0 (m).
    pub length: f64,
    /// n (1).
    pub branches: u32,
    /// α (rad).
    pub pennation_angle: f64,
    /// N (1); upper levels are the default bipennate pairs at 40°.
    pub levels: u32,
}

/// A pack: m modules of one design, s in series, and the lever.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    pub module: Module,
    pub modules: u32,
    pub modules_in_series: u32,
    /// G (rad/m).
    pub lever_ratio: f64,
    /// The wire temperature the controller heats to (K).
    pub working_temperature: f64,
}

impl Module {
    /// Table 1 with this geometry, the spring rule, cross-flow convection,
    /// the request's temperature limit and `ambient` (K).
    pub fn parameters(&self, request: &Request, ambient: f64) -> Parameters {
        let table1 = Parameters::table1();
        let mut p = Parameters {
            wire_diameter: self.diameter,
            wire_length: self.length,
            branches: self.branches,
            pennation_angle: self.pennation_angle,
            hierarchy_levels: self.levels,
            levels: default_levels(self.length, self.pennation_angle),
            convection_model: 2,
            shielding_factor: request.shielding_factor,
            ambient_temperature: ambient,
            max_wire_temperature: request.max_wire_temperature,
            ..table1
        };
        let preload = table1.initial_stress() * p.wire_area() * p.force_factor();
        p.spring_stiffness = preload / table1.spring_predisplacement;
        p
    }
}

impl Module {
    /// The hottest the module need work at: its austenite finish at the
    /// design stress plus 5 K (fully austenitic under any load it may
    /// carry; hotter only adds thermal stress), at most 10 K under the
    /// limit. In the paper's model a free wire that transforms fully
    /// carries far more than a cycle-life stress (its recovery stress, 368
    /// MPa for Table 1), so most modules work cooler, partly transformed
    /// ([`super::screen::characterise`]).
    pub fn hottest_temperature(&self, request: &Request) -> f64 {
        let p = self.parameters(request, request.ambient_range.0);
        let [_, a_f, _, _] = Transformation::new(&p).modified_temperatures(request.design_stress);
        (a_f + 5.0).min(request.max_wire_temperature - 10.0)
    }
}

impl Candidate {
    /// The FMU's parameters of this pack at `ambient` (K).
    pub fn parameters(&self, request: &Request, ambient: f64) -> Parameters {
        Parameters {
            modules: self.modules,
            modules_in_series: self.modules_in_series,
            ..self.module.parameters(request, ambient)
        }
    }

    /// Wire in the pack: (total length (m), mass (kg)).
    pub fn wire(&self, request: &Request) -> (f64, f64) {
        let p = self.module.parameters(request, request.ambient_range.0);
        let m = f64::from(self.modules);
        (m * p.total_wire_length(), m * p.wire_mass())
    }
}

/// The grid of module designs to search.
#[derive(Clone, Debug, PartialEq)]
pub struct Space {
    pub diameters: Vec<f64>,
    pub lengths: Vec<f64>,
    pub branches: Vec<u32>,
    pub pennation_angles: Vec<f64>,
    pub levels: Vec<u32>,
    /// Most modules in a pack.
    pub max_modules: u32,
    /// Where in each pack's feasible lever window to try G (0: the least
    /// force, 1: the most; log scale).
    pub lever_positions: Vec<f64>,
    /// A lever ratio to use instead (rad/m): checks a given design.
    pub lever_ratio: Option<f64>,
}

impl Space {
    /// The lever ratios tried per pack.
    pub fn levers(&self) -> usize {
        if self.lever_ratio.is_some() {
            1
        } else {
            self.lever_positions.len()
        }
    }
}

impl Space {
    /// Every module design of the grid, in a fixed order.
    pub fn modules(&self) -> Vec<Module> {
        let mut out = Vec::new();
        for &diameter in &self.diameters {
            for &length in &self.lengths {
                for &branches in &self.branches {
                    for &pennation_angle in &self.pennation_angles {
                        for &levels in &self.levels {
                            out.push(Module {
                                diameter,
                                length,
                                branches,
                                pennation_angle,
                                levels,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// Every wiring (m, s) of up to `max_modules` modules whose module
    /// voltage at `supply` is within `max_voltage`: s divides m.
    pub fn wirings(&self, supply: f64, max_voltage: f64) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for m in 1..=self.max_modules {
            for s in (1..=m).filter(|s| m % s == 0) {
                if supply / f64::from(s) <= max_voltage {
                    out.push((m, s));
                }
            }
        }
        out
    }
}
