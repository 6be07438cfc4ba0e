//! Property tables of contact models: where each property lives in a
//! contact's slot row, its kind, range and inheritance rule, the generic
//! setter and getter, and inheritance from the ends' surface properties
//! (reference §5.5).
//!
//! A new kind of value is a [`PropKind`] variant with its width, and its
//! case in [`set_prop_generic`] and [`get_prop_generic`]; a new inheritance
//! rule is an [`InheritRule`] variant and its case in [`inherit_combine`].

use crate::math::Vec2;

/// What kind of value a property holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PropKind {
    /// A real number (one slot).
    Real,
    /// An integer stored in one slot.
    Integer,
    /// A boolean stored as 0/1 in one slot.
    Boolean,
    /// A 2D vector (two slots).
    Vector,
    /// A list of up to `n` reals: a count slot, then `n` value slots
    /// (`gb_knk 4.7e7 4.6e6 ...`).
    List(usize),
}

/// How an inheritable property combines the surface properties of the two ends
/// (reference §5.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InheritRule {
    /// Series stiffness k₁k₂/(k₁+k₂); the non-zero one when the other is zero.
    Series,
    /// The smaller value, negatives clipped to zero (friction).
    Min,
    /// Combined by the model's own [`super::ContactModel::inherit`] (e.g.
    /// Hertz's G and ν, which combine as a pair); the generic rule skips it.
    ByModel,
}

/// Where a property lives in the slot row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PropDef {
    /// Property name as typed by the user (matched exactly, case-insensitive).
    pub name: &'static str,
    /// Another accepted spelling ("" = none), e.g. `bur_fric` for `fric`.
    pub alias: &'static str,
    /// Value kind.
    pub kind: PropKind,
    /// Default value (both components for vectors).
    pub default: f64,
    /// Read-only properties report state and cannot be set.
    pub read_only: bool,
    /// Inheritance rule if the property is inheritable.
    pub inherit: Option<InheritRule>,
    /// First slot of the value.
    pub offset: usize,
    /// Smallest value accepted when set (None: any finite value).
    pub min: Option<f64>,
    /// Largest value accepted when set.
    pub max: Option<f64>,
    /// Short description for `help`.
    pub help: &'static str,
}

impl PropDef {
    /// A settable, non-inheritable property with default 0 and no range;
    /// the model tables adjust the rest with struct update syntax.
    pub const fn new(
        name: &'static str,
        kind: PropKind,
        offset: usize,
        help: &'static str,
    ) -> PropDef {
        PropDef {
            name,
            alias: "",
            kind,
            default: 0.0,
            read_only: false,
            inherit: None,
            offset,
            min: None,
            max: None,
            help,
        }
    }
    /// Number of slots the value occupies.
    pub fn width(&self) -> usize {
        match self.kind {
            PropKind::Vector => 2,
            PropKind::List(n) => 1 + n,
            _ => 1,
        }
    }
}

/// A property value as commands and scripts see it.
#[derive(Clone, Debug, PartialEq)]
pub enum PropValue {
    /// Real number.
    Real(f64),
    /// Integer.
    Int(i64),
    /// Boolean.
    Bool(bool),
    /// Vector.
    Vec(Vec2),
    /// List of reals.
    List(Vec<f64>),
}

impl PropValue {
    /// The value as a real number, when it is scalar.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            PropValue::Real(v) => Some(v),
            PropValue::Int(i) => Some(i as f64),
            PropValue::Bool(b) => Some(if b { 1.0 } else { 0.0 }),
            PropValue::Vec(_) => None,
            PropValue::List(ref v) if v.len() == 1 => Some(v[0]),
            PropValue::List(_) => None,
        }
    }
}

impl std::fmt::Display for PropValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PropValue::Real(v) => write!(f, "{v}"),
            PropValue::Int(v) => write!(f, "{v}"),
            PropValue::Bool(v) => write!(f, "{v}"),
            PropValue::Vec(v) => write!(f, "({}, {})", v.x, v.y),
            PropValue::List(v) => {
                let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                write!(f, "[{}]", items.join(", "))
            }
        }
    }
}

