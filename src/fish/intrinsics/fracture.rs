//! FISH intrinsics of fracture sets, fractures and fragments (`dfn.*`,
//! `fracture.*`, `fragment.*`, `ball.fragment`), the part of PFC's DFN
//! logic that crack tracking (`fracture.p2fis`) uses; the records are
//! [`crate::model::records::dfn`].
//!
//! Adding one: a `get!`/`set!` line below, reading or changing
//! `World::dfns`.

use super::{idx, Reg};
use crate::math::Vec2;
use crate::script::api::{self, num, vecv, BallRef, DfnRef, FractureRef, R};
use crate::script::{lock_world, Shared};
use rhai::{Array, Dynamic, INT};
use std::sync::Arc;

/// A script value as stored in a fracture (plain values and handles).
fn stored(v: &Dynamic, what: &str) -> R<serde_json::Value> {
    api::dynamic_to_json(&v.flatten_clone()).ok_or_else(|| {
        format!(
            "{what}: cannot keep a {} (numbers, strings, vectors, handles, arrays)",
            v.type_name()
        )
        .into()
    })
}

/// The two vertices of `fracture.create`'s argument array
/// (`'vertices', 2, v1, v2`).
fn vertices(arg: &Array) -> R<(Vec2, Vec2)> {
    const WHAT: &str = "fracture.create";
    let word = arg
        .first()
        .and_then(|d| d.clone().try_cast::<rhai::ImmutableString>())
        .map(|s| s.to_ascii_lowercase());
    if word.as_deref() != Some("vertices") {
        return Err(format!(
            "{WHAT}: expected an array starting with 'vertices', got {}",
            arg.first()
                .map(|d| d.type_name())
                .unwrap_or("an empty array")
        )
        .into());
    }
    let n = arg.get(1).map(|d| num(d, WHAT)).transpose()?;
    if n != Some(2.0) || arg.len() != 4 {
        return Err(format!(
            "{WHAT}: expected 'vertices', 2 and two vectors (a 2D fracture is a segment), got {} entries",
            arg.len()
        )
        .into());
    }
    Ok((vecv(&arg[2], WHAT)?, vecv(&arg[3], WHAT)?))
}

/// A set named by its handle, its name or its id.
fn set_id(w: &crate::model::World, k: &Dynamic) -> Option<u64> {
    let d = w.dfns();
    if let Some(r) = k.clone().try_cast::<DfnRef>() {
        return d.get(r.id).map(|s| s.id);
    }
    if let Some(s) = k.clone().try_cast::<rhai::ImmutableString>() {
        return d.find(&s).map(|s| s.id);
    }
    let id = api::to_f64(k)?;
    d.get(id as u64).map(|s| s.id)
}

pub(super) fn register(r: &mut Reg, sh: &Arc<Shared>) {
    r.e.register_type_with_name::<DfnRef>("Dfn");
    r.e.register_type_with_name::<FractureRef>("Fracture");
    sets(r, sh);
    fractures(r, sh);
    fragments(r, sh);
}

fn sets(r: &mut Reg, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        get!(r, "dfn.find", move |k: Dynamic| -> Dynamic {
            match set_id(&lock_world(&sh), &k) {
                Some(id) => Dynamic::from(DfnRef { id }),
                None => Dynamic::UNIT,
            }
        });
    }
    for name in ["dfn.create", "dfn.add"] {
        let sh = sh.clone();
        get!(r, name, move |label: &str| -> R<DfnRef> {
            let id = lock_world(&sh)
                .dfns_mut()
                .create(label)
                .map_err(|e| format!("dfn.create: {e}"))?;
            Ok(DfnRef { id })
        });
    }
    get!(r, "dfn.id", |d: DfnRef| d.id as INT);
    {
        let sh = sh.clone();
        get!(r, "dfn.name", move |d: DfnRef| -> R<String> {
            let w = lock_world(&sh);
            let s = w
                .dfns()
                .get(d.id)
                .ok_or_else(|| format!("dfn.name: fracture set {} does not exist", d.id))?;
            Ok(s.name.clone())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "dfn.list", move || -> Array {
            lock_world(&sh)
                .dfns()
                .sets
                .iter()
                .map(|s| Dynamic::from(DfnRef { id: s.id }))
                .collect()
        });
    }
    {
        let sh = sh.clone();
        get!(r, "dfn.num", move || lock_world(&sh).dfns().sets.len()
            as INT);
    }
    {
        let sh = sh.clone();
        get!(r, "dfn.fracturelist", move |d: DfnRef| -> Array {
            lock_world(&sh)
                .dfns()
                .fractures_of(d.id)
                .into_iter()
                .map(|id| Dynamic::from(FractureRef { id }))
                .collect()
        });
    }
    let sh = sh.clone();
    get!(
        r,
        "dfn.fracturenum",
        move |d: DfnRef| lock_world(&sh).dfns().fractures_of(d.id).len() as INT
    );
}

