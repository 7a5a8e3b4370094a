//! What the cavity case compares with Ghia et al.: a profile point and the largest deviation
//! over a profile. The interpolation, the stream function and the vortex centre are in
//! [`sph_solvers::monitors::field`].

/// One point of a centreline profile: the coordinate along the line, the SPH value and
/// Ghia's, in units of L and U.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ProfilePoint {
    /// `y` (u profile) or `x` (v profile).
    pub at: f64,
    /// Interpolated SPH value.
    pub sph: f64,
    /// Ghia's value.
    pub ghia: f64,
    /// Whether this point enters the error measure: not on a wall (the boundary condition,
    /// not a result) and not a known misprint of the table.
    pub compared: bool,
}

/// The largest `|sph - ghia|` over the compared points.
pub fn max_error(points: &[ProfilePoint]) -> f64 {
    points
        .iter()
        .filter(|p| p.compared)
        .map(|p| (p.sph - p.ghia).abs())
        .fold(0.0, f64::max)
}
