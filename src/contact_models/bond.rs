//! What PFC's bonded models share (`linearcbond`, `linearpbond`): the bond
//! states, the `bond`/`unbond` methods and their gap interval (reference
//! §5.3), and the record of a break that the `bond_break` event passes.
//!
//! A bonded model keeps its state in one slot (`cb_state`/`pb_state`,
//! values [`state`]) and a break record of [`BREAK_SLOTS`] slots; it answers
//! [`super::ContactModel::persists`] while bonded, so the search keeps the
//! contact however far its ends move apart, and raises
//! [`super::event::CUSTOM0`] (`bond_break`) on the step the bond fails.
//! A new bonded model reuses [`BOND`], [`UNBOND`], [`gap_interval`],
//! [`record_break`] and [`break_values`].

use super::MethodDef;

/// Values of a bond state slot (reference §6.3: PFC's `pb_state` table).
pub mod state {
    /// Never bonded (or unbonded by the `unbond` method).
    pub const NONE: f64 = 0.0;
    /// Broken in tension.
    pub const TENSION: f64 = 1.0;
    /// Broken in shear.
    pub const SHEAR: f64 = 2.0;
    /// Bonded.
    pub const BONDED: f64 = 3.0;
}

/// `bond gap g1 [g2]`: bonds a contact whose gap is in the interval
/// ([`gap_interval`]).
pub const BOND: MethodDef = MethodDef {
    name: "bond",
    args: &["gap", "gap-upper"],
    help: "bond the contact if its gap is in (-inf, g1] (gap g1; default g1 = 0) or in [g1, g2] \
           (gap g1 g2); the bond starts with no force",
};

/// `unbond gap g1 [g2]`: the same interval, the bond removed (state 0).
pub const UNBOND: MethodDef = MethodDef {
    name: "unbond",
    args: &["gap", "gap-upper"],
    help: "remove the bond (state 0, bond force zero) if the gap is in the interval of bond",
};

/// Runs `bond` (`bond` true) or `unbond` on a contact of gap `gap`: the
/// state slot `state_slot` becomes bonded or never-bonded when the gap is
/// in the interval of `args`; returns whether it was in it.
pub fn bond_or_unbond(
    s: &mut [f64],
    state_slot: usize,
    bond: bool,
    args: &[Option<f64>],
    gap: f64,
) -> Result<bool, String> {
    let iv = gap_interval(args)?;
    let hit = in_interval(gap, iv);
    if hit {
        s[state_slot] = if bond { state::BONDED } else { state::NONE };
    }
    Ok(hit)
}

/// `linear`'s methods (`deformability`, `restitution`) on the linear
/// prefix of a bonded model's row, errors naming `model`.
pub fn linear_method(
    model: &str,
    s: &mut [f64],
    idx: usize,
    args: &[Option<f64>],
    geom: &super::EndGeometry,
) -> Result<u64, String> {
    use super::ContactModel;
    super::linear::Linear
        .method(&mut s[..super::linear::slot::COUNT], idx, args, geom)
        .map_err(|e| e.replace("linear has", &format!("{model} has")))
}

/// The gap interval of `bond`/`unbond` (reference §5.3): (−∞, g1] with one
/// value, [g1, g2] with two, (−∞, 0] with none.
pub fn gap_interval(args: &[Option<f64>]) -> Result<(f64, f64), String> {
    let g1 = args.first().copied().flatten();
    let g2 = args.get(1).copied().flatten();
    match (g1, g2) {
        (None, None) => Ok((f64::NEG_INFINITY, 0.0)),
        (Some(a), None) | (None, Some(a)) => Ok((f64::NEG_INFINITY, a)),
        (Some(a), Some(b)) if a <= b => Ok((a, b)),
        (Some(a), Some(b)) => Err(format!(
            "gap {a} {b}: the lower gap must not exceed the upper one"
        )),
    }
}

/// Whether `gap` is in the interval of [`gap_interval`].
pub fn in_interval(gap: f64, (lo, hi): (f64, f64)) -> bool {
    gap >= lo && gap <= hi
}

/// Slots of a break record: strength exceeded, bond strain energy, normal
/// force (compression positive) and shear force at failure.
pub const BREAK_SLOTS: usize = 4;

/// Writes a break record at `base`.
#[inline]
pub fn record_break(s: &mut [f64], base: usize, strength: f64, energy: f64, fn_: f64, fs: f64) {
    s[base] = strength;
    s[base + 1] = energy;
    s[base + 2] = fn_;
    s[base + 3] = fs;
}

/// The values `bond_break` passes after the contact (as PFC's
/// `bond_break` array, reference §9): mode (1 tension, 2 shear), the
/// strength exceeded, the bond strain energy at failure, then the normal
/// and shear force at failure.
pub fn break_values(s: &[f64], state_slot: usize, base: usize) -> Vec<f64> {
    let mut v = vec![s[state_slot]];
    v.extend_from_slice(&s[base..base + BREAK_SLOTS]);
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals() {
        assert_eq!(
            gap_interval(&[None, None]).unwrap(),
            (f64::NEG_INFINITY, 0.0)
        );
        assert_eq!(gap_interval(&[Some(1e-4), None]).unwrap().1, 1e-4);
        assert_eq!(gap_interval(&[Some(0.0), Some(2e-4)]).unwrap(), (0.0, 2e-4));
        let e = gap_interval(&[Some(2e-4), Some(0.0)]).unwrap_err();
        assert!(e.contains("lower gap"), "{e}");
        let i = gap_interval(&[Some(0.0), Some(2e-4)]).unwrap();
        assert!(in_interval(1e-4, i) && !in_interval(-1e-6, i) && !in_interval(3e-4, i));
        assert!(in_interval(-1.0, gap_interval(&[]).unwrap()));
    }
}
