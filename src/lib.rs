//! walker-prove: a computer-assisted proof of the Gomes–Ruina collisionless walking gait.
pub mod certificate;
pub mod certify;
pub mod convergence;
pub mod dual;
pub mod dynamics;
pub mod enclose;
pub mod enclose_mp;
pub mod interval;
pub mod krawczyk;
pub mod model;
pub mod mp_interval;
pub mod params;
pub mod plot;
pub mod scalar;
pub mod search;
pub mod taylor;
