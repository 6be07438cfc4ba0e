//! The rhai scripting API of DESIGN §4: `mech`, `ball`, `wall`, `contact`,
//! `measure`, `history`, `command`, `report`, `param`, `vec`, `out`, `table`.
//!
//! Objects are small handles (an id) resolved against the shared world on
//! every access, so they stay valid as storage is re-sorted and report a
//! clear error once the body is gone. To add an object: define a handle type,
//! register it in [`build_engine`], and add its global name to
//! [`BUILTIN_OBJECTS`].

use super::{call_fn, lock_world, Shared};

use crate::contact_models::{find_prop, PropValue};
use crate::math::Vec2;
use crate::model::contact::ContactKind;
use crate::model::quantity;
use crate::model::World;
use rhai::{Array, Dynamic, Engine, EvalAltResult, Map, NativeCallContext, FLOAT, INT};
use std::sync::Arc;

pub(crate) type R<T> = Result<T, Box<EvalAltResult>>;

/// Global object names the resolver provides.
pub const BUILTIN_OBJECTS: &[&str] = &[
    "mech", "ball", "wall", "contact", "measure", "history", "out", "table", "plot", "rheo",
    "clump", "budget",
];

/// `mech`: model-level values.
#[derive(Clone, Copy)]
pub struct Mech;
/// `budget`: the force and energy budget (`model budget`).
#[derive(Clone, Copy)]
pub struct BudgetApi;
/// `ball`: the ball collection.
#[derive(Clone, Copy)]
pub struct BallApi;
/// `wall`: the wall collection.
#[derive(Clone, Copy)]
pub struct WallApi;
/// `contact`: the contact collection.
#[derive(Clone, Copy)]
pub struct ContactApi;
/// `measure`: measurement circles.
#[derive(Clone, Copy)]
pub struct MeasureApi;
/// `history`: recorded histories.
#[derive(Clone, Copy)]
pub struct HistoryApi;
/// `out`: the run's output folder.
#[derive(Clone, Copy)]
pub struct OutApi;
/// `table`: CSV tables.
#[derive(Clone, Copy)]
pub struct TableApi;
/// `plot`: pictures of script-made data (`plot.xy`).
#[derive(Clone, Copy)]
pub struct PlotApi;

/// A ball handle.
#[derive(Clone, Copy, Debug)]
pub struct BallRef {
    /// Ball id.
    pub id: u64,
}
/// A wall handle.
#[derive(Clone, Copy, Debug)]
pub struct WallRef {
    /// Wall id.
    pub id: u64,
}
/// A measurement-circle handle.
#[derive(Clone, Copy, Debug)]
pub struct MeasureRef {
    /// Circle id.
    pub id: u64,
}
/// A fracture-set handle (`dfn.find`).
#[derive(Clone, Copy, Debug)]
pub struct DfnRef {
    /// Set id.
    pub id: u64,
}
/// A fracture handle (`fracture.create`).
#[derive(Clone, Copy, Debug)]
pub struct FractureRef {
    /// Fracture id.
    pub id: u64,
}
/// A contact handle (id plus a storage hint).
#[derive(Clone, Copy, Debug)]
pub struct ContactRef {
    /// Contact id.
    pub id: u64,
    pub(crate) hint: usize,
}

impl ContactRef {
    /// A handle for a contact id.
    pub fn new(id: u64) -> ContactRef {
        ContactRef { id, hint: 0 }
    }
    pub(crate) fn index(&mut self, w: &World) -> R<usize> {
        if w.contacts()
            .list
            .get(self.hint)
            .is_some_and(|c| c.id == self.id)
        {
            return Ok(self.hint);
        }
        match w.contacts().index_of_id(self.id) {
            Some(i) => {
                self.hint = i;
                Ok(i)
            }
            None => Err(format!("contact {} no longer exists", self.id).into()),
        }
    }
}

/// A number from an INT or FLOAT.
pub fn to_f64(d: &Dynamic) -> Option<f64> {
    if let Ok(f) = d.as_float() {
        return Some(f);
    }
    d.as_int().ok().map(|i| i as f64)
}

pub(crate) fn num(d: &Dynamic, what: &str) -> R<f64> {
    to_f64(d).ok_or_else(|| format!("{what}: expected a number, got {}", d.type_name()).into())
}

pub(crate) fn vecv(d: &Dynamic, what: &str) -> R<Vec2> {
    if let Some(v) = d.clone().try_cast::<Vec2>() {
        return Ok(v);
    }
    if let Some(a) = d.clone().try_cast::<Array>() {
        if a.len() == 2 {
            return Ok(Vec2::new(num(&a[0], what)?, num(&a[1], what)?));
        }
    }
    Err(format!("{what}: expected vec(x, y), got {}", d.type_name()).into())
}

/// Plain rhai values and body, contact and circle handles to JSON (for
/// saving globals); None for other types.
pub fn dynamic_to_json(d: &Dynamic) -> Option<serde_json::Value> {
    use serde_json::Value as J;
    if d.is_unit() {
        return Some(J::Null);
    }
    if let Ok(b) = d.as_bool() {
        return Some(J::Bool(b));
    }
    if let Ok(i) = d.as_int() {
        return Some(J::from(i));
    }
    if let Ok(f) = d.as_float() {
        return serde_json::Number::from_f64(f).map(J::Number);
    }
    if let Some(s) = d.clone().try_cast::<rhai::ImmutableString>() {
        return Some(J::String(s.to_string()));
    }
    if let Some(v) = d.clone().try_cast::<Vec2>() {
        let mut o = serde_json::Map::new();
        o.insert("$vec".into(), J::Array(vec![J::from(v.x), J::from(v.y)]));
        return Some(J::Object(o));
    }
    // Handles by id (ids survive a save and restore).
    let handle = |tag: &str, id: u64| {
        let mut o = serde_json::Map::new();
        o.insert(tag.into(), J::from(id));
        Some(J::Object(o))
    };
    if let Some(h) = d.clone().try_cast::<BallRef>() {
        return handle("$ball", h.id);
    }
    if let Some(h) = d.clone().try_cast::<WallRef>() {
        return handle("$wall", h.id);
    }
    if let Some(h) = d.clone().try_cast::<ContactRef>() {
        return handle("$contact", h.id);
    }
    if let Some(h) = d.clone().try_cast::<MeasureRef>() {
        return handle("$measure", h.id);
    }
    if let Some(h) = d.clone().try_cast::<super::clump_api::ClumpRef>() {
        return handle("$clump", h.id);
    }
    if let Some(h) = d.clone().try_cast::<DfnRef>() {
        return handle("$dfn", h.id);
    }
    if let Some(h) = d.clone().try_cast::<FractureRef>() {
        return handle("$fracture", h.id);
    }
    if let Some(a) = d.clone().try_cast::<Array>() {
        return a
            .iter()
            .map(dynamic_to_json)
            .collect::<Option<Vec<_>>>()
            .map(J::Array);
    }
    if let Some(m) = d.clone().try_cast::<Map>() {
        let mut o = serde_json::Map::new();
        for (k, v) in m {
            o.insert(k.to_string(), dynamic_to_json(&v)?);
        }
        return Some(J::Object(o));
    }
    None
}

