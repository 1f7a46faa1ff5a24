//! `sma-actuator size`: which SMA pack drives a given damper, how fast, at
//! what power. The damper and the linkage (`damper`), the request
//! (`request`), the design space (`space`), the analytic pre-screen
//! (`screen`), the closed-loop co-simulation (`cosim`), the search
//! (`search`), the Pareto set (`pareto`) and the command (`command`).

pub mod command;
pub mod cosim;
pub mod damper;
pub mod pareto;
pub mod plot;
pub mod report;
pub mod request;
pub mod screen;
pub mod search;
pub mod space;
