//! Fitting a generalized Burgers model (one Maxwell element, `n` Kelvin
//! elements, optionally the rubbery modulus G∞) to storage and loss moduli
//! G′(ω), G″(ω) by the objective of thesis eq. 46,
//! Σⱼ [(G′(ωⱼ)/G′ⱼ − 1)² + (G″(ωⱼ)/G″ⱼ − 1)²], under positivity (eq. 47).
//!
//! Positivity is built into the variables: the search runs on the
//! logarithms of the parameters. The optimiser is `argmin`'s Nelder–Mead
//! (derivative-free, robust to the objective's flat valleys), restarted
//! from its best point until a restart no longer improves it, from several
//! starts: Kelvin retardation times spread evenly in log over the data's
//! frequencies (1/ω from the highest to the lowest), each start shifting
//! them by a fraction of a spacing. The best fit wins.
//!
//! To add a model shape (a second Maxwell branch), add its parameters to
//! `Layout` and its element to `Layout::chain`.

use super::chain::Chain;
use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;

/// One datum: angular frequency, G′, G″.
pub type Datum = (f64, f64, f64);

/// What to fit.
#[derive(Clone, Copy, Debug)]
pub struct FitOptions {
    /// Kelvin elements, 1 to 16.
    pub n: usize,
    /// Fit a rubbery modulus G∞ too.
    pub ginf: bool,
    /// Starts (1 or more).
    pub starts: usize,
    /// Nelder–Mead iterations per run.
    pub iterations: u64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            n: 5,
            ginf: false,
            starts: 4,
            iterations: 4000,
        }
    }
}

/// A fit.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The fitted element.
    pub chain: Chain,
    /// Eq. 46's objective at the fit (the thesis's SSM).
    pub objective: f64,
    /// Objective evaluations in all.
    pub evaluations: u64,
}

/// The parameter vector's layout: ln Km, ln Cm, ln Kk₁…ₙ, ln Ck₁…ₙ, [ln G∞].
#[derive(Clone, Copy, Debug)]
struct Layout {
    n: usize,
    ginf: bool,
}

impl Layout {
    fn len(&self) -> usize {
        2 + 2 * self.n + self.ginf as usize
    }
    /// The element of a parameter vector (logs clamped to the double range).
    fn chain(&self, x: &[f64]) -> Option<Chain> {
        let e = |v: f64| v.clamp(-700.0, 700.0).exp();
        let n = self.n;
        let kk = x[2..2 + n].iter().map(|&v| e(v)).collect();
        let ck = x[2 + n..2 + 2 * n].iter().map(|&v| e(v)).collect();
        let ginf = if self.ginf { e(x[2 + 2 * n]) } else { 0.0 };
        Chain::new(e(x[0]), e(x[1]), kk, ck, ginf).ok()
    }
}

/// Eq. 46 for element `c`.
pub fn objective(c: &Chain, data: &[Datum]) -> f64 {
    data.iter()
        .map(|&(w, g1, g2)| {
            let (m1, m2) = c.modulus(w);
            (m1 / g1 - 1.0).powi(2) + (m2 / g2 - 1.0).powi(2)
        })
        .sum()
}

struct Problem<'a> {
    data: &'a [Datum],
    lay: Layout,
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        Ok(match self.lay.chain(x) {
            Some(c) => {
                let v = objective(&c, self.data);
                if v.is_finite() {
                    v
                } else {
                    f64::MAX
                }
            }
            None => f64::MAX,
        })
    }
}