fn fractures(r: &mut Reg, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        get!(r, "fracture.create", move |d: Dynamic,
                                         arg: Array|
              -> R<FractureRef> {
            let (a, b) = vertices(&arg)?;
            let mut w = lock_world(&sh);
            let set = set_id(&w, &d).ok_or_else(|| {
                format!(
                    "fracture.create: no fracture set {} (create it with dfn.create)",
                    super::fish_string(&d)
                )
            })?;
            let id = w
                .dfns_mut()
                .add_fracture(set, a, b)
                .map_err(|e| format!("fracture.create: {e}"))?;
            Ok(FractureRef { id })
        });
    }
    get!(r, "fracture.id", |f: FractureRef| f.id as INT);
    type Geo = fn(&crate::model::records::dfn::Fracture) -> Dynamic;
    let geo: [(&str, Geo); 5] = [
        ("fracture.pos", |f| Dynamic::from(f.pos())),
        ("fracture.len", |f| Dynamic::from(f.len())),
        ("fracture.dip", |f| Dynamic::from(f.dip())),
        ("fracture.vertex1", |f| Dynamic::from(f.a)),
        ("fracture.vertex2", |f| Dynamic::from(f.b)),
    ];
    for (name, g) in geo {
        let sh = sh.clone();
        get!(r, name, move |f: FractureRef| -> R<Dynamic> {
            let w = lock_world(&sh);
            Ok(g(w
                .dfns()
                .fracture(f.id)
                .map_err(|e| format!("{name}: {e}"))?))
        });
    }
    {
        let sh = sh.clone();
        get!(r, "fracture.dfn", move |f: FractureRef| -> R<DfnRef> {
            let w = lock_world(&sh);
            let fr = w
                .dfns()
                .fracture(f.id)
                .map_err(|e| format!("fracture.dfn: {e}"))?;
            Ok(DfnRef { id: fr.dfn })
        });
    }
    {
        // Moves the fracture, its length and dip kept.
        let sh = sh.clone();
        set!(r, "fracture.pos", move |f: FractureRef,
                                      p: Dynamic|
              -> R<()> {
            let p = vecv(&p, "fracture.pos")?;
            let mut w = lock_world(&sh);
            let fr = w
                .dfns_mut()
                .fracture_mut(f.id)
                .map_err(|e| format!("fracture.pos: {e}"))?;
            let d = p - fr.pos();
            fr.a += d;
            fr.b += d;
            Ok(())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "fracture.prop", move |f: FractureRef,
                                       name: &str|
              -> R<Dynamic> {
            let w = lock_world(&sh);
            let fr = w
                .dfns()
                .fracture(f.id)
                .map_err(|e| format!("fracture.prop: {e}"))?;
            fr.props
                .get(&name.to_ascii_lowercase())
                .map(api::json_to_dynamic)
                .ok_or_else(|| {
                    format!("fracture.prop: fracture {} has no property '{name}'", f.id).into()
                })
        });
    }
    {
        let sh = sh.clone();
        set!(r, "fracture.prop", move |f: FractureRef,
                                       name: &str,
                                       v: Dynamic|
              -> R<()> {
            let v = stored(&v, "fracture.prop")?;
            let mut w = lock_world(&sh);
            let fr = w
                .dfns_mut()
                .fracture_mut(f.id)
                .map_err(|e| format!("fracture.prop: {e}"))?;
            fr.props.insert(name.to_ascii_lowercase(), v);
            Ok(())
        });
    }
    {
        // An extra never set is 0, as PFC's are.
        let sh = sh.clone();
        get!(r, "fracture.extra", move |f: FractureRef,
                                        i: Dynamic|
              -> R<Dynamic> {
            let k = idx(&i, usize::MAX / 2, "fracture.extra")? as i64 + 1;
            let w = lock_world(&sh);
            let fr = w
                .dfns()
                .fracture(f.id)
                .map_err(|e| format!("fracture.extra: {e}"))?;
            Ok(fr
                .extra
                .get(&k)
                .map(api::json_to_dynamic)
                .unwrap_or(Dynamic::from(0 as INT)))
        });
    }
    {
        let sh = sh.clone();
        set!(r, "fracture.extra", move |f: FractureRef,
                                        i: Dynamic,
                                        v: Dynamic|
              -> R<()> {
            let k = idx(&i, usize::MAX / 2, "fracture.extra")? as i64 + 1;
            let v = stored(&v, "fracture.extra")?;
            let mut w = lock_world(&sh);
            let fr = w
                .dfns_mut()
                .fracture_mut(f.id)
                .map_err(|e| format!("fracture.extra: {e}"))?;
            fr.extra.insert(k, v);
            Ok(())
        });
    }
    {
        let sh = sh.clone();
        get!(r, "fracture.list", move || -> Array {
            lock_world(&sh)
                .dfns()
                .fractures
                .iter()
                .map(|f| Dynamic::from(FractureRef { id: f.id }))
                .collect()
        });
    }
    {
        let sh = sh.clone();
        get!(
            r,
            "fracture.num",
            move || lock_world(&sh).dfns().fractures.len() as INT
        );
    }
    let sh = sh.clone();
    get!(r, "fracture.find", move |id: Dynamic| -> R<Dynamic> {
        let id = num(&id, "fracture.find")? as u64;
        let w = lock_world(&sh);
        Ok(match w.dfns().fracture(id) {
            Ok(_) => Dynamic::from(FractureRef { id }),
            Err(_) => Dynamic::UNIT,
        })
    });
}

fn fragments(r: &mut Reg, sh: &Arc<Shared>) {
    {
        let sh = sh.clone();
        get!(
            r,
            "fragment.num",
            move || lock_world(&sh).dfns().fragment_count as INT
        );
    }
    let sh = sh.clone();
    get!(r, "ball.fragment", move |b: BallRef| -> INT {
        lock_world(&sh)
            .dfns()
            .fragment_of
            .get(&b.id)
            .copied()
            .unwrap_or(0) as INT
    });
}