/// Property index by name or alias (case-insensitive, exact).
pub fn find_prop(props: &[PropDef], name: &str) -> Option<usize> {
    props.iter().position(|p| {
        p.name.eq_ignore_ascii_case(name)
            || (!p.alias.is_empty() && p.alias.eq_ignore_ascii_case(name))
    })
}

/// Default property setter: kind check, range check, store.
pub fn set_prop_generic(
    props: &[PropDef],
    s: &mut [f64],
    idx: usize,
    v: &PropValue,
) -> Result<(), String> {
    let p = &props[idx];
    if p.read_only {
        return Err(format!("property {} is read-only", p.name));
    }
    match (p.kind, v) {
        (PropKind::Vector, PropValue::Vec(w)) => {
            if !w.is_finite() {
                return Err(format!("property {} must be finite", p.name));
            }
            s[p.offset] = w.x;
            s[p.offset + 1] = w.y;
            Ok(())
        }
        (PropKind::Vector, _) => Err(format!("property {} expects a vector (x,y)", p.name)),
        (PropKind::List(max), v) => {
            let vals: Vec<f64> = match v {
                PropValue::List(l) => l.clone(),
                PropValue::Vec(_) => {
                    return Err(format!("property {} expects a list of numbers", p.name))
                }
                other => vec![other.as_f64().unwrap_or(f64::NAN)],
            };
            if vals.len() > max {
                return Err(format!(
                    "property {} takes at most {max} values, got {}",
                    p.name,
                    vals.len()
                ));
            }
            for (i, &x) in vals.iter().enumerate() {
                if !x.is_finite() {
                    return Err(format!(
                        "property {} value {} must be a finite number",
                        p.name,
                        i + 1
                    ));
                }
                if let Some(m) = p.min {
                    if x < m {
                        return Err(format!(
                            "property {} values must be >= {m}, got {x} (value {})",
                            p.name,
                            i + 1
                        ));
                    }
                }
                if let Some(m) = p.max {
                    if x > m {
                        return Err(format!(
                            "property {} values must be <= {m}, got {x} (value {})",
                            p.name,
                            i + 1
                        ));
                    }
                }
            }
            s[p.offset] = vals.len() as f64;
            for k in 0..max {
                s[p.offset + 1 + k] = vals.get(k).copied().unwrap_or(0.0);
            }
            Ok(())
        }
        (_, PropValue::Vec(_)) => Err(format!("property {} expects a number", p.name)),
        (_, PropValue::List(l)) if l.len() != 1 => Err(format!(
            "property {} expects one number, got a list of {}",
            p.name,
            l.len()
        )),
        (kind, v) => {
            let x = v.as_f64().unwrap_or(f64::NAN);
            if !x.is_finite() {
                return Err(format!("property {} must be a finite number", p.name));
            }
            if kind == PropKind::Integer && x.fract() != 0.0 {
                return Err(format!("property {} expects an integer, got {x}", p.name));
            }
            if kind == PropKind::Boolean && x != 0.0 && x != 1.0 {
                return Err(format!(
                    "property {} expects true/false (0/1), got {x}",
                    p.name
                ));
            }
            if let (PropKind::Integer, Some(lo), Some(hi)) = (kind, p.min, p.max) {
                if x < lo || x > hi {
                    return Err(format!(
                        "property {} must be an integer from {lo} to {hi} ({}), got {x}",
                        p.name, p.help
                    ));
                }
            }
            if let Some(m) = p.min {
                if x < m {
                    return Err(format!("property {} must be >= {m}, got {x}", p.name));
                }
            }
            if let Some(m) = p.max {
                if x > m {
                    return Err(format!("property {} must be <= {m}, got {x}", p.name));
                }
            }
            s[p.offset] = x;
            Ok(())
        }
    }
}

/// Default property getter.
pub fn get_prop_generic(props: &[PropDef], s: &[f64], idx: usize) -> PropValue {
    let p = &props[idx];
    match p.kind {
        PropKind::Real => PropValue::Real(s[p.offset]),
        PropKind::Integer => PropValue::Int(s[p.offset] as i64),
        PropKind::Boolean => PropValue::Bool(s[p.offset] != 0.0),
        PropKind::Vector => PropValue::Vec(Vec2::new(s[p.offset], s[p.offset + 1])),
        PropKind::List(max) => {
            let n = (s[p.offset].max(0.0) as usize).min(max);
            PropValue::List(s[p.offset + 1..p.offset + 1 + n].to_vec())
        }
    }
}

