//! The model's specification, by area: the paper's figures with their
//! tolerances (`paper`), the convection correlations against published
//! measurements (`convection`), the hierarchy (`hierarchy`), cycle
//! stability over a life (`life`), the numerics (`numerics`), parameter
//! checks (`params`), the heat balance (`thermal`). One test binary: cargo
//! links it once.

mod common;
mod convection;
mod hierarchy;
mod life;
mod limits;
mod numerics;
mod pack;
mod paper;
mod params;
mod thermal;
