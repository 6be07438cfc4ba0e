//! FISH intrinsics as native rhai functions: `ball.pos.x(bp)` is
//! `__fx_ball_pos_x(bp)`, its setter `__fx_ball_pos_x_set(bp, v)`.
//!
//! The body quantities come from the quantity tables (`ball.vel.x`,
//! `wall.force.contact.y`, `contact.force.normal`, …: the table's script
//! name with `.` for `_`), the rest are written here. Also here: the helpers
//! the translation calls (`__fb` truth, `__frange` loops, `__feach`,
//! `__fidx`/`__fset` 1-based indexing, `__fs` exact values in commands) and
//! FISH's values: matrices and tables.
//!
//! Adding an intrinsic: one `get!`/`set!` line in the section of its
//! namespace; [`catalog`] then knows it, so the translator accepts it.

use crate::math::Vec2;
use crate::model::contact::ContactKind;
use crate::model::quantity;
use crate::model::World;
use crate::script::api::{
    self, ball_index, num, vecv, wall_index, BallRef, ContactRef, Handle, MeasureRef, WallRef, R,
};
use crate::script::{lock_world, Shared};
use rhai::{Array, Dynamic, Engine, Map, FLOAT, INT};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, OnceLock};

/// A FISH matrix (`matrix(2, 2)`, `measure.stress(mp)`), indexed from 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Values, row by row.
    pub v: Vec<f64>,
}

impl Matrix {
    fn zeros(rows: usize, cols: usize) -> Matrix {
        Matrix {
            rows,
            cols,
            v: vec![0.0; rows * cols],
        }
    }
    fn tensor(t: crate::model::records::measure::Tensor2) -> Matrix {
        Matrix {
            rows: 2,
            cols: 2,
            v: vec![t.xx, t.xy, t.xy, t.yy],
        }
    }
    fn zip(&self, o: &Matrix, f: impl Fn(f64, f64) -> f64) -> R<Matrix> {
        if (self.rows, self.cols) != (o.rows, o.cols) {
            return Err(format!(
                "matrix sizes differ: {}x{} and {}x{}",
                self.rows, self.cols, o.rows, o.cols
            )
            .into());
        }
        Ok(Matrix {
            rows: self.rows,
            cols: self.cols,
            v: self.v.iter().zip(&o.v).map(|(a, b)| f(*a, *b)).collect(),
        })
    }
}

/// FISH tables (`table.x(1, n)`, `history export … table 1`): named lists
/// of (x, y) points.
pub type Tables = BTreeMap<String, Vec<(f64, f64)>>;

static CATALOG: OnceLock<BTreeSet<String>> = OnceLock::new();

/// Whether intrinsic `name` exists as a getter, or with `set`, a setter.
pub fn known(name: &str, set: bool) -> bool {
    let name = &*super::translate::canonical_intrinsic(name);
    CATALOG.get().is_some_and(|c| {
        if set {
            c.contains(&format!("{name}="))
        } else {
            c.contains(name)
        }
    })
}

/// Every intrinsic's FISH name (setters end in `=`), for docs and help.
pub fn catalog() -> Vec<String> {
    CATALOG
        .get()
        .map(|c| c.iter().cloned().collect())
        .unwrap_or_default()
}

struct Reg<'e> {
    e: &'e mut Engine,
    names: BTreeSet<String>,
}

macro_rules! get {
    ($r:expr, $name:expr, $f:expr) => {{
        let n: &str = $name;
        $r.names.insert(n.to_string());
        $r.e.register_fn($crate::fish::translate::intrinsic_fn(n, false), $f);
    }};
}
macro_rules! set {
    ($r:expr, $name:expr, $f:expr) => {{
        let n: &str = $name;
        $r.names.insert(format!("{n}="));
        $r.e.register_fn($crate::fish::translate::intrinsic_fn(n, true), $f);
    }};
}

mod fracture;

/// Registers the intrinsics and the translation's helpers.
pub fn register(e: &mut Engine, sh: &Arc<Shared>) {
    let mut r = Reg {
        e,
        names: BTreeSet::new(),
    };
    helpers(&mut r);
    maths(&mut r, sh);
    values(&mut r, sh);
    tables(&mut r, sh);
    model(&mut r, sh);
    table_rows::<BallRef>(&mut r, sh, "ball", &quantity::BALL);
    table_rows::<WallRef>(&mut r, sh, "wall", &quantity::WALL);
    table_rows::<ContactRef>(&mut r, sh, "contact", &quantity::CONTACT);
    balls(&mut r, sh);
    walls(&mut r, sh);
    contacts(&mut r, sh);
    measures(&mut r, sh);
    fracture::register(&mut r, sh);
    crate::script::clump_api::register_fish(r.e, sh, &mut r.names);
    let names = std::mem::take(&mut r.names);
    let _ = CATALOG.set(names);
}

/// FISH truth: booleans, and numbers other than 0.
pub fn truthy(d: &Dynamic) -> R<bool> {
    if let Ok(b) = d.as_bool() {
        return Ok(b);
    }
    if let Ok(i) = d.as_int() {
        return Ok(i != 0);
    }
    if let Ok(f) = d.as_float() {
        return Ok(f != 0.0);
    }
    Err(format!("expected true/false or a number, got {}", d.type_name()).into())
}

/// A value as a command-line word, exactly (reals round-trip).
pub fn command_word(d: &Dynamic) -> String {
    if let Ok(f) = d.as_float() {
        return format!("{f:?}");
    }
    if let Some(v) = d.clone().try_cast::<Vec2>() {
        return format!("({:?},{:?})", v.x, v.y);
    }
    if d.is_unit() {
        return "0".into();
    }
    d.to_string()
}