/// Combines two surface values by an inheritance rule (reference §5.5);
/// `ByModel` properties are combined by their model, so here they take the
/// smaller value (unused by the host).
pub fn inherit_combine(rule: InheritRule, a: f64, b: f64) -> f64 {
    match rule {
        InheritRule::Series => {
            if a != 0.0 && b != 0.0 {
                a * b / (a + b)
            } else if a != 0.0 {
                a
            } else {
                b
            }
        }
        InheritRule::Min => a.max(0.0).min(b.max(0.0)),
        InheritRule::ByModel => a.min(b),
    }
}

/// The surface properties of a contact's two ends (`ball property`,
/// `wall property`), as inheritance sees them.
pub trait EndProps {
    /// The values of surface property `name` at end 1 and end 2, when both
    /// ends have it.
    fn pair(&self, name: &str) -> Option<(f64, f64)>;
}

/// The generic inheritance of a row (reference §5.5): each property with a
/// `Series` or `Min` rule whose bit is on in `mask` takes the combined
/// values of both ends, if both have it. Values go through the model's
/// `set_prop`, so range checks (and a plugin's `prop_changed`) apply; a
/// refused value leaves its slot as it was, every other value is applied,
/// and the first refusal is returned.
pub fn inherit_generic<M: super::ContactModel + ?Sized>(
    m: &M,
    s: &mut [f64],
    mask: u64,
    ends: &dyn EndProps,
) -> Result<(), String> {
    let mut refused = Ok(());
    for (i, p) in m.props().iter().enumerate() {
        let Some(rule) = p.inherit else { continue };
        if i >= 64 || mask & (1 << i) == 0 || rule == InheritRule::ByModel {
            continue;
        }
        if let Some((a, b)) = ends.pair(p.name) {
            let v = PropValue::Real(inherit_combine(rule, a, b));
            if let Err(e) = m.set_prop(s, i, &v) {
                if refused.is_ok() {
                    refused = Err(format!(
                        "the value of {} inherited from the ball/wall properties is refused: {e}",
                        p.name
                    ));
                }
            }
        }
    }
    refused
}

/// Checks that a property table fits a row of `slots` slots with no two
/// properties sharing a slot; the error names the property.
pub fn check_table(props: &[PropDef], slots: usize) -> Result<(), String> {
    let mut owner: Vec<Option<&str>> = vec![None; slots];
    for p in props {
        if p.offset + p.width() > slots {
            return Err(format!(
                "property {} (slots {}..{}) lies outside the {slots} slots of a row",
                p.name,
                p.offset,
                p.offset + p.width()
            ));
        }
        for (k, o) in owner.iter_mut().enumerate().skip(p.offset).take(p.width()) {
            if let Some(o) = o {
                return Err(format!("properties {o} and {} share slot {k}", p.name));
            }
            *o = Some(p.name);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn series_and_min() {
        assert_eq!(inherit_combine(InheritRule::Series, 2.0, 2.0), 1.0);
        assert_eq!(inherit_combine(InheritRule::Series, 0.0, 3.0), 3.0);
        assert_eq!(inherit_combine(InheritRule::Min, 0.3, -1.0), 0.0);
        assert_eq!(inherit_combine(InheritRule::Min, 0.3, 0.5), 0.3);
    }
    #[test]
    fn tables_that_overlap_or_overflow_are_refused() {
        let a = PropDef::new("a", PropKind::Vector, 0, "");
        let b = PropDef::new("b", PropKind::Real, 1, "");
        let c = PropDef::new("c", PropKind::List(3), 2, "");
        assert_eq!(
            check_table(&[a, b], 4),
            Err("properties a and b share slot 1".into())
        );
        assert!(check_table(&[a, c], 6).is_ok());
        assert!(check_table(&[a, c], 5)
            .unwrap_err()
            .contains("lies outside"));
    }
}
