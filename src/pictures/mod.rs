//! Figures (SVG): the gait, the branch, the widths, the perturbation study, and an animation.

pub mod animate;
pub mod branch_plot;
pub mod model_plot;
pub mod perturb;
pub mod plot;