/// A value as FISH's `string(x)` and `io.out` write it.
pub fn fish_string(d: &Dynamic) -> String {
    if let Ok(f) = d.as_float() {
        return format!("{f}");
    }
    if let Some(m) = d.clone().try_cast::<Matrix>() {
        let rows: Vec<String> =
            m.v.chunks(m.cols.max(1))
                .map(|r| {
                    r.iter()
                        .map(|x| format!("{x}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                })
                .collect();
        return format!("matrix({})", rows.join("; "));
    }
    if let Some(b) = d.clone().try_cast::<BallRef>() {
        return format!("ball {}", b.id);
    }
    if let Some(w) = d.clone().try_cast::<WallRef>() {
        return format!("wall {}", w.id);
    }
    if let Some(c) = d.clone().try_cast::<ContactRef>() {
        return format!("contact {}", c.id);
    }
    if let Some(c) = d.clone().try_cast::<crate::script::clump_api::ClumpRef>() {
        return format!("clump {}", c.id);
    }
    if let Some(f) = d.clone().try_cast::<api::FractureRef>() {
        return format!("fracture {}", f.id);
    }
    if let Some(f) = d.clone().try_cast::<api::DfnRef>() {
        return format!("dfn {}", f.id);
    }
    if let Some(v) = d.clone().try_cast::<Vec2>() {
        return format!("({},{})", v.x, v.y);
    }
    if d.is_unit() {
        return "null".into();
    }
    d.to_string()
}

fn idx(i: &Dynamic, n: usize, what: &str) -> R<usize> {
    let k = i
        .as_int()
        .ok()
        .or_else(|| {
            i.as_float()
                .ok()
                .filter(|f| f.fract() == 0.0)
                .map(|f| f as INT)
        })
        .ok_or_else(|| format!("{what}: an index must be an integer, got {}", i.type_name()))?;
    if k < 1 || k as usize > n {
        return Err(format!("{what}: index {k} is outside 1..{n}").into());
    }
    Ok(k as usize - 1)
}

fn map_key(k: &Dynamic) -> String {
    fish_string(k)
}

fn helpers(r: &mut Reg) {
    r.e.register_fn("__fb", |d: Dynamic| truthy(&d));
    r.e.register_fn("__fpow", |a: INT, b: INT| -> Dynamic {
        match u32::try_from(b).ok().and_then(|e| a.checked_pow(e)) {
            Some(v) => Dynamic::from(v),
            None => Dynamic::from((a as f64).powf(b as f64)),
        }
    });
    r.e.register_fn("__fpow", |a: Dynamic, b: Dynamic| -> R<f64> {
        let (x, y) = (num(&a, "^")?, num(&b, "^")?);
        Ok(if let Ok(n) = b.as_int() {
            x.powi(n.clamp(i32::MIN as INT, i32::MAX as INT) as i32)
        } else {
            x.powf(y)
        })
    });
    r.e.register_fn("__fs", |d: Dynamic| command_word(&d));
    r.e.register_fn("__frange", |a: INT, b: INT| a..=b);
    r.e.register_fn(
        "__frange",
        |a: Dynamic, b: Dynamic| -> R<std::ops::RangeInclusive<INT>> {
            let a = num(&a, "loop")?;
            let b = num(&b, "loop")?;
            Ok((a.round() as INT)..=(b.floor() as INT))
        },
    );
    r.e.register_fn("__feach", |d: Dynamic| -> R<Array> {
        if let Some(a) = d.clone().try_cast::<Array>() {
            return Ok(a);
        }
        if let Some(m) = d.clone().try_cast::<Map>() {
            return Ok(m.values().cloned().collect());
        }
        if let Some(m) = d.clone().try_cast::<Matrix>() {
            return Ok(m.v.iter().map(|x| Dynamic::from(*x)).collect());
        }
        if let Some(v) = d.clone().try_cast::<Vec2>() {
            return Ok(vec![Dynamic::from(v.x), Dynamic::from(v.y)]);
        }
        Err(format!("loop foreach: cannot go through a {}", d.type_name()).into())
    });
    r.e.register_fn("__fidx", |d: Dynamic, i: Dynamic| -> R<Dynamic> {
        if let Some(a) = d.clone().try_cast::<Array>() {
            return Ok(a[idx(&i, a.len(), "array")?].clone());
        }
        if let Some(m) = d.clone().try_cast::<Map>() {
            return m
                .get(map_key(&i).as_str())
                .cloned()
                .ok_or_else(|| format!("map: no key {}", map_key(&i)).into());
        }
        if d.is::<crate::script::api::ContactRef>() {
            // A contact event's one argument read as PFC's entries array.
            idx(&i, 1, "event entries")?;
            return Ok(d);
        }
        if let Some(v) = d.clone().try_cast::<Vec2>() {
            return Ok(Dynamic::from(if idx(&i, 2, "vector")? == 0 {
                v.x
            } else {
                v.y
            }));
        }
        if let Some(m) = d.clone().try_cast::<Matrix>() {
            if m.cols == 1 || m.rows == 1 {
                return Ok(Dynamic::from(m.v[idx(&i, m.v.len(), "matrix")?]));
            }
        }
        Err(format!("cannot index a {} with one index", d.type_name()).into())
    });
    r.e.register_fn(
        "__fidx",
        |d: Dynamic, i: Dynamic, j: Dynamic| -> R<Dynamic> {
            if let Some(m) = d.clone().try_cast::<Matrix>() {
                let a = idx(&i, m.rows, "matrix row")?;
                let b = idx(&j, m.cols, "matrix column")?;
                return Ok(Dynamic::from(m.v[a * m.cols + b]));
            }
            if let Some(a) = d.clone().try_cast::<Array>() {
                let row = &a[idx(&i, a.len(), "array")?];
                if let Some(inner) = row.clone().try_cast::<Array>() {
                    return Ok(inner[idx(&j, inner.len(), "array")?].clone());
                }
            }
            Err(format!("cannot index a {} with two indices", d.type_name()).into())
        },
    );
    r.e.register_fn("__fset", |a: &mut Array, ix: Array, v: Dynamic| -> R<()> {
        match ix.len() {
            1 => {
                let k = idx(&ix[0], a.len(), "array")?;
                a[k] = v;
            }
            2 => {
                let k = idx(&ix[0], a.len(), "array")?;
                let mut row = a[k]
                    .clone()
                    .try_cast::<Array>()
                    .ok_or("array: two indices on an array of numbers")?;
                let j = idx(&ix[1], row.len(), "array")?;
                row[j] = v;
                a[k] = Dynamic::from(row);
            }
            n => return Err(format!("array: {n} indices; expected 1 or 2").into()),
        }
        Ok(())
    });
    r.e.register_fn("__fset", |m: &mut Matrix, ix: Array, v: Dynamic| -> R<()> {
        let x = num(&v, "matrix")?;
        let k = match ix.len() {
            1 if m.cols == 1 || m.rows == 1 => idx(&ix[0], m.v.len(), "matrix")?,
            2 => {
                idx(&ix[0], m.rows, "matrix row")? * m.cols + idx(&ix[1], m.cols, "matrix column")?
            }
            n => return Err(format!("matrix: {n} indices; expected 2").into()),
        };
        m.v[k] = x;
        Ok(())
    });
    r.e.register_fn("__fset", |m: &mut Map, ix: Array, v: Dynamic| -> R<()> {
        if ix.len() != 1 {
            return Err("map: expected one key".into());
        }
        m.insert(map_key(&ix[0]).into(), v);
        Ok(())
    });
    r.e.register_fn(
        "__fset",
        |d: &mut Dynamic, _ix: Array, _v: Dynamic| -> R<()> {
            Err(format!(
                "cannot set an element of a {} (not an array, matrix or map)",
                d.type_name()
            )
            .into())
        },
    );
}

fn maths(r: &mut Reg, sh: &Arc<Shared>) {
    use std::f64::consts::PI;
    get!(r, "math.pi", || PI);
    get!(r, "math.degrad", || PI / 180.0);
    get!(r, "math.raddeg", || 180.0 / PI);
    get!(r, "math.e", || std::f64::consts::E);
    type F1 = fn(f64) -> f64;
    let f1: [(&str, F1); 17] = [
        ("math.sqrt", f64::sqrt),
        ("math.sin", f64::sin),
        ("math.cos", f64::cos),
        ("math.tan", f64::tan),
        ("math.asin", f64::asin),
        ("math.acos", f64::acos),
        ("math.atan", f64::atan),
        ("math.exp", f64::exp),
        ("math.log", f64::log10),
        ("math.ln", f64::ln),
        ("math.floor", f64::floor),
        ("math.ceiling", f64::ceil),
        ("math.round", f64::round),
        ("math.sinh", f64::sinh),
        ("math.cosh", f64::cosh),
        ("math.tanh", f64::tanh),
        ("math.sgn", |x| {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        }),
    ];
    for (n, f) in f1 {
        let what = n.to_string();
        get!(r, n, move |x: Dynamic| -> R<f64> { Ok(f(num(&x, &what)?)) });
    }
    get!(r, "math.abs", |x: Dynamic| -> R<Dynamic> {
        if let Ok(i) = x.as_int() {
            return Ok(Dynamic::from(i.abs()));
        }
        if let Some(v) = x.clone().try_cast::<Vec2>() {
            return Ok(Dynamic::from(v.length()));
        }
        Ok(Dynamic::from(num(&x, "math.abs")?.abs()))
    });
    for (n, pick_max) in [("math.max", true), ("math.min", false)] {
        get!(r, n, move |a: Dynamic, b: Dynamic| -> R<Dynamic> {
            if let (Ok(x), Ok(y)) = (a.as_int(), b.as_int()) {
                return Ok(Dynamic::from(if pick_max { x.max(y) } else { x.min(y) }));
            }
            let (x, y) = (num(&a, "math.max")?, num(&b, "math.max")?);
            Ok(Dynamic::from(if pick_max { x.max(y) } else { x.min(y) }))
        });
    }
    get!(r, "math.atan2", |y: Dynamic, x: Dynamic| -> R<f64> {
        Ok(num(&y, "math.atan2")?.atan2(num(&x, "math.atan2")?))
    });
    get!(r, "math.mod", |a: Dynamic, b: Dynamic| -> R<Dynamic> {
        if let (Ok(x), Ok(y)) = (a.as_int(), b.as_int()) {
            if y == 0 {
                return Err("math.mod: division by zero".into());
            }
            return Ok(Dynamic::from(x % y));
        }
        Ok(Dynamic::from(num(&a, "math.mod")? % num(&b, "math.mod")?))
    });
    get!(r, "math.mag", |v: Vec2| v.length());
    get!(r, "math.mag2", |v: Vec2| v.dot(v));
    get!(r, "math.dot", |a: Vec2, b: Vec2| a.dot(b));
    get!(r, "math.cross", |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x);
    get!(r, "math.unit", |v: Vec2| -> R<Vec2> {
        let l = v.length();
        if l == 0.0 {
            return Err("math.unit: zero vector".into());
        }
        Ok(v / l)
    });
    {
        let sh = sh.clone();
        get!(r, "math.random.uniform", move || {
            use rand::Rng;
            lock_world(&sh).rng_mut().random::<f64>()
        });
    }
    let sh = sh.clone();
    get!(r, "math.random.gauss", move || {
        use rand::Rng;
        let mut w = lock_world(&sh);
        let rng = w.rng_mut();
        // Box–Muller: two uniforms give one standard normal value.
        let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    });
}

fn values(r: &mut Reg, sh: &Arc<Shared>) {
    r.e.register_type_with_name::<Matrix>("matrix");
    get!(r, "comp.x", |v: Vec2| v.x);
    get!(r, "comp.y", |v: Vec2| v.y);
    r.e.register_fn("__fx_comp_x", |v: Vec2| v.x);
    r.e.register_fn("__fx_comp_y", |v: Vec2| v.y);
    get!(r, "comp", |v: Vec2, i: INT| -> R<f64> {
        Ok(if idx(&Dynamic::from(i), 2, "comp")? == 0 {
            v.x
        } else {
            v.y
        })
    });
    r.e.register_fn("vector", |x: Dynamic, y: Dynamic| -> R<Vec2> {
        Ok(Vec2::new(num(&x, "vector")?, num(&y, "vector")?))
    });
    get!(r, "vector", |x: Dynamic, y: Dynamic| -> R<Vec2> {
        Ok(Vec2::new(num(&x, "vector")?, num(&y, "vector")?))
    });
    r.e.register_fn("matrix", |a: INT, b: INT| -> R<Matrix> {
        if a < 1 || b < 1 || a * b > 1 << 24 {
            return Err(format!("matrix: sizes {a} x {b}; expected positive and not huge").into());
        }
        Ok(Matrix::zeros(a as usize, b as usize))
    });
    r.e.register_fn("+", |a: Matrix, b: Matrix| a.zip(&b, |x, y| x + y));
    r.e.register_fn("-", |a: Matrix, b: Matrix| a.zip(&b, |x, y| x - y));
    r.e.register_fn("*", |a: Matrix, s: FLOAT| Matrix {
        v: a.v.iter().map(|x| x * s).collect(),
        ..a
    });
    r.e.register_fn("*", |s: FLOAT, a: Matrix| Matrix {
        v: a.v.iter().map(|x| x * s).collect(),
        ..a
    });
    r.e.register_fn("to_string", |m: &mut Matrix| {
        format!("matrix {}x{} {:?}", m.rows, m.cols, m.v)
    });
    get!(r, "array", |n: INT| -> R<Array> {
        if !(0..=1 << 24).contains(&n) {
            return Err(format!("array: size {n}; expected 0 to 16777216").into());
        }
        Ok(vec![Dynamic::from(0 as INT); n as usize])
    });
    get!(r, "array.create", |n: INT| -> R<Array> {
        if !(0..=1 << 24).contains(&n) {
            return Err(format!("array.create: size {n}; expected 0 to 16777216").into());
        }
        Ok(vec![Dynamic::from(0 as INT); n as usize])
    });
    get!(r, "array.size", |a: Array| a.len() as INT);
    get!(r, "list.size", |a: Array| a.len() as INT);
    get!(r, "list.sequence", |n: INT| -> Array {
        (1..=n.max(0)).map(Dynamic::from).collect()
    });
    get!(r, "list.append", |a: Array, v: Dynamic| -> Array {
        let mut a = a;
        a.push(v);
        a
    });
    get!(r, "list.at", |a: Array, i: Dynamic| -> R<Dynamic> {
        Ok(a[idx(&i, a.len(), "list.at")?].clone())
    });
    get!(r, "list.find", |a: Array, v: Dynamic| -> INT {
        let key = fish_string(&v);
        a.iter()
            .position(|x| fish_string(x) == key)
            .map(|k| k as INT + 1)
            .unwrap_or(0)
    });
    get!(r, "list.reverse", |a: Array| -> Array {
        let mut a = a;
        a.reverse();
        a
    });
    get!(r, "list.max", |a: Array| -> R<f64> {
        a.iter()
            .map(|x| num(x, "list.max"))
            .try_fold(f64::NEG_INFINITY, |m, x| x.map(|x| m.max(x)))
    });
    get!(r, "list.min", |a: Array| -> R<f64> {
        a.iter()
            .map(|x| num(x, "list.min"))
            .try_fold(f64::INFINITY, |m, x| x.map(|x| m.min(x)))
    });
    r.e.register_fn("list", |n: INT| -> R<Array> {
        if !(0..=1 << 24).contains(&n) {
            return Err(format!("list: size {n}; expected 0 to 16777216").into());
        }
        Ok(vec![Dynamic::from(0 as INT); n as usize])
    });
    get!(r, "list", |n: INT| -> R<Array> {
        if !(0..=1 << 24).contains(&n) {
            return Err(format!("list: size {n}; expected 0 to 16777216").into());
        }
        Ok(vec![Dynamic::from(0 as INT); n as usize])
    });
    get!(r, "list.sum", |a: Array| -> R<f64> {
        a.iter().map(|x| num(x, "list.sum")).sum()
    });
    get!(r, "map.size", |m: Map| m.len() as INT);
    // ball.contactmap and friends give arrays here; FISH sizes them as maps.
    get!(r, "map.size", |a: Array| a.len() as INT);
    get!(r, "list.size", |m: Map| m.len() as INT);
    get!(r, "map.keys", |m: Map| -> Array {
        m.keys().map(|k| key_value(k.as_str())).collect()
    });
    get!(r, "map.has", |m: Map, k: Dynamic| m
        .contains_key(map_key(&k).as_str()));
    get!(r, "map.value", |m: Map, k: Dynamic| -> R<Dynamic> {
        m.get(map_key(&k).as_str())
            .cloned()
            .ok_or_else(|| format!("map.value: no key {}", map_key(&k)).into())
    });
    get!(r, "map.add", |m: &mut Map, k: Dynamic, v: Dynamic| {
        m.insert(map_key(&k).into(), v);
    });
    get!(r, "map.remove", |m: &mut Map, k: Dynamic| {
        m.remove(map_key(&k).as_str());
    });
    r.e.register_fn("map", Map::new);
    r.e.register_fn("map", |k: Dynamic, v: Dynamic| {
        let mut m = Map::new();
        m.insert(map_key(&k).into(), v);
        m
    });
    r.e.register_fn("map", |k: Dynamic, v: Dynamic, k2: Dynamic, v2: Dynamic| {
        let mut m = Map::new();
        m.insert(map_key(&k).into(), v);
        m.insert(map_key(&k2).into(), v2);
        m
    });
    get!(r, "map", Map::new);
    get!(r, "map", |k: Dynamic, v: Dynamic| {
        let mut m = Map::new();
        m.insert(map_key(&k).into(), v);
        m
    });
    get!(r, "map", |k: Dynamic,
                    v: Dynamic,
                    k2: Dynamic,
                    v2: Dynamic| {
        let mut m = Map::new();
        m.insert(map_key(&k).into(), v);
        m.insert(map_key(&k2).into(), v2);
        m
    });
    r.e.register_fn("string", |d: Dynamic| fish_string(&d));
    get!(r, "string", |d: Dynamic| fish_string(&d));
    get!(r, "string.len", |s: &str| s.chars().count() as INT);
    get!(r, "string.upper", |s: &str| s.to_uppercase());
    get!(r, "string.lower", |s: &str| s.to_lowercase());
    macro_rules! build {
        ($($a:ident),*) => {
            get!(r, "string.build", |f: &str, $($a: Dynamic),*| {
                let args: Vec<Dynamic> = vec![$($a),*];
                build_string(f, &args)
            });
        };
    }
    build!();
    build!(a1);
    build!(a1, a2);
    build!(a1, a2, a3);
    build!(a1, a2, a3, a4);
    build!(a1, a2, a3, a4, a5);
    build!(a1, a2, a3, a4, a5, a6);
    let quiet = sh.clone();
    get!(r, "io.out", move |d: Dynamic| {
        if !quiet.quiet.load(std::sync::atomic::Ordering::Relaxed) {
            println!("{}", fish_string(&d));
        }
    });
    get!(r, "type", |d: Dynamic| -> INT {
        // FISH type codes: 1 integer, 2 real, 3 string, 4 pointer, 5 vector.
        if d.is_int() {
            1
        } else if d.is_float() {
            2
        } else if d.is_string() {
            3
        } else if d.is::<Vec2>() {
            5
        } else {
            4
        }
    });
}

/// A map key as FISH gave it: integers come back as integers.
fn key_value(k: &str) -> Dynamic {
    k.parse::<INT>()
        .map(Dynamic::from)
        .unwrap_or_else(|_| Dynamic::from(k.to_string()))
}

/// `string.build`: `%1` … `%9` replaced by the arguments.
fn build_string(f: &str, args: &[Dynamic]) -> String {
    let mut out = String::new();
    let mut c = f.chars().peekable();
    while let Some(ch) = c.next() {
        if ch == '%' {
            if let Some(d) = c.peek().and_then(|d| d.to_digit(10)) {
                if d >= 1 && (d as usize) <= args.len() {
                    c.next();
                    out.push_str(&fish_string(&args[d as usize - 1]));
                    continue;
                }
            }
        }
        out.push(ch);
    }
    out
}

fn table_name(d: &Dynamic) -> String {
    fish_string(d)
}

fn tables(r: &mut Reg, sh: &Arc<Shared>) {
    let t = |sh: &Arc<Shared>| sh.clone();
    {
        let sh = t(sh);
        get!(r, "table.size", move |id: Dynamic| -> INT {
            sh.fish_tables()
                .get(&table_name(&id))
                .map(|v| v.len())
                .unwrap_or(0) as INT
        });
    }
    for (name, y) in [("table.x", false), ("table.y", true)] {
        {
            let sh = t(sh);
            get!(r, name, move |id: Dynamic, i: Dynamic| -> R<f64> {
                let tabs = sh.fish_tables();
                let tb = tabs
                    .get(&table_name(&id))
                    .ok_or_else(|| format!("table {}: no such table", table_name(&id)))?;
                let k = idx(&i, tb.len(), "table")?;
                Ok(if y { tb[k].1 } else { tb[k].0 })
            });
        }
        let sh = t(sh);
        set!(r, name, move |id: Dynamic,
                            i: Dynamic,
                            v: Dynamic|
              -> R<()> {
            let x = num(&v, "table")?;
            let mut tabs = sh.fish_tables();
            let tb = tabs.entry(table_name(&id)).or_default();
            // Setting the entry after the last adds one, as FISH does.
            let k = idx(&i, tb.len() + 1, "table")?;
            if k == tb.len() {
                tb.push((0.0, 0.0));
            }
            if y {
                tb[k].1 = x;
            } else {
                tb[k].0 = x;
            }
            Ok(())
        });
    }
    {
        let sh = t(sh);
        get!(r, "table.create", move |id: Dynamic| -> Dynamic {
            sh.fish_tables().entry(table_name(&id)).or_default();
            id
        });
    }
    {
        let sh = t(sh);
        get!(r, "table.delete", move |id: Dynamic| {
            sh.fish_tables().remove(&table_name(&id));
        });
    }
    let sh = t(sh);
    get!(r, "table.add", move |id: Dynamic,
                               x: Dynamic,
                               y: Dynamic|
          -> R<()> {
        let p = (num(&x, "table.add")?, num(&y, "table.add")?);
        sh.fish_tables().entry(table_name(&id)).or_default().push(p);
        Ok(())
    });
}

fn model(r: &mut Reg, sh: &Arc<Shared>) {
    type G = fn(&World) -> Dynamic;
    let rows: [(&str, G); 9] = [
        ("mech.age", |w| Dynamic::from(w.time())),
        ("mech.time.total", |w| Dynamic::from(w.time())),
        ("mech.time", |w| Dynamic::from(w.time())),
        ("mech.timestep", |w| Dynamic::from(w.dt())),
        ("global.timestep", |w| Dynamic::from(w.dt())),
        ("mech.step", |w| Dynamic::from(w.step() as INT)),
        ("global.step", |w| Dynamic::from(w.step() as INT)),
        ("mech.cycle", |w| Dynamic::from(w.step() as INT)),
        ("global.cycle", |w| Dynamic::from(w.step() as INT)),
    ];
    for (n, f) in rows {
        let sh = sh.clone();
        get!(r, n, move || f(&lock_world(&sh)));
    }
    get!(r, "global.dim", || 2 as INT);
    // rpfc's fabric measures of the whole sample (no PFC intrinsic).
    type F = fn(&World) -> f64;
    let fabric: [(&str, F); 7] = [
        ("mech.coordination", |w| w.coordination_number()),
        ("clump.axis.mean", |w| w.clump_axis_stats().0),
        ("clump.axis.strength", |w| w.clump_axis_stats().1),
        ("clump.fabric.xx", |w| w.clump_axis_stats().2[0]),
        ("clump.fabric.xy", |w| w.clump_axis_stats().2[1]),
        ("clump.fabric.yy", |w| w.clump_axis_stats().2[2]),
        ("clump.anisotropy", |w| 2.0 * w.clump_axis_stats().1),
    ];
    for (n, f) in fabric {
        let sh = sh.clone();
        get!(r, n, move || Dynamic::from(f(&lock_world(&sh))));
    }
    // The domain's corners: `domain.min()`, `domain.max.x()`.
    for (n, hi) in [("domain.min", false), ("domain.max", true)] {
        for (suffix, c) in [("", None), (".x", Some(0)), (".y", Some(1))] {
            let sh = sh.clone();
            let name = format!("{n}{suffix}");
            let what = name.clone();
            get!(r, &name, move || -> R<Dynamic> {
                let w = lock_world(&sh);
                let d = w.domain().ok_or_else(|| {
                    format!("{what}: the model domain is not set (model domain extent ...)")
                })?;
                let p = if hi { d.hi } else { d.lo };
                Ok(match c {
                    None => Dynamic::from(p),
                    Some(0) => Dynamic::from(p.x),
                    Some(_) => Dynamic::from(p.y),
                })
            });
        }
    }
    {
        let sh = sh.clone();
        get!(r, "mech.solve", move |what: &str| -> R<f64> {
            let w = lock_world(&sh);
            let rt = w.ratios();
            Ok(match what.to_ascii_lowercase().as_str() {
                "ratio-average" | "aratio" | "ratio" => rt.average,
                "ratio-maximum" | "mratio" => rt.maximum,
                "ratio-local" | "lratio" => rt.local,
                "time-total" | "age" => w.time(),
                "cycles" | "step" => w.step() as f64,
                other => {
                    return Err(format!(
                        "mech.solve: unknown limit '{other}' (ratio-average, ratio-maximum, ratio-local, time-total)"
                    )
                    .into())
                }
            })
        });
    }
    let sh = sh.clone();
    get!(r, "mech.energy", move |name: &str| -> R<f64> {
        let n = name.trim_start_matches("energy-");
        lock_world(&sh)
            .energy_by_name(n)
            .ok_or_else(|| format!("mech.energy: unknown energy '{name}'").into())
    });
}

/// Getters and setters of a quantity table's rows: `ball.vel`,
/// `ball.vel.x`, `ball.vel.x(bp) = v`.
fn table_rows<T: Handle>(
    r: &mut Reg,
    sh: &Arc<Shared>,
    ns: &str,
    table: &'static quantity::Table<usize>,
) {
    for q in table.rows.iter().filter(|q| !q.script.is_empty()) {
        let base = format!("{ns}.{}", q.script.replace('_', "."));
        let mut parts = vec![(base.clone(), quantity::Part::Whole)];
        if q.is_vector() {
            parts.push((format!("{base}.x"), quantity::Part::X));
            parts.push((format!("{base}.y"), quantity::Part::Y));
            // `wall.pos(wp, 2)`: one component by its index (PFC scripts
            // written for 2D and 3D pass `global.dim`).
            let sh = sh.clone();
            let what = base.clone();
            get!(r, &base, move |mut h: T, k: Dynamic| -> R<f64> {
                let w = lock_world(&sh);
                let i = h.index(&w)?;
                let p = [quantity::Part::X, quantity::Part::Y][idx(&k, 2, &what)?];
                Ok((q.get)(&w, i).part(p))
            });
        }
        for (name, part) in parts {
            {
                let sh = sh.clone();
                get!(r, &name, move |mut h: T| -> R<Dynamic> {
                    let w = lock_world(&sh);
                    let i = h.index(&w)?;
                    let v = (q.get)(&w, i);
                    Ok(match part {
                        quantity::Part::Whole => api::value_to_dynamic(v),
                        p => Dynamic::from(v.part(p)),
                    })
                });
            }
            let Some(setf) = q.set else { continue };
            let sh = sh.clone();
            let what = name.clone();
            set!(r, &name, move |mut h: T, v: Dynamic| -> R<()> {
                let mut w = lock_world(&sh);
                let i = h.index(&w)?;
                let val = match (part, (q.get)(&w, i)) {
                    (quantity::Part::Whole, quantity::Value::Vector(_)) => {
                        quantity::Value::Vector(vecv(&v, &what)?)
                    }
                    (quantity::Part::X, quantity::Value::Vector(old)) => {
                        quantity::Value::Vector(Vec2::new(num(&v, &what)?, old.y))
                    }
                    (quantity::Part::Y, quantity::Value::Vector(old)) => {
                        quantity::Value::Vector(Vec2::new(old.x, num(&v, &what)?))
                    }
                    _ => {
                        let x = num(&v, &what)?;
                        if !q.bound.admits(x) {
                            return Err(
                                format!("{what}: must be {}, got {x}", q.bound.wording()).into()
                            );
                        }
                        quantity::Value::Scalar(x)
                    }
                };
                setf(&mut w, i, val);
                Ok(())
            });
        }
    }
}

fn balls(r: &mut Reg, sh: &Arc<Shared>) {
    get!(r, "ball.id", |b: BallRef| b.id as INT);
    {
        let sh = sh.clone();
        get!(r, "ball.num", move || lock_world(&sh).ball_num() as INT);
    }
    {
        let sh = sh.clone();
        get!(r, "ball.list", move || -> Array {
            api::ball_list(&lock_world(&sh))
        });
    }
    {
        let sh = sh.clone();
        get!(r, "ball.find", move |id: INT| -> Dynamic {
            api::ball_find(&lock_world(&sh), id)
        });
    }
    for with_id in [false, true] {
        let sh = sh.clone();
        let create = move |rad: Dynamic, p: Vec2, id: Option<INT>| -> R<Dynamic> {
            let rad = num(&rad, "ball.create")?;
            if !(rad > 0.0 && rad.is_finite()) {
                return Err(
                    format!("ball.create: radius {rad}; expected a positive radius").into(),
                );
            }
            let mut w = lock_world(&sh);
            if w.is_cycling() {
                return Err("ball.create: refused while the model is cycling (create balls between cycle commands)".into());
            }
            let Some(dom) = w.domain() else {
                return Err(
                    "ball.create: the model domain is not set (model domain extent ...)".into(),
                );
            };
            if !dom.contains(p) {
                return Err(format!(
                    "ball.create: ({}, {}) is outside the model domain",
                    p.x, p.y
                )
                .into());
            }
            let id = match id {
                Some(i) if i < 1 => {
                    return Err(format!("ball.create: id {i}; ids start at 1").into())
                }
                Some(i) if w.balls().index_of(i as u64).is_some() => {
                    return Err(format!("ball.create: a ball with id {i} already exists").into())
                }
                Some(i) => i as u64,
                None => w.balls().next_id(),
            };
            w.add_balls([crate::model::ball::NewBall {
                id,
                pos: p,
                radius: rad,
                group: None,
            }]);
            Ok(Dynamic::from(BallRef { id }))
        };
        if with_id {
            get!(r, "ball.create", move |rad: Dynamic, p: Vec2, id: INT| {
                create(rad, p, Some(id))
            });
        } else {
            get!(r, "ball.create", move |rad: Dynamic, p: Vec2| create(
                rad, p, None
            ));
        }
    }
    {
        let sh = sh.clone();
        get!(r, "ball.near", move |p: Vec2| -> Dynamic {
            api::nearest_ball(&lock_world(&sh), p)
        });
    }
    {
        let sh = sh.clone();
        get!(r, "ball.group", move |b: BallRef| -> R<String> {
            let w = lock_world(&sh);
            let i = ball_index(&w, b.id)?;
            Ok(w.balls().group_name(i).to_string())
        });
    }
    {
        let sh = sh.clone();
        set!(r, "ball.group", move |b: BallRef, g: Dynamic| -> R<()> {
            api::set_ball_group(&mut lock_world(&sh), b.id, g, "ball.group")
        });
    }
    {
        let sh = sh.clone();
        get!(r, "ball.group.remove", move |b: BallRef,
                                           g: &str|
              -> R<bool> {
            let mut w = lock_world(&sh);
            let i = ball_index(&w, b.id)?;
            let was = w.balls().group_name(i) == g;
            if was {
                w.set_ball_group(i, "", "Default");
            }
            Ok(was)
        });
    }
    {
        let sh = sh.clone();
        get!(r, "ball.isgroup", move |b: BallRef, g: &str| -> R<bool> {
            let w = lock_world(&sh);
            let i = ball_index(&w, b.id)?;
            Ok(w.balls().group_name(i) == g)
        });
    }
    let sh = sh.clone();
    get!(r, "ball.contactmap", move |b: BallRef| -> R<Array> {
        let w = lock_world(&sh);
        let i = ball_index(&w, b.id)? as u32;
        Ok(api::ball_contacts(&w, i))
    });
}

fn walls(r: &mut Reg, sh: &Arc<Shared>) {
    get!(r, "wall.id", |w: WallRef| w.id as INT);
    {
        let sh = sh.clone();
        get!(r, "wall.num", move || lock_world(&sh).walls().len() as INT);
    }
    {
        let sh = sh.clone();
        get!(r, "wall.list", move || -> Array {
            api::wall_list(&lock_world(&sh))
        });
    }
    {
        let sh = sh.clone();
        get!(r, "wall.find", move |k: Dynamic| -> Dynamic {
            api::wall_find(&lock_world(&sh), &k)
        });
    }
    // The servo's switch (its target, gain factor and speed limit are
    // rows of the wall table: `wall.servo.force.x`, `wall.servo.gain`,
    // `wall.servo.vmax`).
    {
        let sh = sh.clone();
        get!(r, "wall.servo.active", move |r: WallRef| -> R<bool> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            Ok(w.walls()[k].servo.active)
        });
    }
    {
        let sh = sh.clone();
        set!(r, "wall.servo.active", move |r: WallRef,
                                           v: Dynamic|
              -> R<()> {
            let on = truthy(&v).map_err(|e| format!("wall.servo.active: {e}"))?;
            let mut w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            w.wall_servo_mut(k).activate(on);
            Ok(())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "wall.name", move |r: WallRef| -> R<String> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            Ok(w.walls()[k].name.clone())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "wall.group", move |r: WallRef| -> R<String> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            Ok(w.walls()[k].group.clone())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "wall.contactmap", move |r: WallRef| -> R<Array> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)? as u32;
            Ok(api::wall_contacts(&w, k))
        });
    }
    {
        let sh = sh.clone();
        get!(r, "wall.vertex.num", move |r: WallRef| -> R<INT> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            Ok(w.walls()[k].vertices.len() as INT)
        });
    }
    for (name, part) in [
        ("wall.vertex.pos", 0),
        ("wall.vertex.pos.x", 1),
        ("wall.vertex.pos.y", 2),
    ] {
        let sh = sh.clone();
        get!(r, name, move |r: WallRef, i: Dynamic| -> R<Dynamic> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            let vs = &w.walls()[k].vertices;
            let p = vs[idx(&i, vs.len(), "wall.vertex.pos")?];
            Ok(match part {
                0 => Dynamic::from(p),
                1 => Dynamic::from(p.x),
                _ => Dynamic::from(p.y),
            })
        });
    }
}

