//! Time–temperature superposition (thesis §3.2, Figs. 3.6–3.12): isotherms
//! of G′ and G″ against the angular frequency ω measured at several
//! temperatures, shifted horizontally onto one master curve at a reference
//! temperature, the WLF equation (thesis eq. 45) fitted to the shift
//! factors, and the master curve at any reference temperature.
//!
//! Conventions: the shift factor a_T of temperature T maps a frequency to
//! the reduced frequency ω_r = a_T·ω at the reference T_r (a_T(T_r) = 1;
//! warmer isotherms have a_T < 1). WLF: log₁₀ a_T = −C₁(T − T_r)/(C₂ + T − T_r).
//!
//! Shifts come from the overlap of adjacent isotherms: |G*| rises with ω on
//! each, so at equal |G*| two isotherms differ by their relative shift in
//! log ω. Each point of one isotherm whose |G*| lies within the other's
//! range gives that difference, the other's log ω being interpolated
//! linearly in (log |G*|, log ω) on its rising envelope (a point below the
//! largest |G*| before it, noise on a flat stretch, is left out of the
//! inversion); the pair's shift is the mean, and the spread of the
//! differences says how well the two overlap. The shifts add up along the
//! temperatures, and the reference fixes the constant. (Matching log |G*|
//! at equal ω instead, vertically, is ill-conditioned where |G*| is flat:
//! it missed Table 4.1's shifts by 0.17 decade.)
//!
//! To match on another quantity (the phase angle, for materials whose
//! |G*| is not monotone), add it beside [`pair_shift`]'s key.

/// One measured point: temperature, angular frequency, G′, G″.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Temperature.
    pub temperature: f64,
    /// Angular frequency (rad per unit time).
    pub omega: f64,
    /// Storage modulus G′.
    pub g1: f64,
    /// Loss modulus G″.
    pub g2: f64,
}

impl Point {
    /// |G*|.
    pub fn gabs(&self) -> f64 {
        self.g1.hypot(self.g2)
    }
}

/// The points of one temperature, by rising frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct Isotherm {
    /// Temperature.
    pub temperature: f64,
    /// Points, by rising ω.
    pub points: Vec<Point>,
}

/// Reads `temperature, omega, G', G''` rows (commas, semicolons or blanks
/// between the numbers; a first line that is not numbers is a header; `#`
/// starts a comment). Errors name the line and the value.
pub fn read_csv(text: &str) -> Result<Vec<Point>, String> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let words: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|w| !w.is_empty())
            .collect();
        let nums: Vec<Option<f64>> = words.iter().map(|w| w.parse::<f64>().ok()).collect();
        if out.is_empty() && nums.iter().all(|x| x.is_none()) {
            continue; // the header
        }
        if words.len() != 4 {
            return Err(format!(
                "line {}: expected 4 columns (temperature, omega, G', G''), got {}: '{line}'",
                k + 1,
                words.len()
            ));
        }
        let mut v = [0.0; 4];
        for (j, (w, x)) in words.iter().zip(&nums).enumerate() {
            match x {
                Some(x) if x.is_finite() => v[j] = *x,
                _ => {
                    return Err(format!(
                        "line {}: column {} ('{w}') is not a finite number",
                        k + 1,
                        j + 1
                    ))
                }
            }
        }
        out.push(Point {
            temperature: v[0],
            omega: v[1],
            g1: v[2],
            g2: v[3],
        });
    }
    if out.is_empty() {
        return Err("no data rows".to_string());
    }
    Ok(out)
}

