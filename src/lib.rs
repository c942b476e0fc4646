//! walker-prove: a computer-assisted proof of the Gomes–Ruina collisionless walking gait.
pub mod dual;
pub mod interval;
pub mod model;
pub mod params;
pub mod scalar;
pub mod search;
pub mod taylor;
