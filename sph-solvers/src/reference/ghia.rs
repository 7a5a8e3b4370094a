//! The reference solution of the lid-driven cavity: Ghia, Ghia & Shin (1982), "High-Re
//! solutions for incompressible flow using the Navier-Stokes equations and a multigrid
//! method", J. Comput. Phys. 48, 387-411: a vorticity-stream function solution on grids of up
//! to 257 x 257 points.
//!
//! Unit square, lid at y = 1 moving in +x at U = 1. The values below are those of the paper's
//! Table I (u along the vertical line through the centre, x = 0.5), Table II (v along the
//! horizontal line, y = 0.5) and its primary-vortex table (stream function minimum and its
//! position; cited as Table V by most reproductions). They were copied from three or more
//! independent public reproductions and cross-checked against each other; where those differ
//! the majority value is kept (one gives v = -0.51500 at Re = 1000, x = 0.9063, the others
//! and the printed table -0.51550). The Re = 400 value v = -0.23827 at x = 0.9063 is known to
//! be a misprint of the original (it breaks the smooth profile through its neighbours
//! -0.22847 and -0.44993); it is kept as printed and flagged [`Table::suspect_v`], and the
//! case leaves it out of the error measure and says so.

/// Ghia's 17 ordinates of Table I (`y` on the line `x = 0.5`), as printed (top to bottom).
pub const Y: [f64; 17] = [
    1.0000, 0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000, 0.4531, 0.2813, 0.1719, 0.1016, 0.0703,
    0.0625, 0.0547, 0.0000,
];

/// Ghia's 17 abscissae of Table II (`x` on the line `y = 0.5`), as printed (right to left).
pub const X: [f64; 17] = [
    1.0000, 0.9688, 0.9609, 0.9531, 0.9453, 0.9063, 0.8594, 0.8047, 0.5000, 0.2344, 0.2266, 0.1563, 0.0938, 0.0781,
    0.0703, 0.0625, 0.0000,
];

/// Ghia's results at one Reynolds number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    /// Reynolds number U L / nu.
    pub re: f64,
    /// `u / U` at [`Y`] on `x = 0.5` (Table I).
    pub u: [f64; 17],
    /// `v / U` at [`X`] on `y = 0.5` (Table II).
    pub v: [f64; 17],
    /// Stream function at the primary vortex centre, in U L (negative: clockwise).
    pub psi_min: f64,
    /// Primary vortex centre, in L.
    pub vortex: [f64; 2],
    /// Index into [`X`] of a `v` value known to be a misprint (`None`: none).
    pub suspect_v: Option<usize>,
}

/// Re = 100, 400 and 1000.
pub const TABLES: [Table; 3] = [
    Table {
        re: 100.0,
        u: [
            1.00000, 0.84123, 0.78871, 0.73722, 0.68717, 0.23151, 0.00332, -0.13641, -0.20581, -0.21090, -0.15662,
            -0.10150, -0.06434, -0.04775, -0.04192, -0.03717, 0.00000,
        ],
        v: [
            0.00000, -0.05906, -0.07391, -0.08864, -0.10313, -0.16914, -0.22445, -0.24533, 0.05454, 0.17527, 0.17507,
            0.16077, 0.12317, 0.10890, 0.10091, 0.09233, 0.00000,
        ],
        psi_min: -0.103423,
        vortex: [0.6172, 0.7344],
        suspect_v: None,
    },
    Table {
        re: 400.0,
        u: [
            1.00000, 0.75837, 0.68439, 0.61756, 0.55892, 0.29093, 0.16256, 0.02135, -0.11477, -0.17119, -0.32726,
            -0.24299, -0.14612, -0.10338, -0.09266, -0.08186, 0.00000,
        ],
        v: [
            0.00000, -0.12146, -0.15663, -0.19254, -0.22847, -0.23827, -0.44993, -0.38598, 0.05186, 0.30174, 0.30203,
            0.28124, 0.22965, 0.20920, 0.19713, 0.18360, 0.00000,
        ],
        psi_min: -0.113909,
        vortex: [0.5547, 0.6055],
        suspect_v: Some(5),
    },
    Table {
        re: 1000.0,
        u: [
            1.00000, 0.65928, 0.57492, 0.51117, 0.46604, 0.33304, 0.18719, 0.05702, -0.06080, -0.10648, -0.27805,
            -0.38289, -0.29730, -0.22220, -0.20196, -0.18109, 0.00000,
        ],
        v: [
            0.00000, -0.21388, -0.27669, -0.33714, -0.39188, -0.51550, -0.42665, -0.31966, 0.02526, 0.32235, 0.33075,
            0.37095, 0.32627, 0.30353, 0.29012, 0.27485, 0.00000,
        ],
        psi_min: -0.117929,
        vortex: [0.5313, 0.5625],
        suspect_v: None,
    },
];

/// Ghia's table at Reynolds number `re` (to a relative 1e-9), if there is one.
pub fn table(re: f64) -> Option<&'static Table> {
    TABLES.iter().find(|t| (re / t.re - 1.0).abs() < 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tables_hold_the_boundary_values_and_one_sign_change_per_half() {
        for t in &TABLES {
            // The lid and the walls: u = 1 at y = 1, 0 at y = 0; v = 0 at both side walls.
            assert_eq!((t.u[0], t.u[16], t.v[0], t.v[16]), (1.0, 0.0, 0.0, 0.0));
            // A clockwise primary vortex: u < 0 below the centre, v > 0 left of it, v < 0 right.
            assert!(t.u[8] < 0.0 && t.v[9] > 0.0 && t.v[7] < 0.0, "{}", t.re);
            assert!(t.psi_min < 0.0 && t.vortex.iter().all(|c| (0.5..0.8).contains(c)));
        }
        assert!(Y.windows(2).all(|w| w[0] > w[1]) && X.windows(2).all(|w| w[0] > w[1]));
        assert_eq!(table(400.0).map(|t| t.suspect_v), Some(Some(5)));
        assert!(table(250.0).is_none());
    }
}
