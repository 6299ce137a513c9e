//! Demonstration figure for eyeballing the grid charts: a cone r = √(x² + y²) as coloured
//! cells (cells beyond 12 km missing) with contours every 3 km, a marker and a reference line,
//! as SVG and PNG.
//!
//! `cargo run --release -p marsnet-output --example plot_demo_grid` writes `grid_cone.svg`
//! and `grid_cone.png` to `$PLOT_DEMO_DIR` (default `/tmp/plot-demo`) and prints their paths.

use std::path::Path;

mod common;

use common::cone;
use marsnet_output::plot::{PlotError, render_grid};

fn main() -> Result<(), PlotError> {
    let dir = std::env::var("PLOT_DEMO_DIR").unwrap_or_else(|_| "/tmp/plot-demo".into());
    let dir = Path::new(&dir);
    eprintln!("{:?}", render_grid(&cone(), dir, "grid_cone")?);
    Ok(())
}