/// A start: Maxwell from the data's ends (Km from the largest |G*|, Cm
/// from G″/ω at the lowest frequency), Kelvin times spread over the
/// frequencies (shifted by `phase` of a spacing), each Kelvin stiffness
/// the geometric mean |G*|.
fn start(data: &[Datum], lay: Layout, phase: f64) -> Vec<f64> {
    let (mut wmin, mut wmax, mut gmax, mut lsum) = (f64::INFINITY, 0.0f64, 0.0f64, 0.0);
    let mut g2_low = 0.0;
    for &(w, g1, g2) in data {
        let g = g1.hypot(g2);
        if w < wmin {
            wmin = w;
            g2_low = g2;
        }
        wmax = wmax.max(w);
        gmax = gmax.max(g);
        lsum += g.ln();
    }
    let gmean = (lsum / data.len() as f64).exp();
    let mut x = vec![0.0; lay.len()];
    x[0] = (2.0 * gmax).ln();
    x[1] = (g2_low / wmin).ln();
    let (lo, hi) = (-(wmax.ln()), -(wmin.ln()));
    for i in 0..lay.n {
        let f = (i as f64 + 0.5 + phase) / lay.n as f64;
        let ln_tau = lo + (hi - lo) * f.clamp(0.0, 1.0);
        x[2 + i] = gmean.ln();
        x[2 + lay.n + i] = gmean.ln() + ln_tau;
    }
    if lay.ginf {
        x[2 + 2 * lay.n] = (1e-3 * gmean).ln();
    }
    x
}

/// Nelder–Mead from `x0` with a simplex of steps `step` (in ln), then
/// restarts from the best point with half the step until one gains less
/// than 1e-9 relative; returns (best, objective, evaluations).
fn minimise(p: &Problem, x0: Vec<f64>, iterations: u64) -> Result<(Vec<f64>, f64, u64), String> {
    let mut best = x0;
    let mut cost = p.cost(&best).map_err(|e| e.to_string())?;
    let mut evals = 1u64;
    let mut step = 1.0;
    for _ in 0..12 {
        let mut simplex = vec![best.clone()];
        for k in 0..best.len() {
            let mut v = best.clone();
            v[k] += step;
            simplex.push(v);
        }
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-14)
            .map_err(|e| e.to_string())?;
        let res = Executor::new(
            Problem {
                data: p.data,
                lay: p.lay,
            },
            solver,
        )
        .configure(|s| s.max_iters(iterations))
        .run()
        .map_err(|e| e.to_string())?;
        let st = res.state();
        evals += st.get_func_counts().values().sum::<u64>();
        let c = st.get_best_cost();
        let x = st.get_best_param().cloned();
        let gained = cost - c;
        if let Some(x) = x {
            if c < cost {
                best = x;
                cost = c;
            }
        }
        if (gained.is_nan() || gained <= 1e-9 * cost.max(f64::MIN_POSITIVE)) && step < 1.0 {
            break;
        }
        step *= 0.5;
    }
    Ok((best, cost, evals))
}

