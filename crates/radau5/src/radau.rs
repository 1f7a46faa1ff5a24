//! Radau IIA of order 5 (3 stages), after Hairer & Wanner's RADAU5.
//!
//! The stage system `Z = h (A ⊗ I) F(Z)` is solved by simplified Newton in
//! the eigenbasis of `A⁻¹` (one real and one complex N×N system instead of a
//! 3N×3N one, which stable const generics could not size anyway). Step size
//! control, the embedded error estimate, Jacobian reuse (θ ≤ 0.001) and the
//! tolerance transformation follow RADAU5; on top of that the solver lands
//! exactly on the requested end time, reuses the LU factors across calls when
//! the step size repeats (equal co-simulation intervals), and locates events
//! on the collocation polynomial, then redoes the step onto the event so the
//! returned state is a full step result with the new sign of the event
//! function.
//!
//! Everything lives in fixed-size nalgebra types: no heap allocation per
//! call, and the whole state is plain data; its checkpoint (de)serialises bit
//! for bit.
//!
//! # Files, in the order they build on each other
//! - `tableau`: the method's coefficients and the change to the eigenbasis.
//! - `lu`: the LU factorisation of the iteration matrices.
//! - `dense`: the collocation polynomial (dense output, Newton predictor).
//! - `tolerances`: what the step needs of a `SolverConfig`.
//! - `memo`: `f` and the event values where the last call landed.
//! - `radau5`: the solver's state, its settings and counters.
//! - `matrices`: the Jacobian and the factored iteration matrices.
//! - `newton`: the simplified Newton iteration for the stages.
//! - `control`: step-size control (first step, plan, proposal, failures).
//! - `estimate`: the embedded error estimate.
//! - `run`: the loop state of one `integrate` call; what an attempt did.
//! - `horizon`: how far a step may grow before it could hide a double
//!   crossing of an event function.
//! - `events`: event location, the re-step onto an event and its polishing.
//! - `step`: `integrate`, its loop `advance` and one attempt, `try_step`.
//! - `segment`: the step a served point came from (kept, serialised).
//! - `checkpoint`: the solver's state as data (what a copy needs).
//! - `ahead`: `integrate_ahead`, steps at the solver's own size past the
//!   request, served from the dense output.
//!
//! # RADAU5's names
//! The tableau constants keep RADAU5's names (`C1`, `DD1`, `U1`, `ALPH`,
//! `T11`, `TI11`, ...); the other Fortran names map as follows.
//!
//! | RADAU5 | here | meaning |
//! |---|---|---|
//! | `UROUND` | `UNIT_ROUNDOFF` | unit roundoff, 1e-16 |
//! | `NIT` | `MAX_NEWTON_ITERS` | Newton iterations per step, 7 |
//! | `THET` | `JAC_REUSE_THETA` | keep J if Newton contracted faster, 0.001 |
//! | `SAFE` | `SAFETY` | step-size safety factor, 0.9 |
//! | `CFAC` | `SAFETY_ITERS` | `SAFE·(1 + 2·NIT)` |
//! | `FACR`, `FACL` | `QUOT_MIN`, `QUOT_MAX` | `h/h_new` within [1/8, 5] |
//! | `QUOT1`, `QUOT2` | `KEEP_H_LO`, `KEEP_H_HI` | growth band that keeps `h` |
//! | `FNEWT` | `Derived::newton_tol` | Newton stopping tolerance |
//! | `FACCON` | `Radau5::contraction` | θ/(1−θ), carried across steps |
//! | `HACC`, `ERRACC` | `h_acc`, `err_acc` | Gustafsson's controller memory |
//! | `CALJAC` | `Run::fresh_jac` | J was evaluated at this step's start |
//! | `FAC1`, `ALPHN`, `BETAN` | `Shifts` | `U1/h`, `ALPH/h`, `BETA/h` |
//! | `DYNO`, `DYNOLD`, `THQ`, `THQOLD` | `norm`, `Rate` | Newton convergence rate |
//! | `DYTH`, `QNEWT` | `predicted`, `q` | early Newton stop |
//! | `FACGUS` | `facgus` | Gustafsson's factor |
//! | `CONT` | `Collocation` | dense output |

mod ahead;
mod checkpoint;
mod control;
mod dense;
mod estimate;
mod events;
mod horizon;
mod lu;
mod matrices;
mod memo;
mod newton;
mod radau5;
mod run;
mod segment;
mod step;
mod tableau;
mod tolerances;

pub use checkpoint::{Checkpoint, InvalidCheckpoint};
pub use radau5::Radau5;
