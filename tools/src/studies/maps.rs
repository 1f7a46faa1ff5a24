//! The 2-D design maps of Fig. 6b,c: the ok samples binned on a grid over
//! two factors, each cell holding the mean peak force of its samples.

use super::sweep::{SweepSample, FACTORS};

/// The factor pairs the paper maps (indices into [`FACTORS`]), and a file
/// stem for each: V_in×l0, α×l0, n×K_x, V_in×K_x.
pub const PAIRS: [(usize, usize, &str); 4] = [
    (0, 1, "vin_l0"),
    (2, 1, "alpha_l0"),
    (4, 3, "n_kx"),
    (0, 3, "vin_kx"),
];

/// Cells per axis for a continuous factor; an integer factor gets one cell
/// per group of integers that divides its range evenly (n: 21 values → 7).
const CONTINUOUS_BINS: usize = 12;

/// One axis of a map, in display units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    pub label: &'static str,
    /// An integer factor (n): its ticks are printed as integers.
    pub integer: bool,
    pub lo: f64,
    pub hi: f64,
    pub bins: usize,
}

impl Axis {
    fn of(index: usize) -> Self {
        let f = &FACTORS[index];
        let (lo, hi) = f.bin_range();
        let bins = if f.integer {
            integer_bins((hi - lo).round() as usize)
        } else {
            CONTINUOUS_BINS
        };
        Axis {
            label: AXIS_LABELS[index],
            integer: f.integer,
            lo: f.show(lo),
            hi: f.show(hi),
            bins,
        }
    }

    /// The cell a display-unit value falls in (the top edge in the last).
    fn cell(&self, v: f64) -> usize {
        let u = (v - self.lo) / (self.hi - self.lo);
        ((u * self.bins as f64).floor().max(0.0) as usize).min(self.bins - 1)
    }

    fn edges(&self, i: usize) -> (f64, f64) {
        let w = (self.hi - self.lo) / self.bins as f64;
        (self.lo + i as f64 * w, self.lo + (i + 1) as f64 * w)
    }
}

/// The axis titles, in [`FACTORS`] order.
const AXIS_LABELS: [&str; 6] = [
    "V_in [V]",
    "l0 [mm]",
    "alpha [deg]",
    "K_x [N/m]",
    "n [1]",
    "h_T [W/(m2 K)]",
];

/// The largest divisor of `count` integers that is at most 8 cells.
fn integer_bins(count: usize) -> usize {
    (1..=8.min(count))
        .rev()
        .find(|&b| count.is_multiple_of(b))
        .unwrap_or(1)
}

/// A binned map: mean of the values in each cell (`None` where empty).
#[derive(Clone, Debug, PartialEq)]
pub struct DesignMap {
    pub x_axis: Axis,
    pub y_axis: Axis,
    pub value_label: &'static str,
    /// Row-major (y outer, x inner) means.
    pub means: Vec<Option<f64>>,
    /// Row-major: how many samples of any status fell in each cell, so
    /// that a cell without a mean can say whether it had samples at all.
    pub samples: Vec<u32>,
}

impl DesignMap {
    /// Bins the ok samples of a sweep by factors `x` and `y`.
    pub fn of(samples: &[SweepSample], x: usize, y: usize) -> Self {
        let (x_axis, y_axis) = (Axis::of(x), Axis::of(y));
        let mut sums = vec![(0.0, 0u32); x_axis.bins * y_axis.bins];
        let mut counts = vec![0u32; sums.len()];
        for s in samples {
            let i = x_axis.cell(FACTORS[x].show(s.values[x]));
            let j = y_axis.cell(FACTORS[y].show(s.values[y]));
            let k = j * x_axis.bins + i;
            counts[k] += 1;
            if s.evaluation.status.is_ok() {
                sums[k] = (sums[k].0 + s.evaluation.peaks.force, sums[k].1 + 1);
            }
        }
        let means = sums
            .iter()
            .map(|&(sum, n)| (n > 0).then(|| sum / f64::from(n)))
            .collect();
        DesignMap {
            x_axis,
            y_axis,
            value_label: "mean peak force [N]",
            means,
            samples: counts,
        }
    }

    /// Every cell as (x0, x1, y0, y1, mean); [`DesignMap::samples`] holds
    /// the cells' sample counts in the same order.
    pub fn cells(&self) -> impl Iterator<Item = (f64, f64, f64, f64, Option<f64>)> + '_ {
        self.means.iter().enumerate().map(|(k, &m)| {
            let (i, j) = (k % self.x_axis.bins, k / self.x_axis.bins);
            let ((x0, x1), (y0, y1)) = (self.x_axis.edges(i), self.y_axis.edges(j));
            (x0, x1, y0, y1, m)
        })
    }

    /// The smallest and largest cell mean, if any cell has samples.
    pub fn value_range(&self) -> Option<(f64, f64)> {
        let present = || self.means.iter().flatten().copied();
        let lo = present().reduce(f64::min)?;
        Some((lo, present().fold(lo, f64::max)))
    }
}