/// Fits the element to `data` (ω, G′, G″ all positive and finite, two
/// points or more per parameter being sensible but not required).
pub fn fit(data: &[Datum], opt: FitOptions) -> Result<Fit, String> {
    if !(1..=16).contains(&opt.n) {
        return Err(format!("n must be 1 to 16 Kelvin elements, got {}", opt.n));
    }
    if opt.starts == 0 || opt.iterations == 0 {
        return Err("starts and iterations must be at least 1".to_string());
    }
    if data.is_empty() {
        return Err("no data".to_string());
    }
    for (k, &(w, g1, g2)) in data.iter().enumerate() {
        let ok = [w, g1, g2].iter().all(|v| v.is_finite() && *v > 0.0);
        if !ok {
            return Err(format!(
                "datum {k}: omega, G' and G'' must be positive and finite (eq. 46 divides by them), got ({w}, {g1}, {g2})"
            ));
        }
    }
    let lay = Layout {
        n: opt.n,
        ginf: opt.ginf,
    };
    let p = Problem { data, lay };
    let mut best: Option<(Vec<f64>, f64)> = None;
    let mut evaluations = 0;
    for s in 0..opt.starts {
        let phase = s as f64 / opt.starts as f64 - 0.5;
        let (x, c, e) = minimise(&p, start(data, lay, phase), opt.iterations)?;
        evaluations += e;
        if best.as_ref().is_none_or(|b| c < b.1) {
            best = Some((x, c));
        }
    }
    let (x, objective) = best.ok_or("no start converged")?;
    let chain = lay.chain(&x).ok_or("the fit left the double range")?;
    Ok(Fit {
        chain,
        objective,
        evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(c: &Chain, lo: f64, hi: f64, m: usize) -> Vec<Datum> {
        (0..m)
            .map(|k| {
                let w = 10f64.powf(lo + (hi - lo) * k as f64 / (m - 1) as f64);
                let (g1, g2) = c.modulus(w);
                (w, g1, g2)
            })
            .collect()
    }

    /// A four-parameter Burgers model is found again from its own moduli
    /// over four decades: the objective at rounding level and every
    /// parameter within 1e-3.
    #[test]
    fn a_burgers_model_is_recovered_from_its_moduli() {
        let truth = Chain::burgers(2e5, 3e3, 5e4, 2e3).unwrap();
        let data = sample(&truth, -2.0, 2.0, 30);
        let f = fit(
            &data,
            FitOptions {
                n: 1,
                ..FitOptions::default()
            },
        )
        .unwrap();
        assert!(f.objective < 1e-12, "objective {:e}", f.objective);
        for (got, want) in [
            (f.chain.km, truth.km),
            (f.chain.cm, truth.cm),
            (f.chain.kk[0], truth.kk[0]),
            (f.chain.ck[0], truth.ck[0]),
        ] {
            assert!((got / want - 1.0).abs() < 1e-3, "{got} vs {want}");
        }
    }

    /// Data from a three-Kelvin element over five decades, fitted with
    /// three Kelvin elements: the moduli match within 1 % everywhere
    /// (parameters of a many-element fit are not unique, the curve is);
    /// with one Kelvin element the objective is far worse, as the thesis
    /// found its four-parameter fit poor (Fig. 3.13).
    #[test]
    fn more_kelvin_elements_fit_a_wide_spectrum_better() {
        let truth = Chain::new(1e6, 1e2, vec![3e5, 1e5, 3e4], vec![3e2, 1e3, 3e3], 0.0).unwrap();
        let data = sample(&truth, -2.0, 3.0, 40);
        let f3 = fit(
            &data,
            FitOptions {
                n: 3,
                ..FitOptions::default()
            },
        )
        .unwrap();
        for &(w, g1, g2) in &data {
            let (m1, m2) = f3.chain.modulus(w);
            assert!(
                (m1 / g1 - 1.0).abs() < 1e-2 && (m2 / g2 - 1.0).abs() < 1e-2,
                "ω {w}"
            );
        }
        let f1 = fit(
            &data,
            FitOptions {
                n: 1,
                ..FitOptions::default()
            },
        )
        .unwrap();
        assert!(
            f1.objective > 100.0 * f3.objective,
            "{} vs {}",
            f1.objective,
            f3.objective
        );
        assert!(fit(
            &data,
            FitOptions {
                n: 0,
                ..FitOptions::default()
            }
        )
        .is_err());
        let e = fit(&[(1.0, -1.0, 1.0)], FitOptions::default()).unwrap_err();
        assert!(e.contains("datum 0"), "{e}");
    }

    /// Table 4.1's 10 °C bitumen (five Kelvin elements, retardation times
    /// spread over many decades) sampled over 0.01–100 rad/s and fitted
    /// with five Kelvin elements: the thesis's SSM criterion ("converged
    /// if the SSM is at most four", §3.2) met by far (below 1e-6), every
    /// modulus within 0.1 %.
    #[test]
    fn table_4_1_is_fitted_with_five_kelvin_elements() {
        let truth = crate::rheology::table_4_1(2);
        let data = sample(&truth, -2.0, 2.0, 30);
        let f = fit(&data, FitOptions::default()).unwrap();
        assert!(f.objective < 1e-6, "SSM {}", f.objective);
        for &(w, g1, g2) in &data {
            let (m1, m2) = f.chain.modulus(w);
            assert!(
                (m1 / g1 - 1.0).abs() < 1e-3 && (m2 / g2 - 1.0).abs() < 1e-3,
                "ω {w}"
            );
        }
    }
}