/// A handle saved by [`dynamic_to_json`] (`{"$wall": id}`), if `o` is one.
fn handle_from_json(o: &serde_json::Map<String, serde_json::Value>) -> Option<Dynamic> {
    let (tag, v) = o.iter().next().filter(|_| o.len() == 1)?;
    let id = v.as_u64()?;
    Some(match tag.as_str() {
        "$ball" => Dynamic::from(BallRef { id }),
        "$wall" => Dynamic::from(WallRef { id }),
        "$contact" => Dynamic::from(ContactRef::new(id)),
        "$measure" => Dynamic::from(MeasureRef { id }),
        "$dfn" => Dynamic::from(DfnRef { id }),
        "$clump" => Dynamic::from(super::clump_api::ClumpRef { id }),
        "$fracture" => Dynamic::from(FractureRef { id }),
        _ => return None,
    })
}

/// The global that holds FISH function `name`'s value between calls.
pub(crate) fn fn_value_key(name: &str) -> String {
    format!("__fv_{name}")
}

/// JSON back to rhai values.
pub fn json_to_dynamic(j: &serde_json::Value) -> Dynamic {
    use serde_json::Value as J;
    match j {
        J::Null => Dynamic::UNIT,
        J::Bool(b) => Dynamic::from(*b),
        J::Number(n) => match n.as_i64() {
            Some(i) if !n.is_f64() => Dynamic::from(i as INT),
            _ => Dynamic::from(n.as_f64().unwrap_or(f64::NAN) as FLOAT),
        },
        J::String(s) => Dynamic::from(s.clone()),
        J::Array(a) => Dynamic::from(a.iter().map(json_to_dynamic).collect::<Array>()),
        J::Object(o) if o.len() == 1 && o.contains_key("$vec") => {
            match o["$vec"]
                .as_array()
                .map(|a| a.iter().map(|x| x.as_f64()).collect::<Vec<_>>())
            {
                Some(a) if a.len() == 2 && a.iter().all(|x| x.is_some()) => {
                    Dynamic::from(Vec2::new(a[0].unwrap_or(0.0), a[1].unwrap_or(0.0)))
                }
                _ => Dynamic::UNIT,
            }
        }
        J::Object(o) => {
            if let Some(h) = handle_from_json(o) {
                return h;
            }
            let mut m = Map::new();
            for (k, v) in o {
                m.insert(k.as_str().into(), json_to_dynamic(v));
            }
            Dynamic::from(m)
        }
    }
}

pub(crate) fn ball_index(w: &World, id: u64) -> R<usize> {
    w.balls()
        .index_of(id)
        .ok_or_else(|| format!("ball {id} does not exist").into())
}

pub(crate) fn wall_index(w: &World, id: u64) -> R<usize> {
    w.walls()
        .iter()
        .position(|x| x.id == id)
        .ok_or_else(|| format!("wall {id} does not exist").into())
}

pub(crate) fn prop_to_dynamic(v: PropValue) -> Dynamic {
    match v {
        PropValue::Real(x) => Dynamic::from(x),
        PropValue::Int(i) => Dynamic::from(i as INT),
        PropValue::Bool(b) => Dynamic::from(b),
        PropValue::Vec(v) => Dynamic::from(v),
        PropValue::List(l) => Dynamic::from(l.into_iter().map(Dynamic::from).collect::<Array>()),
    }
}

/// Builds the engine with the API registered.
pub fn build_engine(sh: Arc<Shared>) -> Engine {
    let mut e = limited_engine();
    register_objects(&mut e, &sh);
    register_globals(&mut e, &sh);
    register_command(&mut e, &sh);
    register_vec(&mut e);
    register_mech(&mut e, &sh);
    register_budget(&mut e, &sh);
    register_balls(&mut e, &sh);
    register_walls(&mut e, &sh);
    register_contacts(&mut e, &sh);
    super::clump_api::register(&mut e, &sh);
    register_misc(&mut e, &sh);
    super::rheo_api::register(&mut e);
    crate::fish::intrinsics::register(&mut e, &sh);
    e
}

/// A bare engine under the limits every script runs with: no modules,
/// bounded work and depth, and a stop on Ctrl-C.
fn limited_engine() -> Engine {
    let mut e = Engine::new();
    e.set_module_resolver(rhai::module_resolvers::DummyModuleResolver::new());
    e.set_max_operations(super::MAX_OPERATIONS);
    e.set_max_call_levels(64);
    e.set_max_expr_depths(128, 128);
    e.on_progress(|_| {
        if super::INTERRUPT.load(std::sync::atomic::Ordering::Relaxed) {
            Some(Dynamic::from("interrupted (Ctrl-C)"))
        } else {
            None
        }
    });
    e
}

/// Resolves names no local variable holds: host-held globals first, then
/// the objects of [`BUILTIN_OBJECTS`], so scripts use them undeclared.
fn register_objects(e: &mut Engine, sh: &Arc<Shared>) {
    let sh = sh.clone();
    #[allow(deprecated)]
    e.on_var(move |name, _, ctx| {
        if ctx.scope().contains(name) {
            return Ok(None);
        }
        if let Some(v) = sh.globals.read().ok().and_then(|g| g.get(name).cloned()) {
            return Ok(Some(v));
        }
        let obj = builtin_object(name);
        if obj.is_some() {
            return Ok(obj);
        }
        // FISH names are case-insensitive and kept in lower case, so rhai
        // finds a FISH global `numPnt` as `numpnt`.
        if name.bytes().any(|b| b.is_ascii_uppercase()) {
            let low = name.to_ascii_lowercase();
            if let Some(v) = sh.globals.read().ok().and_then(|g| g.get(&low).cloned()) {
                return Ok(Some(v));
            }
        }
        // A FISH name that means a function defined after the code that
        // reads it (`wlx` for `wlx()`).
        if super::fn_exists(&sh, name) {
            return call_fn(ctx.engine(), &sh, name, vec![])
                .map(Some)
                .map_err(|e| e.into());
        }
        Ok(None)
    });
}

/// The objects of [`BUILTIN_OBJECTS`] by name.
fn builtin_object(name: &str) -> Option<Dynamic> {
    match name {
        "mech" => Some(Dynamic::from(Mech)),
        "ball" => Some(Dynamic::from(BallApi)),
        "wall" => Some(Dynamic::from(WallApi)),
        "contact" => Some(Dynamic::from(ContactApi)),
        "measure" => Some(Dynamic::from(MeasureApi)),
        "history" => Some(Dynamic::from(HistoryApi)),
        "out" => Some(Dynamic::from(OutApi)),
        "table" => Some(Dynamic::from(TableApi)),
        "plot" => Some(Dynamic::from(PlotApi)),
        "rheo" => Some(Dynamic::from(super::rheo_api::RheoApi)),
        "clump" => Some(Dynamic::from(super::clump_api::ClumpApi)),
        "budget" => Some(Dynamic::from(BudgetApi)),
        _ => None,
    }
}

