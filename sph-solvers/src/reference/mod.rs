//! Published figures to compare runs against: the seed paper's Tables 1-3 (Sjah & Vincens
//! 2017, ASPHODEL) and the literature it quotes, the sphere's drag and separation
//! correlations, and the lid-driven cavity of Ghia, Ghia & Shin (1982) ([`ghia`]). The paper's
//! data, with sources, are also in `reference/paper-results.toml` at the top of the repository
//! (a test of the `cli` crate checks that the two agree).

pub mod ghia;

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

/// Williamson's fit of the Strouhal number of parallel (two-dimensional) shedding from a
/// circular cylinder to his experiments, `St = A/Re + B + C Re` for 49 < Re < 178
/// (Williamson 1988, Phys. Fluids 31, 2742; 1989, J. Fluid Mech. 206, 579). It is not in the
/// seed paper; it gives a reference at the Reynolds numbers the paper did not run.
pub mod strouhal_fit {
    /// `A`.
    pub const A: f64 = -3.3265;
    /// `B`.
    pub const B: f64 = 0.1816;
    /// `C`.
    pub const C: f64 = 1.6e-4;
    /// Lowest Reynolds number of the fit (the onset of shedding is near 47).
    pub const RE_MIN: f64 = 49.0;
    /// Highest Reynolds number of the fit (three-dimensional shedding sets in above it).
    pub const RE_MAX: f64 = 178.0;
    /// Source, as the comparison table prints it.
    pub const SOURCE: &str = "Williamson 1988 fit (exp.)";

    /// The fit's Strouhal number for a shape at a Reynolds number, where it applies: a
    /// circle with `RE_MIN <= re <= RE_MAX`.
    pub fn st(shape: &str, re: f64) -> Option<f64> {
        (shape == "circle" && (RE_MIN..=RE_MAX).contains(&re)).then(|| A / re + B + C * re)
    }

    /// The fit as a row of the comparison table (its Strouhal number only), where it applies.
    pub fn row(shape: &str, re: f64) -> Option<super::BodyRow> {
        st(shape, re).map(|st| super::row(SOURCE, super::N, super::N, super::N, super::N, super::N, st))
    }
}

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

/// The drag coefficient of a sphere in a uniform stream, from the standard drag curve of
/// Clift, Grace & Weber (1978, *Bubbles, Drops and Particles*, Table 5.2, for 20 < Re <= 260):
/// `C_D = 24/Re (1 + 0.1935 Re^0.6305)`; 1.087 at Re = 100, the value the resolved
/// simulations of Johnson & Patel (1999, J. Fluid Mech. 378, 19) give. Outside that range
/// the same formula is only an extrapolation.
pub fn sphere_drag(re: f64) -> f64 {
    24.0 / re * (1.0 + 0.1935 * re.powf(0.6305))
}

/// The separation angle of the steady wake of a sphere, in degrees from the front stagnation
/// point, from the correlation of Clift, Grace & Weber (1978, after Taneda 1956) for
/// 20 <= Re <= 400: `180 - 42.5 [ln(Re/20)]^0.483`; `None` below Re = 20 (no separation) and
/// above 400.
pub fn sphere_separation(re: f64) -> Option<f64> {
    (20.0..=400.0)
        .contains(&re)
        .then(|| 180.0 - 42.5 * (re / 20.0).ln().powf(0.483))
}

#[cfg(test)]
mod tests {
    use super::{sphere_drag, sphere_separation, strouhal_fit};

    #[test]
    fn the_sphere_correlations_give_their_published_values() {
        // The drag curve gives the 1.087 that Johnson & Patel (1999) computed at Re = 100; the
        // separation angle correlation 126.5 degrees there, and 180 (the onset of
        // separation) at Re = 20.
        assert!((sphere_drag(100.0) - 1.087).abs() < 5e-4, "{}", sphere_drag(100.0));
        assert!((sphere_drag(20.0) - 2.735).abs() < 5e-3, "{}", sphere_drag(20.0));
        let s = sphere_separation(100.0).unwrap();
        assert!((s - 126.5).abs() < 0.1, "{s}");
        assert_eq!(sphere_separation(20.0), Some(180.0));
        assert_eq!((sphere_separation(10.0), sphere_separation(500.0)), (None, None));
    }

    #[test]
    fn the_strouhal_fit_gives_its_published_values_and_only_inside_its_range() {
        // St = 0.164 at Re = 100, the value usually quoted from this fit; 0.1216 and 0.1914
        // at the ends of its range, worked by hand.
        let st = |re| strouhal_fit::st("circle", re).unwrap();
        assert!((st(100.0) - 0.1643).abs() < 5e-5, "{}", st(100.0));
        assert!((st(49.0) - 0.1216).abs() < 5e-4, "{}", st(49.0));
        assert!((st(178.0) - 0.1914).abs() < 5e-4, "{}", st(178.0));
        assert!(strouhal_fit::st("circle", 40.0).is_none());
        assert!(strouhal_fit::st("circle", 1000.0).is_none());
        assert!(strouhal_fit::st("square", 100.0).is_none());
    }
}

/// The in-line oscillating cylinder of Dütsch, Durst, Becker & Lienhart (1998, J. Fluid Mech.
/// 360, 249): the cylinder moves as `x = -A sin(w t)` through fluid at rest, and their
/// computed in-line force is represented by Morison's equation
/// `F = -1/2 rho D C_d |u| u - C_i rho (pi D^2 / 4) du/dt` with the coefficients below. The
/// project holds no copy of the paper: these two figures are quoted from its text as recalled
/// and are not checked against it; their force and velocity points are not in the project.
pub mod oscillating_cylinder {
    /// Reynolds number `U_m D / nu`.
    pub const RE: f64 = 100.0;
    /// Keulegan-Carpenter number `U_m T / D`.
    pub const KC: f64 = 5.0;
    /// Morison drag coefficient.
    pub const CD: f64 = 2.09;
    /// Morison inertia (added-mass) coefficient.
    pub const CI: f64 = 1.45;
}
