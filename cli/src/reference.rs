//! Published figures the cases compare against: the seed paper's Tables 1-3 (Sjah & Vincens
//! 2017, ASPHODEL) and the literature it quotes. The same data, with sources, is in
//! `reference/paper-results.toml` at the top of the repository.

/// Poiseuille flow at Re = 100, H/40, the paper's Table 3.
pub mod poiseuille_re100 {
    /// Analytic pressure drop between 6H and 8H in the paper's units (Pa).
    pub const ANALYTIC_DP12: f64 = 3.842e-3;
    /// Analytic friction coefficient `f_D = 24/Re`.
    pub const ANALYTIC_F_D: f64 = 0.2399;
    /// Analytic Poiseuille number.
    pub const ANALYTIC_PO: f64 = 24.0;
    /// ASPHODEL's pressure drop (Pa).
    pub const ASPHODEL_DP12: f64 = 4.380e-3;
    /// ASPHODEL's friction coefficient.
    pub const ASPHODEL_F_D: f64 = 0.2681;
    /// ASPHODEL's Poiseuille number.
    pub const ASPHODEL_PO: f64 = 27.2;
}