/// `__gdef` and `__at`, which the preprocessor writes for global variables
/// and for `@name` in command lines (a global or a zero-argument function).
fn register_globals(e: &mut Engine, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        e.register_fn("__gdef", move |name: &str| {
            if let Ok(mut g) = sh.globals.write() {
                g.insert(name.to_string(), Dynamic::UNIT.into_shared());
            }
        });
    }
    // A FISH function's value between calls (`__fv_get`, `__fv_set`, which
    // the FISH translation writes), held as the global `__fv_<name>`.
    {
        let sh = sh.clone();
        e.register_fn("__fv_get", move |name: &str| -> Dynamic {
            sh.globals
                .read()
                .ok()
                .and_then(|g| g.get(&fn_value_key(name)).map(|v| v.flatten_clone()))
                .unwrap_or(Dynamic::from(0 as INT))
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("__fv_set", move |name: &str, v: Dynamic| -> Dynamic {
            if let Ok(mut g) = sh.globals.write() {
                g.insert(fn_value_key(name), v.clone());
            }
            v
        });
    }
    let sh = sh.clone();
    e.register_fn(
        "__at",
        move |ctx: NativeCallContext, name: &str| -> R<Dynamic> {
            if let Some(v) = sh.globals.read().ok().and_then(|g| g.get(name).cloned()) {
                return Ok(v.flatten_clone());
            }
            if super::fn_exists(&sh, name) {
                return call_fn(ctx.engine(), &sh, name, vec![]).map_err(|e| e.into());
            }
            Err(format!("@{name}: no variable or zero-argument function of this name").into())
        },
    );
}

/// `__cmd` (the preprocessor's command lines) and `command`: run a command
/// line, echoing it when asked and printing only listings.
fn register_command(e: &mut Engine, sh: &Arc<Shared>) {
    for fname in ["__cmd", "command"] {
        let sh = sh.clone();
        e.register_fn(fname, move |ctx: NativeCallContext, line: &str| -> R<()> {
            super::exec_command(ctx.engine(), &sh, line)
                .map(|_| ())
                .map_err(|err| err.to_string().into())
        });
    }
}

/// The `vec` type: constructors from any mix of integers and reals, its
/// components, arithmetic and printing.
fn register_vec(e: &mut Engine) {
    e.register_type_with_name::<Vec2>("vec")
        .register_fn("vec", |x: FLOAT, y: FLOAT| Vec2::new(x, y))
        .register_fn("vec", |x: INT, y: INT| Vec2::new(x as f64, y as f64))
        .register_fn("vec", |x: INT, y: FLOAT| Vec2::new(x as f64, y))
        .register_fn("vec", |x: FLOAT, y: INT| Vec2::new(x, y as f64))
        .register_get_set("x", |v: &mut Vec2| v.x, |v: &mut Vec2, x: FLOAT| v.x = x)
        .register_get_set("y", |v: &mut Vec2| v.y, |v: &mut Vec2, y: FLOAT| v.y = y)
        .register_fn("+", |a: Vec2, b: Vec2| a + b)
        .register_fn("-", |a: Vec2, b: Vec2| a - b)
        .register_fn("-", |a: Vec2| -a)
        .register_fn("*", |a: Vec2, s: FLOAT| a * s)
        .register_fn("*", |s: FLOAT, a: Vec2| a * s)
        .register_fn("*", |a: Vec2, s: INT| a * s as f64)
        .register_fn("*", |s: INT, a: Vec2| a * s as f64)
        .register_fn("/", |a: Vec2, s: FLOAT| a / s)
        .register_fn("/", |a: Vec2, s: INT| a / s as f64)
        .register_fn("==", |a: Vec2, b: Vec2| a == b)
        .register_fn("dot", |a: Vec2, b: Vec2| a.dot(b))
        .register_fn("length", |a: &mut Vec2| a.length())
        .register_fn("to_string", |a: &mut Vec2| format!("({:?},{:?})", a.x, a.y))
        .register_fn("to_debug", |a: &mut Vec2| {
            format!("vec({:?}, {:?})", a.x, a.y)
        });
}

/// Commands whose output is printed inside scripts (listings and help);
/// others stay quiet in scripts.
pub fn is_listing(line: &str) -> bool {
    let l = line.to_ascii_lowercase();
    l.split_whitespace().any(|w| w == "list" || w == "help") || l.trim_start().starts_with("help")
}

/// `budget.get()`: the window of `model budget` as a map (`cycles`,
/// `time`, `shares` by part name, `scene` terms, `models` by name with
/// their parts, energies and members in series); `budget.share(part)`:
/// the scene's share of parts of that name (0 when no model has one).
fn register_budget(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<BudgetApi>("Budget");
    {
        let sh = sh.clone();
        e.register_fn("get", move |_: &mut BudgetApi| -> R<Map> {
            let w = lock_world(&sh);
            if w.budget().cycles() == 0 {
                return Err(
                    "budget.get: no cycles in the budget yet: model budget on, then model cycle N"
                        .into(),
                );
            }
            Ok(budget_map(&w.budget_report()))
        });
    }
    let sh = sh.clone();
    e.register_fn("share", move |_: &mut BudgetApi, part: &str| -> R<f64> {
        let w = lock_world(&sh);
        if w.budget().cycles() == 0 {
            return Err(
                "budget.share: no cycles in the budget yet: model budget on, then model cycle N"
                    .into(),
            );
        }
        Ok(w.budget_report().share(part))
    });
}

/// The map of [`register_budget`].
fn budget_map(r: &crate::model::budget::Report) -> Map {
    let f = |x: f64| Dynamic::from(x as FLOAT);
    let mut m = Map::new();
    m.insert("cycles".into(), Dynamic::from(r.cycles as INT));
    m.insert("time".into(), f(r.time));
    let mut shares = Map::new();
    for n in r.part_names() {
        shares.insert(n.as_str().into(), f(r.share(&n)));
    }
    m.insert("shares".into(), shares.into());
    let mut scene = Map::new();
    for (n, v) in &r.scene {
        let key: String = n
            .chars()
            .filter(|c| !matches!(c, '(' | ')'))
            .map(|c| if c == ' ' { '_' } else { c })
            .collect();
        scene.insert(key.into(), f(*v));
    }
    m.insert("scene".into(), scene.into());
    let mut models = Map::new();
    for ms in &r.models {
        let steps = ms.contact_steps.max(1) as f64;
        let of = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
        let mut mm = Map::new();
        mm.insert(
            "contact_steps".into(),
            Dynamic::from(ms.contact_steps as INT),
        );
        mm.insert("share".into(), f(of(ms.force_sum, r.force_sum)));
        mm.insert("closure".into(), f(ms.closure));
        let mut parts = Map::new();
        for (n, p) in &ms.parts {
            let mut pm = Map::new();
            pm.insert("mean_force".into(), f(p.force_sum / steps));
            pm.insert("max_force".into(), f(p.force_max));
            pm.insert("mean_moment".into(), f(p.moment_sum / steps));
            pm.insert("max_moment".into(), f(p.moment_max));
            pm.insert("share_model".into(), f(of(p.force_sum, ms.force_sum)));
            pm.insert("share".into(), f(of(p.force_sum, r.force_sum)));
            pm.insert("work".into(), f(p.work));
            parts.insert(n.as_str().into(), pm.into());
        }
        mm.insert("parts".into(), parts.into());
        let mut en = Map::new();
        for (n, v) in &ms.energies {
            en.insert(n.as_str().into(), f(*v));
        }
        mm.insert("energies".into(), en.into());
        if let Some(s) = &ms.series {
            let ed = ms
                .energies
                .iter()
                .find(|(n, _)| n == "edashpot")
                .map_or(0.0, |e| e.1);
            let mut sm = Map::new();
            sm.insert("springs_stored".into(), f(s.spring_change));
            sm.insert("kelvin_springs_stored".into(), f(s.kelvin_change));
            sm.insert("kelvin_dashpots".into(), f(s.kelvin_dashpots));
            sm.insert("maxwell_dashpot".into(), f(ed - s.kelvin_dashpots));
            mm.insert("series".into(), sm.into());
        }
        models.insert(ms.name.as_str().into(), mm.into());
    }
    m.insert("models".into(), models.into());
    m
}

fn register_mech(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<Mech>("Mech");
    let get = |e: &mut Engine, name: &str, f: fn(&World) -> f64, sh: &Arc<Shared>| {
        let sh = sh.clone();
        e.register_get(name, move |_: &mut Mech| f(&lock_world(&sh)));
    };
    get(e, "age", |w| w.time(), sh);
    get(e, "time", |w| w.time(), sh);
    get(e, "timestep", |w| w.dt(), sh);
    get(e, "ratio_average", |w| w.ratios().average, sh);
    get(e, "ratio_maximum", |w| w.ratios().maximum, sh);
    get(e, "ratio_local", |w| w.ratios().local, sh);
    get(e, "ratio", |w| w.ratios().average, sh);
    get(e, "energy_kinetic", |w| w.kinetic_energy(), sh);
    get(e, "coordination", |w| w.coordination_number(), sh);
    {
        let sh = sh.clone();
        e.register_get("step", move |_: &mut Mech| lock_world(&sh).step() as INT);
    }
    {
        let sh = sh.clone();
        e.register_fn("energy", move |_: &mut Mech, name: &str| -> R<f64> {
            lock_world(&sh)
                .energy_by_name(name)
                .ok_or_else(|| format!("mech.energy: unknown energy '{name}'").into())
        });
    }
    {
        // `mech.advice()`: `model advise`'s suggestions as maps of topic
        // and text.
        let sh = sh.clone();
        e.register_fn("advice", move |_: &mut Mech| -> Array {
            lock_world(&sh)
                .advice()
                .into_iter()
                .map(|a| {
                    let mut m = Map::new();
                    m.insert("topic".into(), a.topic.into());
                    m.insert("text".into(), a.text.into());
                    Dynamic::from(m)
                })
                .collect()
        });
    }
    {
        // `mech.profile()`: the cost profile's rows (`model profile`) as
        // maps of name, depth, calls, seconds, items and share.
        let sh = sh.clone();
        e.register_fn("profile", move |_: &mut Mech| -> Array {
            lock_world(&sh)
                .profile_rows()
                .into_iter()
                .map(|r| {
                    let mut m = Map::new();
                    m.insert("name".into(), r.name.into());
                    m.insert("depth".into(), Dynamic::from(r.depth as INT));
                    m.insert("calls".into(), Dynamic::from(r.calls as INT));
                    m.insert("seconds".into(), Dynamic::from(r.secs as FLOAT));
                    m.insert("items".into(), Dynamic::from(r.items as INT));
                    m.insert("share".into(), Dynamic::from(r.share as FLOAT));
                    Dynamic::from(m)
                })
                .collect()
        });
    }
    {
        let sh = sh.clone();
        e.register_get("state_hash", move |_: &mut Mech| {
            format!("{:016x}", lock_world(&sh).state_hash())
        });
    }
}

/// A script handle of an object the quantity tables describe.
pub(crate) trait Handle: Clone + Send + Sync + 'static {
    /// `b`, `w` or `c`, for messages (`b.radius: ...`).
    const PREFIX: &'static str;
    /// The object's storage index now, or an error when it is gone.
    fn index(&mut self, w: &World) -> R<usize>;
}

