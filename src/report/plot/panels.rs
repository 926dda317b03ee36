//! Several charts side by side in one image (a grid of panels), e.g. the sweep chart's
//! time and length panels for every swept parameter.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{CurveSpec, Draw, err};

/// Panels in rows of `cols`.
#[derive(Debug, Clone)]
pub struct PanelGrid {
    /// The panels, row by row.
    pub panels: Vec<CurveSpec>,
    /// Panels per row (at least 1).
    pub cols: usize,
}

impl Draw for PanelGrid {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(err)?;
        let cols = self.cols.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        let areas = root.split_evenly((rows, cols));
        for (spec, area) in self.panels.iter().zip(areas.iter()) {
            spec.draw(area)?;
        }
        Ok(())
    }
}
