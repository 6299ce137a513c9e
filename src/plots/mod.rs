//! Figures of each run, drawn with `marsnet_output::plot` into `plots/` of the output
//! directory (SVG and PNG): [`target`] (Albert & Schaub), [`tcm`] (Raofi), [`link`] and
//! [`link_mc`] (Wallace et al.).

pub mod link;
pub mod link_mc;
pub mod target;
pub mod tcm;

pub use marsnet_output::plot::{
    render_histogram_nonempty as render_histogram, render_nonempty as render,
};

/// Yellow star markers, e.g. for targets and aimpoints.
pub fn star(name: &str, pts: Vec<(f64, f64)>) -> marsnet_output::plot::Series {
    marsnet_output::plot::Series::star(name, pts)
}