impl Handle for BallRef {
    const PREFIX: &'static str = "b";
    fn index(&mut self, w: &World) -> R<usize> {
        ball_index(w, self.id)
    }
}

impl Handle for WallRef {
    const PREFIX: &'static str = "w";
    fn index(&mut self, w: &World) -> R<usize> {
        wall_index(w, self.id)
    }
}

impl Handle for ContactRef {
    const PREFIX: &'static str = "c";
    fn index(&mut self, w: &World) -> R<usize> {
        ContactRef::index(self, w)
    }
}

pub(crate) fn value_to_dynamic(v: quantity::Value) -> Dynamic {
    match v {
        quantity::Value::Scalar(x) => Dynamic::from(x),
        quantity::Value::Vector(v) => Dynamic::from(v),
    }
}

/// Registers a getter (and the component getters `NAME_x`, `NAME_y` of a
/// vector) for every row of `table` with a script name, and a setter for
/// every row users may set.
fn register_table<T: Handle>(
    e: &mut Engine,
    sh: &Arc<Shared>,
    table: &'static quantity::Table<usize>,
) {
    for q in table.rows.iter().filter(|q| !q.script.is_empty()) {
        let mut parts = vec![(q.script.to_string(), quantity::Part::Whole)];
        if q.is_vector() {
            parts.push((format!("{}_x", q.script), quantity::Part::X));
            parts.push((format!("{}_y", q.script), quantity::Part::Y));
        }
        for (name, part) in parts {
            let sh = sh.clone();
            e.register_get(&name, move |h: &mut T| -> R<Dynamic> {
                let w = lock_world(&sh);
                let i = h.index(&w)?;
                let v = (q.get)(&w, i);
                Ok(match part {
                    quantity::Part::Whole => value_to_dynamic(v),
                    p => Dynamic::from(v.part(p)),
                })
            });
        }
        let Some(set) = q.set else { continue };
        let sh = sh.clone();
        e.register_set(q.script, move |h: &mut T, v: Dynamic| -> R<()> {
            let what = format!("{}.{}", T::PREFIX, q.script);
            let val = if q.is_vector() {
                quantity::Value::Vector(vecv(&v, &what)?)
            } else {
                let x = num(&v, &what)?;
                if !q.bound.admits(x) {
                    return Err(format!("{what}: must be {}, got {x}", q.bound.wording()).into());
                }
                quantity::Value::Scalar(x)
            };
            let mut w = lock_world(&sh);
            let i = h.index(&w)?;
            set(&mut w, i, val);
            Ok(())
        });
    }
}

/// The `ball` object and ball handles.
fn register_balls(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<BallApi>("BallApi");
    e.register_type_with_name::<BallRef>("Ball");
    register_ball_collection(e, sh);
    register_ball_near(e, sh);
    register_ball_handle(e, sh);
}

