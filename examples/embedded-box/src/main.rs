//! Prints the kinetic energy of the embedded Taylor-Green box against the analytic decay.
fn main() {
    let n = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(32);
    let steps = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(300);
    let b = -8.0 * std::f64::consts::PI.powi(2) / 100.0;
    let e = embedded_box::run(n, steps);
    let e0 = e[0].1 / (2.0 * b * e[0].0).exp();
    println!("{:>10} {:>14} {:>14}", "t", "KE", "analytic");
    for (t, k) in e.iter().step_by((steps / 10).max(1)) {
        println!("{t:>10.4} {k:>14.6e} {:>14.6e}", e0 * (2.0 * b * t).exp());
    }
}
