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

/// One published row of the paper's Tables 1 and 2; `NAN` where the source gives no value.
#[derive(Clone, Copy, Debug)]
pub struct BodyRow {
    /// Source (ASPHODEL is the paper's own SPH-ALE code).
    pub source: &'static str,
    /// Pressure drag coefficient.
    pub cdp: f64,
    /// RMS pressure lift.
    pub clrms: f64,
    /// Largest pressure lift.
    pub clmax: f64,
    /// Front stagnation pressure coefficient.
    pub cp0: f64,
    /// Rear pressure coefficient.
    pub cp180: f64,
    /// Strouhal number.
    pub st: f64,
}

const N: f64 = f64::NAN;

const fn row(source: &'static str, cdp: f64, clrms: f64, clmax: f64, cp0: f64, cp180: f64, st: f64) -> BodyRow {
    BodyRow {
        source,
        cdp,
        clrms,
        clmax,
        cp0,
        cp180,
        st,
    }
}

/// Circular cylinder, Re = 40 (Table 1).
pub const CIRCLE_RE40: &[BodyRow] = &[
    row("ASPHODEL (paper)", 1.14, N, N, 1.33, -0.56, N),
    row("Droge 2007 (FVM)", 1.02, N, N, 1.18, N, N),
    row("Posdziech & Grundmann 2007", 0.98, N, N, N, -0.50, N),
    row("Grove et al. 1964 (exp.)", N, N, N, 1.17, -0.50, N),
];

/// Circular cylinder, Re = 100 (Table 1).
pub const CIRCLE_RE100: &[BodyRow] = &[
    row("ASPHODEL (paper)", 1.07, 0.19, N, 1.22, -0.72, 0.173),
    row("Rajani et al. 2009 (FVM)", 1.00, 0.18, N, 1.05, -0.72, 0.157),
    row("Henderson 1995 (exp.)", 1.00, N, N, N, N, N),
    row("Homann 1936 (exp.)", N, N, N, 1.04, -0.65, N),
    row("Tritton 1959 (exp.)", N, N, N, N, N, 0.165),
];

/// Circular cylinder, Re = 1000 (Table 1).
pub const CIRCLE_RE1000: &[BodyRow] = &[
    row("ASPHODEL (paper)", 1.52, N, 1.39, 1.16, -1.66, 0.242),
    row("Mittal 1997 (FEM)", N, N, 1.37, N, N, 0.245),
    row("Ghias 2007 (FDM)", 1.40, N, N, 1.00, -1.67, 0.243),
    row("Thom 1928 (exp.)", N, N, N, 1.00, -0.80, 0.210),
];

/// Square cylinder, Re = 100 (Table 2).
pub const SQUARE_RE100: &[BodyRow] = &[
    row("ASPHODEL (paper)", 1.576, 0.173, N, 1.23, N, 0.165),
    row("Bao 2012 (FEM)", N, 0.180, N, 1.00, N, 0.145),
    row("Sahu 2009 (FVM)", 1.441, 0.188, N, N, N, 0.149),
    row("Norberg 1993 (exp.)", N, N, N, N, N, 0.143),
];

/// The published rows for a shape ("circle" or "square") at a Reynolds number, if the paper
/// has that case.
pub fn body_rows(shape: &str, re: f64) -> &'static [BodyRow] {
    let at = |r: f64| (re - r).abs() < 1e-9;
    match shape {
        "circle" if at(40.0) => CIRCLE_RE40,
        "circle" if at(100.0) => CIRCLE_RE100,
        "circle" if at(1000.0) => CIRCLE_RE1000,
        "square" if at(100.0) => SQUARE_RE100,
        _ => &[],
    }
}