/// `ball.num`, `ball.list` and `ball.find`: how scripts get ball handles.
fn register_ball_collection(e: &mut Engine, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        e.register_fn("num", move |_: &mut BallApi| {
            lock_world(&sh).ball_num() as INT
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("list", move |_: &mut BallApi| -> Array {
            ball_list(&lock_world(&sh))
        });
    }
    let sh = sh.clone();
    e.register_fn("find", move |_: &mut BallApi, id: INT| -> Dynamic {
        ball_find(&lock_world(&sh), id)
    });
}

/// Puts ball `id` in group `v` (a string) in the default slot; `what`
/// names the caller in messages.
pub(crate) fn set_ball_group(w: &mut World, id: u64, v: Dynamic, what: &str) -> R<()> {
    let g = v
        .into_string()
        .map_err(|t| format!("{what}: expected a string, got {t}"))?;
    let i = ball_index(w, id)?;
    w.set_ball_group(i, &g, "Default");
    Ok(())
}

/// Handles of every ball.
pub(crate) fn ball_list(w: &World) -> Array {
    w.balls()
        .id
        .iter()
        .enumerate()
        .filter(|&(i, _)| !w.is_pebble(i))
        .map(|(_, &id)| Dynamic::from(BallRef { id }))
        .collect()
}

/// The ball with this id, or `()`.
pub(crate) fn ball_find(w: &World, id: INT) -> Dynamic {
    if id > 0
        && w.balls()
            .index_of(id as u64)
            .is_some_and(|i| !w.is_pebble(i))
    {
        Dynamic::from(BallRef { id: id as u64 })
    } else {
        Dynamic::UNIT
    }
}

/// Handles of every wall.
pub(crate) fn wall_list(w: &World) -> Array {
    w.walls()
        .iter()
        .map(|x| Dynamic::from(WallRef { id: x.id }))
        .collect()
}

/// The wall with this id or name, or `()`. A name finds the wall of that
/// name (any case), or else the one it is the start of followed by digits:
/// box walls by the names PFC scripts use (`vesselLeft` for `vesselLeft4`).
pub(crate) fn wall_find(w: &World, key: &Dynamic) -> Dynamic {
    let id = if let Ok(id) = key.as_int() {
        w.walls()
            .iter()
            .find(|x| id > 0 && x.id == id as u64)
            .map(|x| x.id)
    } else {
        let name = key.to_string();
        w.walls()
            .iter()
            .find(|x| x.is_named(&name))
            .or_else(|| w.walls().iter().find(|x| x.answers_to(&name)))
            .map(|x| x.id)
    };
    id.map(|id| Dynamic::from(WallRef { id }))
        .unwrap_or(Dynamic::UNIT)
}

/// Handles of the contacts, of one type when `kind` is given.
pub(crate) fn contact_list(w: &World, kind: Option<&str>, what: &str) -> R<Array> {
    use crate::model::contact::EndsType;
    let t = match kind {
        None => None,
        Some(s) => Some(EndsType::parse(s).ok_or_else(|| {
            format!(
                "{what}: unknown contact type '{s}' (ball-ball, ball-pebble, pebble-pebble, ball-facet, pebble-facet)"
            )
        })?),
    };
    Ok(w.contacts()
        .list
        .iter()
        .enumerate()
        .filter(|(_, c)| t.is_none_or(|t| w.ends_type(c.kind, c.e1 as usize, c.e2 as usize) == t))
        .map(|(i, c)| Dynamic::from(ContactRef { id: c.id, hint: i }))
        .collect())
}

/// The measurement circle with this id, or `()`.
pub(crate) fn measure_find(w: &World, id: INT) -> Dynamic {
    if w.measures().iter().any(|m| id > 0 && m.id == id as u64) {
        Dynamic::from(MeasureRef { id: id as u64 })
    } else {
        Dynamic::UNIT
    }
}

/// Quantity `q` (`porosity`, `stress-xx`, …) of circle `id`.
pub(crate) fn measure_quantity(w: &World, id: u64, q: &str) -> R<f64> {
    let ms = w
        .measures()
        .iter()
        .find(|x| x.id == id)
        .ok_or_else(|| format!("measure {id} does not exist"))?;
    ms.quantity(w, q)
        .ok_or_else(|| format!("unknown quantity {q}").into())
}

/// The ball whose surface is nearest `p` (across periodic boundaries), or
/// `()` without balls (rhai's `ball.near`, FISH's `ball.near`).
pub(crate) fn nearest_ball(w: &World, p: Vec2) -> Dynamic {
    let mut best: Option<(f64, u64)> = None;
    for i in 0..w.balls().len() {
        let d = match &w.domain() {
            Some(dm) => dm.delta(p, w.balls().pos[i]).length(),
            None => (w.balls().pos[i] - p).length(),
        } - w.balls().radius[i];
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, w.balls().id[i]));
        }
    }
    best.map(|(_, id)| Dynamic::from(BallRef { id }))
        .unwrap_or(Dynamic::UNIT)
}

/// Handles of the contacts of ball `i` (storage index).
pub(crate) fn ball_contacts(w: &World, i: u32) -> Array {
    w.contacts()
        .list
        .iter()
        .enumerate()
        .filter(|(_, c)| c.e1 == i || (c.kind == ContactKind::BallBall && c.e2 == i))
        .map(|(k, c)| Dynamic::from(ContactRef { id: c.id, hint: k }))
        .collect()
}

/// Handles of the contacts of wall `k` (storage index).
pub(crate) fn wall_contacts(w: &World, k: u32) -> Array {
    w.contacts()
        .list
        .iter()
        .enumerate()
        .filter(|(_, c)| c.kind == ContactKind::BallFacet && c.e2 == k)
        .map(|(i, c)| Dynamic::from(ContactRef { id: c.id, hint: i }))
        .collect()
}

/// Property `name` of contact `c`'s model; `what` names the caller in
/// messages.
pub(crate) fn contact_prop(w: &World, c: &mut ContactRef, name: &str, what: &str) -> R<Dynamic> {
    let i = c.index(w)?;
    let m = w.registry().get(w.contacts().list[i].model as usize).get();
    let pi = find_prop(m.props(), name)
        .ok_or_else(|| format!("{what}: model {} has no property '{name}'", m.name()))?;
    Ok(prop_to_dynamic(m.get_prop(w.contacts().row(i), pi)))
}

/// Sets property `name` of contact `c`'s model (the model checks it).
pub(crate) fn set_contact_prop(
    w: &mut World,
    c: &mut ContactRef,
    name: &str,
    v: &Dynamic,
    what: &str,
) -> R<()> {
    let i = c.index(w)?;
    let m = w.registry().get(w.contacts().list[i].model as usize).get();
    if find_prop(m.props(), name).is_none() {
        return Err(format!("{what}: model {} has no property '{name}'", m.name()).into());
    }
    let pv = script_prop_value(v)?;
    w.set_contact_props(&[i], &[(name.to_string(), pv, None)])
        .map_err(|e| format!("{what}: {e}").into())
}