/// Groups points into isotherms by temperature (rising), each by rising
/// frequency. Each isotherm needs two points or more, at distinct ω, with
/// ω > 0 and |G*| > 0.
pub fn isotherms(points: &[Point]) -> Result<Vec<Isotherm>, String> {
    let mut temps: Vec<f64> = points.iter().map(|p| p.temperature).collect();
    temps.sort_by(f64::total_cmp);
    temps.dedup();
    let mut out = Vec::new();
    for t in temps {
        let mut pts: Vec<Point> = points
            .iter()
            .filter(|p| p.temperature == t)
            .copied()
            .collect();
        pts.sort_by(|a, b| a.omega.total_cmp(&b.omega));
        if pts.len() < 2 {
            return Err(format!(
                "the isotherm at {t} has {} point(s); at least 2 are needed",
                pts.len()
            ));
        }
        for p in &pts {
            let finite = p.omega.is_finite() && p.gabs().is_finite();
            if !finite || p.omega <= 0.0 || p.gabs() <= 0.0 {
                return Err(format!(
                    "the isotherm at {t}: ω and |G*| must be positive and finite (ω {}, G' {}, G'' {})",
                    p.omega, p.g1, p.g2
                ));
            }
        }
        if let Some(w) = pts.windows(2).find(|w| w[1].omega == w[0].omega) {
            return Err(format!(
                "the isotherm at {t} has two points at ω {:e}",
                w[0].omega
            ));
        }
        out.push(Isotherm {
            temperature: t,
            points: pts,
        });
    }
    if out.len() < 2 {
        return Err(format!(
            "{} temperature(s): superposition needs at least 2 isotherms",
            out.len()
        ));
    }
    Ok(out)
}

/// log ω of isotherm `iso` at log |G*| = `y`, linear between the points
/// of its rising envelope (None outside its range).
fn log_omega_at(iso: &Isotherm, y: f64) -> Option<f64> {
    // The rising envelope: a point below the largest |G*| so far (noise on
    // a flat stretch) is left out of the inversion.
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(iso.points.len());
    for p in &iso.points {
        let k = (p.gabs().log10(), p.omega.log10());
        if pts.last().is_none_or(|l| k.0 > l.0) {
            pts.push(k);
        }
    }
    if pts.len() < 2 {
        return None;
    }
    if y < pts[0].0 || y > pts[pts.len() - 1].0 {
        return None;
    }
    let k = pts.partition_point(|p| p.0 < y).clamp(1, pts.len() - 1);
    let ((y0, x0), (y1, x1)) = (pts[k - 1], pts[k]);
    Some(x0 + (x1 - x0) * (y - y0) / (y1 - y0))
}

/// The shift of isotherm `b` relative to `a`, log₁₀ a_T(b) − log₁₀ a_T(a),
/// and the spread (standard deviation, in decades) of the point-wise
/// differences; an error when their |G*| ranges do not overlap.
pub fn pair_shift(a: &Isotherm, b: &Isotherm) -> Result<(f64, f64, usize), String> {
    let mut d = Vec::new();
    for p in &b.points {
        if let Some(x) = log_omega_at(a, p.gabs().log10()) {
            d.push(x - p.omega.log10());
        }
    }
    for p in &a.points {
        if let Some(x) = log_omega_at(b, p.gabs().log10()) {
            d.push(p.omega.log10() - x);
        }
    }
    if d.is_empty() {
        return Err(format!(
            "the isotherms at {} and {} do not overlap in |G*|: measure a wider frequency range or closer temperatures",
            a.temperature, b.temperature
        ));
    }
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    Ok((mean, sd, d.len()))
}

/// WLF parameters at a reference temperature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wlf {
    /// C₁.
    pub c1: f64,
    /// C₂ (temperature units).
    pub c2: f64,
    /// Reference temperature.
    pub t_ref: f64,
}

impl Wlf {
    /// log₁₀ a_T at temperature `t`.
    pub fn log_at(&self, t: f64) -> f64 {
        let dt = t - self.t_ref;
        -self.c1 * dt / (self.c2 + dt)
    }
    /// The same law referred to another temperature (exact: C₂′ = C₂ + T′ −
    /// T_r, C₁′ = C₁C₂/C₂′).
    pub fn at_reference(&self, t_ref: f64) -> Wlf {
        let c2 = self.c2 + t_ref - self.t_ref;
        Wlf {
            c1: self.c1 * self.c2 / c2,
            c2,
            t_ref,
        }
    }
}

