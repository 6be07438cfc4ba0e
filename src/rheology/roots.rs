//! The root finder of the relaxation and creep spectra.
//!
//! Both secular functions are monotone between poles known in advance, so
//! bracketed bisection that never evaluates a pole always terminates, and
//! holding a root as pole plus offset keeps relative accuracy where it sits
//! closer to the pole than one rounding unit (see "Numerics" in the
//! `rheology` overview). A new spectrum needs only its secular function,
//! positive left of each root and negative right, and the brackets.

/// A root `q = o + d` of a secular function, held as the pole (or 0) it lies
/// next to, `o`, and the offset `d`, so that `q − o` is exact even where the
/// root is closer to the pole than one rounding unit of `q`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Root {
    o: f64,
    d: f64,
}

impl Root {
    /// A root known directly.
    pub(super) fn at(q: f64) -> Root {
        Root { o: q, d: 0.0 }
    }

    /// The rate `q`.
    pub(super) fn q(self) -> f64 {
        self.o + self.d
    }

    /// `q − p`, exact when `p` is the origin pole.
    pub(super) fn minus(self, p: f64) -> f64 {
        (self.o - p) + self.d
    }
}

/// The root of `f` in `(lo, hi)`, `0 ≤ lo < hi ≤ ∞`, for `f` positive left
/// of the root and negative right of it (the ends are poles or 0 and are
/// never evaluated). A first midpoint test decides which end the root lies
/// next to; the offset from that end is then bisected (see [`bisect`]). With
/// `hi = ∞` the offset from `lo` is doubled until `f` turns negative.
pub(super) fn find_root<F: Fn(Root) -> f64>(f: &F, lo: f64, hi: f64) -> Root {
    let from_lo = |d: f64| f(Root { o: lo, d });
    if hi.is_infinite() {
        let (mut a, mut b) = (0.0, if lo > 0.0 { lo } else { 1.0 });
        for _ in 0..2200 {
            let v = from_lo(b);
            if v <= 0.0 || v.is_nan() {
                break;
            }
            a = b;
            b *= 2.0;
            if !b.is_finite() {
                b = f64::MAX;
                break;
            }
        }
        return Root {
            o: lo,
            d: bisect(&from_lo, a, b),
        };
    }
    let from_hi = |e: f64| -f(Root { o: hi, d: -e });
    let (a, b) = (2.0 * lo, 0.5 * hi);
    if a < b {
        // Next to lo: (lo, 2 lo); next to hi: (hi/2, hi); else plain q in [2 lo, hi/2].
        if lo > 0.0 && from_lo(lo) < 0.0 {
            return Root {
                o: lo,
                d: bisect(&from_lo, 0.0, lo),
            };
        }
        if from_hi(hi - b) < 0.0 {
            let e = bisect(&from_hi, 0.0, hi - b);
            return Root { o: hi, d: -e };
        }
        let plain = |q: f64| f(Root { o: 0.0, d: q });
        return Root {
            o: 0.0,
            d: bisect(&plain, a, b),
        };
    }
    // Narrow bracket (hi ≤ 4 lo): split at the middle.
    let m = lo + 0.5 * (hi - lo);
    let v = from_lo(m - lo);
    if v < 0.0 {
        Root {
            o: lo,
            d: bisect(&from_lo, 0.0, m - lo),
        }
    } else if v > 0.0 {
        Root {
            o: hi,
            d: -bisect(&from_hi, 0.0, hi - m),
        }
    } else {
        Root { o: lo, d: m - lo }
    }
}

/// The sign change of `f` in `(lo, hi)`, `0 ≤ lo < hi`, where `f` is positive
/// left of the root and negative right of it; the ends (possibly poles) are
/// never evaluated. Halving while `lo = 0`, geometric midpoints while
/// `hi > 4 lo`, arithmetic ones after, until no double lies strictly between
/// the ends; returns the evaluated point with the smallest `|f|`.
fn bisect<F: Fn(f64) -> f64>(f: &F, mut lo: f64, mut hi: f64) -> f64 {
    // |f| at the current ends (∞ while an end is an unevaluated pole).
    let (mut flo, mut fhi) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..4000 {
        let m = if lo > 0.0 && hi > 4.0 * lo {
            lo.sqrt() * hi.sqrt()
        } else {
            lo + 0.5 * (hi - lo)
        };
        if !(m > lo && m < hi) {
            break;
        }
        let v = f(m);
        if v > 0.0 {
            (lo, flo) = (m, v);
        } else if v < 0.0 {
            (hi, fhi) = (m, -v);
        } else {
            return m;
        }
    }
    // The root lies between two adjacent doubles (or closer to an end than
    // the smallest double): take the end where |f| is smaller.
    if flo.is_infinite() && fhi.is_infinite() {
        0.5 * lo + 0.5 * hi
    } else if flo <= fhi {
        lo
    } else {
        hi
    }
}