/// `ball.near(x, y)` and `ball.near(v)`: the ball whose surface is nearest
/// a point (across periodic boundaries), or `()` without balls.
fn register_ball_near(e: &mut Engine, sh: &Arc<Shared>) {
    let sh = sh.clone();
    let near = move |x: f64, y: f64| -> Dynamic { nearest_ball(&lock_world(&sh), Vec2::new(x, y)) };
    let n2 = near.clone();
    e.register_fn(
        "near",
        move |_: &mut BallApi, x: Dynamic, y: Dynamic| -> R<Dynamic> {
            Ok(n2(num(&x, "ball.near")?, num(&y, "ball.near")?))
        },
    );
    e.register_fn("near", move |_: &mut BallApi, v: Vec2| -> Dynamic {
        near(v.x, v.y)
    });
}

/// What a ball handle offers besides the quantity table: its group, fixity,
/// contacts and printing.
fn register_ball_handle(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_get("id", |b: &mut BallRef| b.id as INT);
    register_table::<BallRef>(e, sh, &quantity::BALL);
    {
        let sh = sh.clone();
        e.register_get("group", move |b: &mut BallRef| -> R<String> {
            let w = lock_world(&sh);
            let i = ball_index(&w, b.id)?;
            Ok(w.balls().group_name(i).to_string())
        });
    }
    {
        let sh = sh.clone();
        e.register_get("fixed", move |b: &mut BallRef| -> R<INT> {
            let w = lock_world(&sh);
            let i = ball_index(&w, b.id)?;
            Ok(w.balls().fixed[i] as INT)
        });
    }
    {
        let sh = sh.clone();
        e.register_set("group", move |b: &mut BallRef, v: Dynamic| -> R<()> {
            set_ball_group(&mut lock_world(&sh), b.id, v, "b.group")
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("contacts", move |b: &mut BallRef| -> R<Array> {
            let w = lock_world(&sh);
            let i = ball_index(&w, b.id)? as u32;
            Ok(ball_contacts(&w, i))
        });
    }
    e.register_fn("to_string", |b: &mut BallRef| format!("ball {}", b.id));
    e.register_fn("==", |a: BallRef, b: BallRef| a.id == b.id);
}

fn register_walls(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<WallApi>("WallApi");
    e.register_type_with_name::<WallRef>("Wall");
    {
        let sh = sh.clone();
        e.register_fn("num", move |_: &mut WallApi| {
            lock_world(&sh).walls().len() as INT
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("list", move |_: &mut WallApi| -> Array {
            wall_list(&lock_world(&sh))
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("find", move |_: &mut WallApi, id: INT| -> Dynamic {
            wall_find(&lock_world(&sh), &Dynamic::from(id))
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("find", move |_: &mut WallApi, name: &str| -> Dynamic {
            wall_find(&lock_world(&sh), &Dynamic::from(name.to_string()))
        });
    }
    e.register_get("id", |w: &mut WallRef| w.id as INT);
    register_table::<WallRef>(e, sh, &quantity::WALL);
    {
        let sh = sh.clone();
        e.register_get("name", move |r: &mut WallRef| -> R<String> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)?;
            Ok(w.walls()[k].name.clone())
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("contacts", move |r: &mut WallRef| -> R<Array> {
            let w = lock_world(&sh);
            let k = wall_index(&w, r.id)? as u32;
            Ok(wall_contacts(&w, k))
        });
    }
    e.register_fn("to_string", |w: &mut WallRef| format!("wall {}", w.id));
}

/// The `contact` object and contact handles.
fn register_contacts(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<ContactApi>("ContactApi");
    e.register_type_with_name::<ContactRef>("Contact");
    register_contact_collection(e, sh);
    register_contact_getters(e, sh);
    register_contact_props(e, sh);
    register_contact_model_values(e, sh);
    e.register_fn("to_string", |c: &mut ContactRef| {
        format!("contact {}", c.id)
    });
}

/// `contact.num`, `contact.num_active` and `contact.list([type])`: how
/// scripts get contact handles.
fn register_contact_collection(e: &mut Engine, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        e.register_fn("num", move |_: &mut ContactApi| {
            lock_world(&sh).contacts().len() as INT
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("num_active", move |_: &mut ContactApi| {
            lock_world(&sh)
                .contacts()
                .list
                .iter()
                .filter(|c| c.active)
                .count() as INT
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("list", move |_: &mut ContactApi| -> R<Array> {
            contact_list(&lock_world(&sh), None, "contact.list")
        });
    }
    let sh = sh.clone();
    e.register_fn("list", move |_: &mut ContactApi, kind: &str| -> R<Array> {
        contact_list(&lock_world(&sh), Some(kind), "contact.list")
    });
}

/// The read-only getters of a contact handle: the quantity table, its id,
/// the ids of its ends, its type, model and activity.
fn register_contact_getters(e: &mut Engine, sh: &Arc<Shared>) {
    type G = fn(&World, usize) -> Dynamic;
    let getters: [(&str, G); 5] = [
        ("id1", |w, i| {
            Dynamic::from(w.balls().id[w.contacts().list[i].e1 as usize] as INT)
        }),
        ("id2", |w, i| {
            let c = &w.contacts().list[i];
            Dynamic::from(match c.kind {
                ContactKind::BallBall => w.balls().id[c.e2 as usize],
                ContactKind::BallFacet => w.walls()[c.e2 as usize].id,
            } as INT)
        }),
        ("kind", |w, i| {
            let c = &w.contacts().list[i];
            Dynamic::from(
                w.ends_type(c.kind, c.e1 as usize, c.e2 as usize)
                    .name()
                    .to_string(),
            )
        }),
        ("model", |w, i| {
            Dynamic::from(
                w.registry()
                    .get(w.contacts().list[i].model as usize)
                    .get()
                    .name()
                    .to_string(),
            )
        }),
        ("active", |w, i| Dynamic::from(w.contacts().list[i].active)),
    ];
    register_table::<ContactRef>(e, sh, &quantity::CONTACT);
    e.register_get("id", |c: &mut ContactRef| c.id as INT);
    for (name, f) in getters {
        let sh = sh.clone();
        e.register_get(name, move |c: &mut ContactRef| -> R<Dynamic> {
            let w = lock_world(&sh);
            let i = ContactRef::index(c, &w)?;
            Ok(f(&w, i))
        });
    }
}

/// `c.prop(name)` and `c.set_prop(name, value)`: the properties of the
/// contact's model, which differ from model to model.
fn register_contact_props(e: &mut Engine, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        e.register_fn(
            "prop",
            move |c: &mut ContactRef, name: &str| -> R<Dynamic> {
                contact_prop(&lock_world(&sh), c, name, "c.prop")
            },
        );
    }
    let sh = sh.clone();
    e.register_fn(
        "set_prop",
        move |c: &mut ContactRef, name: &str, v: Dynamic| -> R<()> {
            set_contact_prop(&mut lock_world(&sh), c, name, &v, "c.set_prop")
        },
    );
}

/// A script value as a property value (vector, list, flag or number); the
/// model then checks it fits the property.
pub(crate) fn script_prop_value(v: &Dynamic) -> R<PropValue> {
    Ok(if let Some(vv) = v.clone().try_cast::<Vec2>() {
        PropValue::Vec(vv)
    } else if let Some(a) = v.clone().try_cast::<Array>() {
        PropValue::List(
            a.iter()
                .map(|x| num(x, "c.set_prop"))
                .collect::<R<Vec<f64>>>()?,
        )
    } else if let Ok(b) = v.as_bool() {
        PropValue::Bool(b)
    } else {
        PropValue::Real(num(v, "c.set_prop")?)
    })
}

/// `c.force_part(name)` and `c.energy(name)`: the named force parts and
/// energies a model reports, looked up by name without regard to case.
fn register_contact_model_values(e: &mut Engine, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        e.register_fn(
            "force_part",
            move |c: &mut ContactRef, name: &str| -> R<Vec2> {
                let w = lock_world(&sh);
                let i = c.index(&w)?;
                contact_force_part(&w, i, name)
            },
        );
    }
    let sh = sh.clone();
    e.register_fn("energy", move |c: &mut ContactRef, name: &str| -> R<f64> {
        let w = lock_world(&sh);
        let i = c.index(&w)?;
        contact_energy(&w, i, name)
    });
}

/// Force part `name` of contact `i` as (normal, shear); the message lists
/// the parts the model has.
fn contact_force_part(w: &World, i: usize, name: &str) -> R<Vec2> {
    let p = w.registry().get(w.contacts().list[i].model as usize).get();
    if p.force_parts().is_empty() {
        return Err(format!("c.force_part: model {} has no named force parts", p.name()).into());
    }
    let k = p
        .force_parts()
        .iter()
        .position(|f| f.eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            format!(
                "c.force_part: model {} has no force part '{name}' (parts: {})",
                p.name(),
                p.force_parts().join(", ")
            )
        })?;
    let c = &w.contacts().list[i];
    if !c.active {
        return Ok(Vec2::ZERO);
    }
    let [fn_, fs, _] = p
        .force_part(w.contacts().row(i), &crate::model::budget::part_input(c), k)
        .ok_or("c.force_part: the plugin failed")?;
    Ok(Vec2::new(fn_, fs))
}

/// Energy `name` of contact `i`; the message lists the energies the model
/// has.
fn contact_energy(w: &World, i: usize, name: &str) -> R<f64> {
    let m = w.registry().get(w.contacts().list[i].model as usize).get();
    let k = m
        .energies()
        .iter()
        .position(|e| e.eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            format!(
                "c.energy: model {} has no energy '{name}' (energies: {})",
                m.name(),
                m.energies().join(", ")
            )
        })?;
    Ok(m.energy(w.contacts().row(i), k))
}

/// The `measure`, `history`, `out`, `plot` and `table` objects and the
/// `report` and `param` functions.
fn register_misc(e: &mut Engine, sh: &Arc<Shared>) {
    register_measures(e, sh);
    register_histories(e, sh);
    register_report_param(e, sh);
    register_output(e, sh);
    register_input(e);
}

/// `measure.find(id)` and the measured quantities of a circle handle (the
/// names of the `measure` command with `_` for `-`).
fn register_measures(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<MeasureApi>("MeasureApi");
    e.register_type_with_name::<MeasureRef>("Measure");
    {
        let sh = sh.clone();
        e.register_fn("find", move |_: &mut MeasureApi, id: INT| -> Dynamic {
            measure_find(&lock_world(&sh), id)
        });
    }
    for q in crate::model::records::measure::QUANTITIES {
        let sh = sh.clone();
        let prop = q.replace('-', "_");
        let q = q.to_string();
        e.register_get(&prop, move |m: &mut MeasureRef| -> R<f64> {
            measure_quantity(&lock_world(&sh), m.id, &q)
        });
    }
    e.register_get("id", |m: &mut MeasureRef| m.id as INT);
}

/// `history.get`, `history.values` and `history.times`: a recorded history
/// as (step, value) pairs, values or times.
fn register_histories(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<HistoryApi>("HistoryApi");
    {
        let sh = sh.clone();
        e.register_fn("get", move |_: &mut HistoryApi, name: &str| -> R<Array> {
            let w = lock_world(&sh);
            let h = history(&w, name, "history.get")?;
            Ok(h.steps
                .iter()
                .zip(&h.values)
                .map(|(s, v)| Dynamic::from(vec![Dynamic::from(*s as INT), Dynamic::from(*v)]))
                .collect())
        });
    }
    {
        let sh = sh.clone();
        e.register_fn(
            "values",
            move |_: &mut HistoryApi, name: &str| -> R<Array> {
                let w = lock_world(&sh);
                let h = history(&w, name, "history.values")?;
                Ok(h.values.iter().map(|v| Dynamic::from(*v)).collect())
            },
        );
    }
    let sh = sh.clone();
    e.register_fn("times", move |_: &mut HistoryApi, name: &str| -> R<Array> {
        let w = lock_world(&sh);
        let h = history(&w, name, "history.times")?;
        Ok(h.times.iter().map(|v| Dynamic::from(*v)).collect())
    });
}

/// History `name`, or an error naming the script function `what`.
fn history<'w>(
    w: &'w World,
    name: &str,
    what: &str,
) -> R<&'w crate::model::records::history::History> {
    w.histories()
        .find(name)
        .map(|i| &w.histories().list[i])
        .ok_or_else(|| format!("{what}: no history '{name}'").into())
}

/// `report(name, value)`, which prints and records a result,
/// `param(name, default)`, which reads a value given on the command line,
/// and `param_default(name, value)`, which gives the scripts a script
/// calls (`program call`) another default.
fn register_report_param(e: &mut Engine, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        e.register_fn("report", move |name: &str, v: Dynamic| {
            let s = v.to_string();
            if !sh.quiet.load(std::sync::atomic::Ordering::Relaxed) {
                println!("report: {name} = {s}");
            }
            if let Ok(mut r) = sh.reports.lock() {
                r.push((name.to_string(), s));
            }
        });
    }
    let sh = sh.clone();
    {
        let sh = sh.clone();
        e.register_fn("param_default", move |name: &str, v: Dynamic| {
            if let Ok(mut d) = sh.param_defaults.lock() {
                d.insert(name.to_string(), v);
            }
        });
    }
    e.register_fn("param", move |name: &str, default: Dynamic| -> R<Dynamic> {
        // A default set by a calling script replaces the script's own.
        let default = sh
            .param_defaults
            .lock()
            .ok()
            .and_then(|d| d.get(name).cloned())
            .unwrap_or(default);
        let v = match sh.params.get(name) {
            Some(v) => param_value(name, v, default)?,
            None => default,
        };
        if let Ok(mut r) = sh.params_read.lock() {
            r.insert(name.to_string(), super::record::json_value(&v));
        }
        Ok(v)
    });
}

/// The text `v` given for parameter `name` read as the type of its default
/// (integer, number, flag or text), so scripts get the type they expect.
fn param_value(name: &str, v: &str, default: Dynamic) -> R<Dynamic> {
    if default.is_int() {
        return v
            .parse::<INT>()
            .map(Dynamic::from)
            .map_err(|_| format!("param {name}: '{v}' is not an integer").into());
    }
    if default.is_float() {
        return v
            .parse::<FLOAT>()
            .map(Dynamic::from)
            .map_err(|_| format!("param {name}: '{v}' is not a number").into());
    }
    if default.is_bool() {
        return match v {
            "true" | "on" | "1" => Ok(Dynamic::from(true)),
            "false" | "off" | "0" => Ok(Dynamic::from(false)),
            _ => Err(format!("param {name}: '{v}' is not true/false").into()),
        };
    }
    Ok(Dynamic::from(v.to_string()))
}

/// `out.dir()`, `plot.xy(...)` and `table.write(...)`: what scripts write
/// to the run's output folder.
fn register_output(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<OutApi>("OutApi");
    {
        let sh = sh.clone();
        e.register_fn("dir", move |_: &mut OutApi| -> R<String> {
            std::fs::create_dir_all(&sh.out_dir)
                .map_err(|e| format!("out.dir: cannot create {}: {e}", sh.out_dir.display()))?;
            Ok(sh.out_dir.display().to_string())
        });
    }
    {
        let sh = sh.clone();
        e.register_fn(
            "write",
            move |_: &mut OutApi, file: &str, text: &str| -> R<String> {
                let path = out_path(&sh.out_dir, file, "out.write")?;
                std::fs::write(&path, text)
                    .map_err(|e| format!("out.write: cannot write {}: {e}", path.display()))?;
                Ok(path.display().to_string())
            },
        );
    }
    e.register_type_with_name::<PlotApi>("PlotApi");
    e.register_fn(
        "xy",
        |_: &mut PlotApi, xs: Array, ys: Array, opts: Map| -> R<String> {
            plot_xy_script(xs, ys, opts)
        },
    );
    e.register_type_with_name::<TableApi>("TableApi");
    let sh = sh.clone();
    e.register_fn(
        "write",
        move |_: &mut TableApi, file: &str, header: Array, rows: Array| -> R<String> {
            write_table_script(&sh.out_dir, file, header, rows)
        },
    );
}

/// `read_file(path)`: a text file's contents (a parameter file, a record to
/// parse with rhai's `parse_json` or split into lines), relative to the
/// working folder.
fn register_input(e: &mut Engine) {
    e.register_fn("read_file", |path: &str| -> R<String> {
        std::fs::read_to_string(path)
            .map_err(|e| format!("read_file: cannot read '{path}': {e}").into())
    });
}

/// `table.write(file, header, rows)`: a CSV file inside the output folder
/// (a relative path that cannot climb out of it); returns its path.
fn write_table_script(
    out_dir: &std::path::Path,
    file: &str,
    header: Array,
    rows: Array,
) -> R<String> {
    let path = out_path(out_dir, file, "table.write")?;
    let header: Vec<String> = header.iter().map(|h| h.to_string()).collect();
    let mut out = Vec::with_capacity(rows.len());
    for r in rows {
        let r = r
            .try_cast::<Array>()
            .ok_or("table.write: each row must be an array")?;
        out.push(r.iter().map(|c| c.to_string()).collect());
    }
    crate::output::csv::write_table(&path, &header, &out)
        .map_err(|e| format!("table.write: {e}"))?;
    Ok(path.display().to_string())
}

/// `file` inside the output folder (created): a relative path that cannot
/// climb out of it; errors name `func`.
fn out_path(out_dir: &std::path::Path, file: &str, func: &str) -> R<std::path::PathBuf> {
    let rel = std::path::Path::new(file);
    if file.is_empty()
        || rel.is_absolute()
        || rel
            .components()
            .any(|c| matches!(c, std::path::Component::ParentDir))
    {
        return Err(format!("{func}: '{file}' must be a relative path inside out.dir()").into());
    }
    let path = out_dir.join(rel);
    let dir = path.parent().unwrap_or(out_dir);
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{func}: cannot create {}: {e}", dir.display()))?;
    Ok(path)
}

fn num_array(a: &Array, what: &str) -> R<Vec<f64>> {
    a.iter().map(|v| num(v, what)).collect()
}

/// `plot.xy(xs, ys, #{file, title, xlabel, ylabel, label, size})`: one curve
/// from two arrays, or several from arrays of arrays (`label` an array too).
fn plot_xy_script(xs: Array, ys: Array, opts: Map) -> R<String> {
    let get_s = |k: &str| opts.get(k).map(|v| v.to_string()).unwrap_or_default();
    let file = match opts.get("file") {
        Some(f) => f.to_string(),
        None => return Err("plot.xy: options need file: \"name.png\" (or .svg)".into()),
    };
    let nested = xs.first().is_some_and(|v| v.is_array());
    let (xss, yss): (Vec<Array>, Vec<Array>) = if nested {
        let f = |a: Array| -> R<Vec<Array>> {
            a.into_iter()
                .map(|v| {
                    v.try_cast::<Array>()
                        .ok_or_else(|| "plot.xy: expected arrays of numbers".into())
                })
                .collect()
        };
        (f(xs)?, f(ys)?)
    } else {
        (vec![xs], vec![ys])
    };
    if xss.len() != yss.len() {
        return Err(format!("plot.xy: {} x arrays but {} y arrays", xss.len(), yss.len()).into());
    }
    let labels: Vec<String> = match opts.get("label") {
        Some(l) if l.is_array() => l
            .clone()
            .cast::<Array>()
            .iter()
            .map(|v| v.to_string())
            .collect(),
        Some(l) => vec![l.to_string()],
        None => Vec::new(),
    };
    let mut curves = Vec::new();
    for (k, (x, y)) in xss.iter().zip(&yss).enumerate() {
        let (x, y) = (num_array(x, "plot.xy x")?, num_array(y, "plot.xy y")?);
        if x.len() != y.len() {
            return Err(format!(
                "plot.xy: curve {}: {} x values but {} y values",
                k + 1,
                x.len(),
                y.len()
            )
            .into());
        }
        curves.push(crate::output::plot::Curve {
            label: labels
                .get(k)
                .cloned()
                .unwrap_or_else(|| format!("{}", k + 1)),
            points: x.into_iter().zip(y).collect(),
        });
    }
    let size = match opts.get("size") {
        Some(s) => {
            let a = s
                .clone()
                .try_cast::<Array>()
                .ok_or("plot.xy: size must be [width, height]")?;
            let v = num_array(&a, "plot.xy size")?;
            if v.len() != 2 || !v.iter().all(|x| (16.0..=20000.0).contains(x)) {
                return Err("plot.xy: size must be [width, height] between 16 and 20000".into());
            }
            (v[0] as u32, v[1] as u32)
        }
        None => (800, 600),
    };
    crate::output::plot::plot_xy(
        &file,
        size,
        &curves,
        &get_s("title"),
        &get_s("xlabel"),
        &get_s("ylabel"),
    )
    .map_err(|e| format!("plot.xy: {e}"))?;
    Ok(file)
}