/// Fits WLF at `t_ref` to shifts `(T, log₁₀ a_T)` that are 0 at `t_ref`:
/// the straight line (T − T_r)/log a_T = −C₂/C₁ − (T − T_r)/C₁ through the
/// other points, then Gauss–Newton steps on the residuals of log a_T.
/// Returns the law and the root-mean-square residual in decades.
pub fn fit_wlf(shifts: &[(f64, f64)], t_ref: f64) -> Result<(Wlf, f64), String> {
    let pts: Vec<(f64, f64)> = shifts
        .iter()
        .map(|&(t, a)| (t - t_ref, a))
        .filter(|&(dt, a)| dt != 0.0 && a != 0.0)
        .collect();
    if pts.len() < 2 {
        return Err(format!(
            "WLF needs shifts at 2 temperatures besides the reference, got {}",
            pts.len()
        ));
    }
    let n = pts.len() as f64;
    let (sx, sy) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), &(dt, la)| (a + dt, b + dt / la));
    let (mx, my) = (sx / n, sy / n);
    let (sxx, sxy) = pts.iter().fold((0.0, 0.0), |(a, b), &(dt, la)| {
        (a + (dt - mx).powi(2), b + (dt - mx) * (dt / la - my))
    });
    if sxx <= 0.0 || sxy == 0.0 || !(sxx.is_finite() && sxy.is_finite()) {
        return Err("the shifts do not determine C1 and C2".to_string());
    }
    let slope = sxy / sxx;
    let icpt = my - slope * mx;
    let (mut c1, mut c2) = (-1.0 / slope, icpt / slope);
    // Gauss–Newton on r = a − (−c1 dt/(c2 + dt)).
    let resid = |c1: f64, c2: f64| -> f64 {
        pts.iter()
            .map(|&(dt, a)| (a + c1 * dt / (c2 + dt)).powi(2))
            .sum::<f64>()
    };
    for _ in 0..20 {
        let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &(dt, a) in &pts {
            let den = c2 + dt;
            let r = a + c1 * dt / den;
            let j1 = dt / den; // ∂r/∂c1
            let j2 = -c1 * dt / (den * den); // ∂r/∂c2
            a11 += j1 * j1;
            a12 += j1 * j2;
            a22 += j2 * j2;
            b1 += j1 * r;
            b2 += j2 * r;
        }
        let det = a11 * a22 - a12 * a12;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        let d1 = -(a22 * b1 - a12 * b2) / det;
        let d2 = -(a11 * b2 - a12 * b1) / det;
        let before = resid(c1, c2);
        let mut step = 1.0;
        while step > 1e-6 && resid(c1 + step * d1, c2 + step * d2) > before {
            step *= 0.5;
        }
        if step <= 1e-6 {
            break;
        }
        c1 += step * d1;
        c2 += step * d2;
        if (d1 * step).abs() <= 1e-14 * c1.abs() && (d2 * step).abs() <= 1e-14 * c2.abs() {
            break;
        }
    }
    if !(c1.is_finite() && c2.is_finite()) {
        return Err("the WLF fit did not converge".to_string());
    }
    let all: Vec<(f64, f64)> = shifts.to_vec();
    let w = Wlf { c1, c2, t_ref };
    let rms = (all
        .iter()
        .map(|&(t, a)| (a - w.log_at(t)).powi(2))
        .sum::<f64>()
        / all.len() as f64)
        .sqrt();
    Ok((w, rms))
}