fn contacts(r: &mut Reg, sh: &Arc<Shared>) {
    get!(r, "contact.id", |c: ContactRef| c.id as INT);
    {
        let sh = sh.clone();
        get!(r, "contact.num", move || lock_world(&sh).contacts().len()
            as INT);
    }
    let list = |sh: &Arc<Shared>, kind: Option<&str>| -> R<Array> {
        api::contact_list(&lock_world(sh), kind, "contact.list")
    };
    {
        let sh = sh.clone();
        get!(r, "contact.list", move || list(&sh, None));
    }
    {
        let sh = sh.clone();
        get!(r, "contact.list", move |k: &str| list(&sh, Some(k)));
    }
    {
        let sh = sh.clone();
        get!(r, "contact.list.all", move || list(&sh, None));
    }
    for two in [false, true] {
        let sh = sh.clone();
        let groupmap = move |g: &str, kind: Option<&str>| -> R<Array> {
            let k = match kind {
                None => None,
                Some(s) => Some(ContactKind::parse(s).ok_or_else(|| {
                    format!("contact.groupmap: unknown contact type '{s}' (ball-ball, ball-facet)")
                })?),
            };
            let w = lock_world(&sh);
            Ok(w.contacts()
                .list
                .iter()
                .enumerate()
                .filter(|(_, c)| k.is_none_or(|k| c.kind == k) && w.contact_group(c.id) == g)
                .map(|(i, c)| Dynamic::from(ContactRef { id: c.id, hint: i }))
                .collect())
        };
        if two {
            get!(r, "contact.groupmap", move |g: &str, k: &str| groupmap(
                g,
                Some(k)
            ));
        } else {
            get!(r, "contact.groupmap", move |g: &str| groupmap(g, None));
        }
    }
    {
        let sh = sh.clone();
        get!(r, "contact.group", move |mut c: ContactRef| -> R<String> {
            let w = lock_world(&sh);
            c.index(&w)?;
            Ok(w.contact_group(c.id).to_string())
        });
    }
    {
        let sh = sh.clone();
        set!(r, "contact.group", move |mut c: ContactRef,
                                       g: &str|
              -> R<()> {
            let mut w = lock_world(&sh);
            c.index(&w)?;
            w.set_contact_group(&[c.id], Some(g));
            Ok(())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "contact.find", move |kind: &str,
                                      id: INT|
              -> R<Dynamic> {
            let k = ContactKind::parse(kind).ok_or_else(|| {
                format!("contact.find: unknown contact type '{kind}' (ball-ball, ball-facet)")
            })?;
            let w = lock_world(&sh);
            Ok(w.contacts()
                .list
                .iter()
                .enumerate()
                .find(|(_, c)| c.kind == k && id > 0 && c.id == id as u64)
                .map(|(i, c)| Dynamic::from(ContactRef { id: c.id, hint: i }))
                .unwrap_or(Dynamic::UNIT))
        });
    }
    type G = fn(&World, usize) -> Dynamic;
    let getters: [(&str, G); 6] = [
        ("contact.end1", |w, i| {
            Dynamic::from(BallRef {
                id: w.balls().id[w.contacts().list[i].e1 as usize],
            })
        }),
        ("contact.end2", |w, i| {
            let c = &w.contacts().list[i];
            match c.kind {
                ContactKind::BallBall => Dynamic::from(BallRef {
                    id: w.balls().id[c.e2 as usize],
                }),
                ContactKind::BallFacet => Dynamic::from(WallRef {
                    id: w.walls()[c.e2 as usize].id,
                }),
            }
        }),
        ("contact.model", |w, i| {
            Dynamic::from(
                w.registry()
                    .get(w.contacts().list[i].model as usize)
                    .get()
                    .name()
                    .to_string(),
            )
        }),
        ("contact.type", |w, i| {
            let c = &w.contacts().list[i];
            Dynamic::from(
                w.ends_type(c.kind, c.e1 as usize, c.e2 as usize)
                    .name()
                    .to_string(),
            )
        }),
        ("contact.active", |w, i| {
            Dynamic::from(w.contacts().list[i].active)
        }),
        ("contact.force.global", |w, i| {
            let (q, _) = quantity::CONTACT
                .find("force")
                .expect("the contact table has force");
            api::value_to_dynamic((q.get)(w, i))
        }),
    ];
    for (name, f) in getters {
        let sh = sh.clone();
        get!(r, name, move |mut c: ContactRef| -> R<Dynamic> {
            let w = lock_world(&sh);
            let i = c.index(&w)?;
            Ok(f(&w, i))
        });
    }
    {
        let sh = sh.clone();
        get!(r, "contact.prop", move |mut c: ContactRef,
                                      name: &str|
              -> R<Dynamic> {
            api::contact_prop(&lock_world(&sh), &mut c, name, "contact.prop")
        });
    }
    let sh = sh.clone();
    set!(r, "contact.prop", move |mut c: ContactRef,
                                  name: &str,
                                  v: Dynamic|
          -> R<()> {
        api::set_contact_prop(&mut lock_world(&sh), &mut c, name, &v, "contact.prop")
    });
}

fn measures(r: &mut Reg, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        get!(r, "measure.find", move |id: INT| -> Dynamic {
            api::measure_find(&lock_world(&sh), id)
        });
    }
    get!(r, "measure.id", |m: MeasureRef| m.id as INT);
    {
        let sh = sh.clone();
        get!(r, "measure.list", move || -> Array {
            lock_world(&sh)
                .measures()
                .iter()
                .map(|m| Dynamic::from(MeasureRef { id: m.id }))
                .collect()
        });
    }
    {
        let sh = sh.clone();
        get!(r, "measure.num", move || lock_world(&sh).measures().len()
            as INT);
    }
    for q in crate::model::records::measure::QUANTITIES {
        let name = format!(
            "measure.{}",
            q.replace("strainrate", "strain.rate").replace('-', ".")
        );
        let sh = sh.clone();
        let q = q.to_string();
        get!(r, &name, move |m: MeasureRef| -> R<f64> {
            api::measure_quantity(&lock_world(&sh), m.id, &q)
        });
    }
    // `measure.stress(mp, i, j)`: one component (PFC's indices from 1).
    for (name, strain) in [("measure.stress", false), ("measure.strain.rate", true)] {
        let sh = sh.clone();
        get!(r, name, move |m: MeasureRef,
                            i: Dynamic,
                            j: Dynamic|
              -> R<f64> {
            let w = lock_world(&sh);
            let ms = w
                .measures()
                .iter()
                .find(|x| x.id == m.id)
                .ok_or_else(|| format!("measure {} does not exist", m.id))?;
            let t = Matrix::tensor(if strain {
                ms.strain_rate(&w)
            } else {
                ms.stress(&w)
            });
            Ok(t.v[idx(&i, 2, "measure row")? * 2 + idx(&j, 2, "measure column")?])
        });
    }
    for (name, strain) in [("measure.stress", false), ("measure.strain.rate", true)] {
        let sh = sh.clone();
        get!(r, name, move |m: MeasureRef| -> R<Matrix> {
            let w = lock_world(&sh);
            let ms = w
                .measures()
                .iter()
                .find(|x| x.id == m.id)
                .ok_or_else(|| format!("measure {} does not exist", m.id))?;
            Ok(Matrix::tensor(if strain {
                ms.strain_rate(&w)
            } else {
                ms.stress(&w)
            }))
        });
    }
    let sh = sh.clone();
    get!(r, "measure.pos", move |m: MeasureRef| -> R<Vec2> {
        let w = lock_world(&sh);
        let ms = w
            .measures()
            .iter()
            .find(|x| x.id == m.id)
            .ok_or_else(|| format!("measure {} does not exist", m.id))?;
        Ok(ms.pos)
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn strings_are_built_as_fish_builds_them() {
        let a = [
            Dynamic::from("x"),
            Dynamic::from(2 as INT),
            Dynamic::from(0.5),
        ];
        assert_eq!(
            build_string("%1_t%2.png %3 %4 100%", &a),
            "x_t2.png 0.5 %4 100%"
        );
        assert_eq!(
            command_word(&Dynamic::from(0.1 + 0.2)),
            "0.30000000000000004"
        );
        assert_eq!(
            command_word(&Dynamic::from(Vec2::new(1.0, -2.5))),
            "(1.0,-2.5)"
        );
    }
}
