//! Clumps in scripts: rhai's `clump` object (`clump.list()`, `clump.num()`,
//! `clump.find(id)`) and clump handles (`cl.pos`, `cl.mass`, `cl.moi`,
//! `cl.orientation`, …), and the FISH intrinsics of the same values
//! (`clump.pos.x(cp)`, `clump.mass(cp)`, …), both from one table.
//!
//! Adding a value: a row of [`VALUES`] (a getter) and, for a settable one,
//! a case in `set_value`.

use super::api::R;
use super::{lock_world, Shared};
use crate::model::World;
use rhai::{Array, Dynamic, Engine, INT};
use std::sync::Arc;

/// `clump`: the clump collection.
#[derive(Clone, Copy)]
pub struct ClumpApi;

/// A clump handle.
#[derive(Clone, Copy, Debug)]
pub struct ClumpRef {
    /// Clump id.
    pub id: u64,
}

/// Storage index of clump `id`, or an error naming it.
pub(crate) fn clump_index(w: &World, id: u64) -> R<usize> {
    w.clumps()
        .index_of(id)
        .ok_or_else(|| format!("clump {id} does not exist").into())
}

type Get = fn(&World, usize) -> Dynamic;

/// Readable values: name (rhai property; FISH `clump.NAME` with `.` for
/// `_`) and getter.
pub const VALUES: &[(&str, Get)] = &[
    ("pos", |w, k| Dynamic::from(w.clumps().pos[k])),
    ("pos_x", |w, k| Dynamic::from(w.clumps().pos[k].x)),
    ("pos_y", |w, k| Dynamic::from(w.clumps().pos[k].y)),
    ("vel", |w, k| Dynamic::from(w.clumps().vel[k])),
    ("vel_x", |w, k| Dynamic::from(w.clumps().vel[k].x)),
    ("vel_y", |w, k| Dynamic::from(w.clumps().vel[k].y)),
    ("spin", |w, k| Dynamic::from(w.clumps().spin[k])),
    ("disp", |w, k| Dynamic::from(w.clumps().disp[k])),
    ("mass", |w, k| Dynamic::from(w.clumps().mass(k))),
    ("mass_inertial", |w, k| {
        Dynamic::from(w.clumps().mass(k) * w.clumps().scales(k).0)
    }),
    ("moi", |w, k| Dynamic::from(w.clumps().moi(k))),
    ("area", |w, k| Dynamic::from(w.clumps().props[k].area)),
    ("density", |w, k| Dynamic::from(w.clumps().density[k])),
    ("damp", |w, k| Dynamic::from(w.clumps().damp[k])),
    // Rotation from the template, degrees (PFC's clump orientation in 2D).
    ("orientation", |w, k| {
        Dynamic::from(w.clumps().angle[k].to_degrees())
    }),
    // Long axis from +x, degrees in [0, 180).
    ("axis", |w, k| {
        Dynamic::from(w.clumps().axis(k).to_degrees())
    }),
    ("force_contact", |w, k| {
        Dynamic::from(w.clumps().force_contact[k])
    }),
    ("moment_contact", |w, k| {
        Dynamic::from(w.clumps().moment_contact[k])
    }),
    ("template", |w, k| {
        Dynamic::from(w.clumps().template[k].clone())
    }),
    ("group", |w, k| {
        Dynamic::from(
            w.clumps().groups[k]
                .get("Default")
                .cloned()
                .unwrap_or_default(),
        )
    }),
    ("pebble_num", |w, k| {
        Dynamic::from(w.clumps().pebbles(k).len() as INT)
    }),
];

/// Sets a settable value (velocity, spin, density, damping); the pebbles
/// follow.
fn set_value(w: &mut World, id: u64, name: &str, v: &Dynamic) -> R<()> {
    let k = clump_index(w, id)?;
    let num = |what: &str| super::api::num(v, what);
    let c = w.clumps_mut();
    match name {
        "vel" => c.vel[k] = super::api::vecv(v, "clump vel")?,
        "vel_x" => c.vel[k].x = num("clump vel_x")?,
        "vel_y" => c.vel[k].y = num("clump vel_y")?,
        "spin" => c.spin[k] = num("clump spin")?,
        "density" | "damp" => {
            let x = num(name)?;
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!("clump {name}: must be ≥ 0, got {x}").into());
            }
            if name == "density" {
                c.density[k] = x;
            } else {
                c.damp[k] = x;
            }
        }
        _ => return Err(format!("clump {name} cannot be set").into()),
    }
    w.sync_clump(k);
    Ok(())
}

/// Settable values.
const SETTABLE: &[&str] = &["vel", "vel_x", "vel_y", "spin", "density", "damp"];

fn list(w: &World) -> Array {
    w.clumps()
        .id
        .iter()
        .map(|&id| Dynamic::from(ClumpRef { id }))
        .collect()
}

fn find(w: &World, id: &Dynamic) -> Dynamic {
    let id = super::api::to_f64(id).unwrap_or(-1.0);
    if id >= 1.0 && w.clumps().index_of(id as u64).is_some() {
        Dynamic::from(ClumpRef { id: id as u64 })
    } else {
        Dynamic::UNIT
    }
}