/// The superposition of a set of isotherms at a reference temperature.
#[derive(Clone, Debug, PartialEq)]
pub struct Superposition {
    /// Per isotherm: temperature, log₁₀ a_T at the reference, and the
    /// spread of its overlap with the colder neighbour (0 for the first).
    pub shifts: Vec<(f64, f64, f64)>,
    /// WLF fitted to the shifts, at the reference, with the
    /// root-mean-square residual of log a_T in decades (None with two
    /// isotherms: two shifts do not determine C₁ and C₂).
    pub wlf: Option<(Wlf, f64)>,
    /// The master curve: every point at its reduced frequency a_T·ω, by
    /// rising reduced frequency.
    pub master: Vec<Point>,
}

/// Shifts the isotherms onto `t_ref`: measured shifts where `t_ref` is an
/// isotherm's temperature; else the shifts are referred to the middle
/// isotherm, WLF is fitted there and carried to `t_ref` exactly, and
/// every shift is offset by the law's log a_T(t_ref).
pub fn superpose(isos: &[Isotherm], t_ref: f64) -> Result<Superposition, String> {
    if !t_ref.is_finite() {
        return Err(format!(
            "the reference temperature must be finite, got {t_ref}"
        ));
    }
    let mut cum = vec![0.0; isos.len()];
    let mut spread = vec![0.0; isos.len()];
    for k in 1..isos.len() {
        let (s, sd, _) = pair_shift(&isos[k - 1], &isos[k])?;
        cum[k] = cum[k - 1] + s;
        spread[k] = sd;
    }
    let base = isos
        .iter()
        .position(|i| i.temperature == t_ref)
        .unwrap_or(isos.len() / 2);
    let t0 = isos[base].temperature;
    let rel: Vec<(f64, f64)> = isos
        .iter()
        .zip(&cum)
        .map(|(i, c)| (i.temperature, c - cum[base]))
        .collect();
    let fit = if isos.len() >= 3 {
        Some(fit_wlf(&rel, t0)?)
    } else {
        None
    };
    let offset = match (&fit, t0 == t_ref) {
        (_, true) => 0.0,
        (Some((w0, _)), false) => w0.log_at(t_ref),
        (None, false) => {
            return Err(format!(
                "the reference {t_ref} is none of the isotherms' temperatures, and two isotherms do not determine a WLF law to carry the shifts there"
            ))
        }
    };
    let wlf = fit.map(|(w0, rms)| (w0.at_reference(t_ref), rms));
    let shifts: Vec<(f64, f64, f64)> = rel
        .iter()
        .zip(&spread)
        .map(|(&(t, a), &sd)| (t, a - offset, sd))
        .collect();
    let mut master: Vec<Point> = isos
        .iter()
        .zip(&shifts)
        .flat_map(|(i, &(_, la, _))| {
            let f = 10f64.powf(la);
            i.points.iter().map(move |p| Point {
                omega: p.omega * f,
                ..*p
            })
        })
        .collect();
    master.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    Ok(Superposition {
        shifts,
        wlf,
        master,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rheology::table_4_1;

    /// Isotherms of Table 4.1's bitumen (0 °C column as the master curve
    /// at T_r = 10) under a known WLF law, 15 frequencies over 0.1–100
    /// rad/s per temperature.
    fn synthetic(w: Wlf, temps: &[f64]) -> Vec<Point> {
        let chain = table_4_1(1);
        let mut out = Vec::new();
        for &t in temps {
            let at = 10f64.powf(w.log_at(t));
            for k in 0..15 {
                let omega = 10f64.powf(-1.0 + 3.0 * k as f64 / 14.0);
                let (g1, g2) = chain.modulus(omega * at);
                out.push(Point {
                    temperature: t,
                    omega,
                    g1,
                    g2,
                });
            }
        }
        out
    }

    /// The shifts of exact isotherms come back within 0.01 decade of the
    /// law that made them (the error is the linear interpolation's between
    /// points a fifth of a decade apart), WLF's C₁ and C₂ within 2 %, and
    /// its residual below 0.01 decade; a reference between the isotherms
    /// gives the same law carried there.
    #[test]
    fn superposition_recovers_the_wlf_law_of_synthetic_isotherms() {
        let truth = Wlf {
            c1: 19.0,
            c2: 92.0,
            t_ref: 10.0,
        };
        let temps = [-10.0, 0.0, 10.0, 20.0, 30.0, 40.0];
        let isos = isotherms(&synthetic(truth, &temps)).unwrap();
        assert_eq!(isos.len(), 6);
        let s = superpose(&isos, 10.0).unwrap();
        for &(t, la, _) in &s.shifts {
            assert!(
                (la - truth.log_at(t)).abs() < 1e-2,
                "T {t}: {la} vs {}",
                truth.log_at(t)
            );
        }
        let (w, rms) = s.wlf.unwrap();
        assert!((w.c1 / truth.c1 - 1.0).abs() < 2e-2, "{w:?}");
        assert!((w.c2 / truth.c2 - 1.0).abs() < 2e-2, "{w:?}");
        assert!(rms < 1e-2, "{rms}");
        assert_eq!(s.master.len(), 90);
        assert!(s.master.windows(2).all(|w| w[0].omega <= w[1].omega));
        // Referred to 25 (no isotherm there): the law carried exactly.
        let s25 = superpose(&isos, 25.0).unwrap();
        let want = truth.at_reference(25.0);
        let (w25, _) = s25.wlf.unwrap();
        assert!((w25.c1 / want.c1 - 1.0).abs() < 2e-2, "{w25:?} vs {want:?}");
        for &(t, la, _) in &s25.shifts {
            assert!((la - want.log_at(t)).abs() < 2e-2, "T {t}: {la}");
        }
    }

    /// Carrying WLF to another reference and back is the identity, and
    /// log a_T there is the difference of the original law's values.
    #[test]
    fn wlf_reference_change_is_exact() {
        let w = Wlf {
            c1: 19.0,
            c2: 92.0,
            t_ref: 10.0,
        };
        let v = w.at_reference(-5.0);
        for t in [-20.0, 0.0, 15.0, 60.0] {
            let want = w.log_at(t) - w.log_at(-5.0);
            assert!((v.log_at(t) - want).abs() < 1e-12, "{t}");
        }
        let back = v.at_reference(10.0);
        assert!((back.c1 - w.c1).abs() < 1e-12 && (back.c2 - w.c2).abs() < 1e-12);
    }

    /// Bad data is refused with the line, the temperature or the pair.
    #[test]
    fn bad_data_names_what_is_wrong() {
        let e = read_csv("T,w,G1,G2\n10,1,2\n").unwrap_err();
        assert!(e.contains("line 2") && e.contains("4 columns"), "{e}");
        let e = read_csv("10,1,2,x\n").unwrap_err();
        assert!(e.contains("line 1") && e.contains("'x'"), "{e}");
        assert!(read_csv("T,w,G1,G2\n").unwrap_err().contains("no data"));
        let p = |t: f64, w: f64, g: f64| Point {
            temperature: t,
            omega: w,
            g1: g,
            g2: g,
        };
        let e = isotherms(&[p(0.0, 1.0, 1.0), p(0.0, 2.0, 2.0), p(10.0, 1.0, 1.0)]).unwrap_err();
        assert!(e.contains("at 10") && e.contains("1 point"), "{e}");
        let e = isotherms(&[p(0.0, 1.0, 2.0), p(0.0, 1.0, 1.0)]).unwrap_err();
        assert!(e.contains("two points at"), "{e}");
        let isos = isotherms(&[
            p(0.0, 1.0, 100.0),
            p(0.0, 2.0, 200.0),
            p(10.0, 1.0, 1.0),
            p(10.0, 2.0, 2.0),
        ])
        .unwrap();
        let e = superpose(&isos, 0.0).unwrap_err();
        assert!(e.contains("do not overlap"), "{e}");
        let csv = "# bitumen\ntemperature omega g1 g2\n0 1 1e5 2e5\n0 10 1e6 1e6\n";
        assert_eq!(read_csv(csv).unwrap().len(), 2);
    }
}