/// Registers rhai's `clump` object and the clump handle.
pub fn register(e: &mut Engine, sh: &Arc<Shared>) {
    e.register_type_with_name::<ClumpApi>("ClumpApi");
    e.register_type_with_name::<ClumpRef>("Clump");
    {
        let sh = sh.clone();
        e.register_fn("list", move |_: &mut ClumpApi| list(&lock_world(&sh)));
    }
    {
        let sh = sh.clone();
        e.register_fn("num", move |_: &mut ClumpApi| {
            lock_world(&sh).clumps().len() as INT
        });
    }
    {
        // The templates' names, in creation order.
        let sh = sh.clone();
        e.register_fn("templates", move |_: &mut ClumpApi| -> rhai::Array {
            lock_world(&sh)
                .clumps()
                .templates
                .iter()
                .map(|t| Dynamic::from(t.name.clone()))
                .collect()
        });
    }
    {
        let sh = sh.clone();
        e.register_fn("find", move |_: &mut ClumpApi, id: Dynamic| {
            find(&lock_world(&sh), &id)
        });
    }
    e.register_get("id", |c: &mut ClumpRef| c.id as INT);
    {
        // Fabric of the grains' long axes: #{mean (deg), strength, count}.
        let sh = sh.clone();
        e.register_fn("axis_mean", move |_: &mut ClumpApi| -> rhai::Map {
            let w = lock_world(&sh);
            let ks: Vec<usize> = (0..w.clumps().len()).collect();
            let (m, r) = w.clumps().mean_axis(&ks).unwrap_or((f64::NAN, 0.0));
            let mut out = rhai::Map::new();
            out.insert("mean".into(), Dynamic::from(m.to_degrees()));
            out.insert("strength".into(), Dynamic::from(r));
            out.insert("count".into(), Dynamic::from(ks.len() as INT));
            out
        });
    }
    {
        // The orientation fabric tensor of the long axes: #{xx, xy, yy,
        // anisotropy (2R), direction (deg)}.
        let sh = sh.clone();
        e.register_fn("fabric", move |_: &mut ClumpApi| -> rhai::Map {
            let (mean, r, f) = lock_world(&sh).clump_axis_stats();
            let mut out = rhai::Map::new();
            for (k, v) in [
                ("xx", f[0]),
                ("xy", f[1]),
                ("yy", f[2]),
                ("anisotropy", 2.0 * r),
                ("direction", mean),
            ] {
                out.insert(k.into(), Dynamic::from(v));
            }
            out
        });
    }
    {
        let sh = sh.clone();
        e.register_fn(
            "axis_histogram",
            move |_: &mut ClumpApi, bins: INT| -> R<Array> {
                if !(1..=3600).contains(&bins) {
                    return Err(
                        format!("clump.axis_histogram: bins must be 1..3600, got {bins}").into(),
                    );
                }
                let w = lock_world(&sh);
                let ks: Vec<usize> = (0..w.clumps().len()).collect();
                Ok(w.clumps()
                    .axis_histogram(&ks, bins as usize)
                    .into_iter()
                    .map(|c| Dynamic::from(c as INT))
                    .collect())
            },
        );
    }
    for &(name, get) in VALUES {
        let sh2 = sh.clone();
        e.register_get(name, move |c: &mut ClumpRef| -> R<Dynamic> {
            let w = lock_world(&sh2);
            Ok(get(&w, clump_index(&w, c.id)?))
        });
        if SETTABLE.contains(&name) {
            let sh2 = sh.clone();
            e.register_set(name, move |c: &mut ClumpRef, v: Dynamic| -> R<()> {
                set_value(&mut lock_world(&sh2), c.id, name, &v)
            });
        }
    }
    {
        // The pebbles as ball handles (their positions and radii).
        let sh = sh.clone();
        e.register_get("pebbles", move |c: &mut ClumpRef| -> R<Array> {
            let w = lock_world(&sh);
            let k = clump_index(&w, c.id)?;
            let cl = w.clumps();
            Ok(cl
                .pebbles(k)
                .map(|p| {
                    Dynamic::from(super::api::BallRef {
                        id: w.balls().id[cl.pebble[p] as usize],
                    })
                })
                .collect())
        });
    }
    e.register_fn("to_string", |c: &mut ClumpRef| format!("clump {}", c.id));
    e.register_fn("==", |a: ClumpRef, b: ClumpRef| a.id == b.id);
}

/// Registers the FISH intrinsics `clump.list`, `clump.num`, `clump.find`,
/// `clump.id` and `clump.NAME(cp)` (=) for [`VALUES`].
pub(crate) fn register_fish(
    e: &mut Engine,
    sh: &Arc<Shared>,
    names: &mut std::collections::BTreeSet<String>,
) {
    use crate::fish::translate::intrinsic_fn;
    fn get(names: &mut std::collections::BTreeSet<String>, n: &str) -> String {
        names.insert(n.to_string());
        intrinsic_fn(n, false)
    }
    {
        let sh = sh.clone();
        e.register_fn(get(names, "clump.list"), move || list(&lock_world(&sh)));
    }
    {
        let sh = sh.clone();
        e.register_fn(get(names, "clump.num"), move || {
            lock_world(&sh).clumps().len() as INT
        });
    }
    {
        let sh = sh.clone();
        e.register_fn(get(names, "clump.find"), move |id: Dynamic| {
            find(&lock_world(&sh), &id)
        });
    }
    e.register_fn(get(names, "clump.id"), |c: ClumpRef| c.id as INT);
    for &(name, g) in VALUES {
        let fish = format!("clump.{}", name.replace('_', "."));
        let sh2 = sh.clone();
        e.register_fn(get(names, &fish), move |c: ClumpRef| -> R<Dynamic> {
            let w = lock_world(&sh2);
            Ok(g(&w, clump_index(&w, c.id)?))
        });
        if SETTABLE.contains(&name) {
            names.insert(format!("{fish}="));
            let sh2 = sh.clone();
            e.register_fn(
                intrinsic_fn(&fish, true),
                move |c: ClumpRef, v: Dynamic| -> R<()> {
                    set_value(&mut lock_world(&sh2), c.id, name, &v)
                },
            );
        }
    }
}
