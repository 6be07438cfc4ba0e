//! `model save` / `model restore`: JSON (serde_json with `float_roundtrip`,
//! keys in struct order) holding everything needed to continue
//! bit-identically: bodies in storage order, contacts with their slot rows,
//! CMAT, properties, the random generator, histories, measurement circles,
//! callback registrations, detection state and the rhai globals that hold
//! plain values (DESIGN §7).
//!
//! A new field of [`World`] is saved automatically (serde); give it
//! `#[serde(default)]` so older files still restore, or bump [`VERSION`]
//! when the meaning of existing fields changes. Buffers rebuilt by the cycle
//! are `#[serde(skip)]`.

use crate::model::World;
use serde::{Deserialize, Serialize};

/// File format tag.
pub const FORMAT: &str = "rpfc-save";
/// Format version.
pub const VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
struct SaveFile {
    format: String,
    version: u32,
    program: String,
    world: World,
    globals: serde_json::Value,
}

/// Path of a save: '.p2sav' is added when the name has no extension.
pub fn save_path(name: &str) -> String {
    if std::path::Path::new(name).extension().is_none() {
        format!("{name}.p2sav")
    } else {
        name.to_string()
    }
}

/// Path to restore: the name as given if it exists, else with '.p2sav'.
pub fn restore_path(name: &str) -> String {
    if std::path::Path::new(name).exists() {
        name.to_string()
    } else {
        save_path(name)
    }
}

/// Writes a save file.
pub fn save(w: &World, globals: serde_json::Value, path: &str) -> Result<(), String> {
    #[derive(Serialize)]
    struct Out<'a> {
        format: &'a str,
        version: u32,
        program: String,
        world: &'a World,
        globals: serde_json::Value,
    }
    let out = Out {
        format: FORMAT,
        version: VERSION,
        program: format!("rpfc {}", env!("CARGO_PKG_VERSION")),
        world: w,
        globals,
    };
    let text = serde_json::to_string(&out).map_err(|e| format!("cannot encode the model: {e}"))?;
    std::fs::write(path, text).map_err(|e| format!("cannot write the file: {e}"))
}

/// Reads a save file into a world using the models of `reg` (built-ins and
/// the plugins loaded now, `plugins`); the returned world is ready to cycle.
/// A model the save uses but `reg` lacks is an error naming its plugin and
/// file: restore never loads a library itself.
pub fn restore(
    path: &str,
    reg: &crate::contact_models::Registry,
    plugins: &[crate::contact_models::plugin::PluginInfo],
) -> Result<(World, serde_json::Value), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let f: SaveFile =
        serde_json::from_str(&text).map_err(|e| format!("not a valid rpfc save file ({e})"))?;
    if f.format != FORMAT {
        return Err(format!("not an rpfc save file (format '{}')", f.format));
    }
    if f.version != VERSION {
        return Err(format!(
            "save format version {} is not supported (expected {VERSION})",
            f.version
        ));
    }
    let mut w = f.world;
    w.balls.rebuild_index();
    attach(&mut w, reg, plugins)?;
    // Consistency checks so a damaged file cannot cause out-of-bounds access later.
    let nb = w.balls.len();
    let cols = [
        w.balls.pos.len(),
        w.balls.vel.len(),
        w.balls.spin.len(),
        w.balls.radius.len(),
        w.balls.density.len(),
        w.balls.damp.len(),
        w.balls.force_contact.len(),
        w.balls.moment_contact.len(),
        w.balls.force_app.len(),
        w.balls.moment_app.len(),
        w.balls.disp.len(),
        w.balls.rotation.len(),
        w.balls.fixed.len(),
        w.balls.mass_scale.len(),
        w.balls.moi_scale.len(),
        w.balls.force_unbal.len(),
        w.balls.groups.len(),
    ];
    if cols.iter().any(|&c| c != nb) || w.balls.props.values().any(|c| c.len() != nb) {
        return Err("corrupt save file: ball columns differ in length".into());
    }
    let stride = w.contacts.stride.max(1);
    if w.contacts.data.len() != w.contacts.list.len() * w.contacts.stride {
        return Err("corrupt save file: contact rows do not match the contacts".into());
    }
    for h in &w.histories.list {
        if h.steps.len() != h.values.len() || h.times.len() != h.values.len() {
            return Err(format!(
                "corrupt save file: history '{}' has columns of different lengths",
                h.name
            ));
        }
    }
    for s in w
        .cmat
        .defaults
        .iter()
        .flatten()
        .chain(w.cmat.entries.iter().map(|(s, _)| s))
    {
        if s.row.len() < w.registry.get(s.model).get().slots() {
            return Err("corrupt save file: a CMAT row is shorter than its model's row".into());
        }
    }
    if !w.contacts.list.is_empty() && w.contacts.stride == 0 {
        return Err("corrupt save file: contacts without slot rows".into());
    }
    if w.contacts.list.windows(2).any(|p| p[0].key() >= p[1].key()) {
        return Err("corrupt save file: contacts are not in key order".into());
    }
    let mut ids = w.balls.id.clone();
    ids.sort_unstable();
    if ids.windows(2).any(|p| p[0] == p[1]) {
        return Err("corrupt save file: duplicate ball ids".into());
    }
    for c in &w.contacts.list {
        let e2_ok = match c.kind {
            crate::model::contact::ContactKind::BallBall => (c.e2 as usize) < nb,
            crate::model::contact::ContactKind::BallFacet => (c.e2 as usize) < w.walls.len(),
        };
        if (c.e1 as usize) >= nb
            || !e2_ok
            || (c.model as usize) >= w.registry.len()
            || w.registry.get(c.model as usize).get().slots() > stride
        {
            return Err(format!(
                "corrupt save file: contact {} refers to missing bodies or models",
                c.id
            ));
        }
    }
    Ok((w, f.globals))
}

/// Maps the model ids of a restored world (the saving session's order) to
/// those of `reg`, and installs `reg`.
fn attach(
    w: &mut World,
    reg: &crate::contact_models::Registry,
    plugins: &[crate::contact_models::plugin::PluginInfo],
) -> Result<(), String> {
    let saved = std::mem::take(&mut w.model_names);
    let mut map = vec![usize::MAX; saved.len()];
    let mut used = vec![false; saved.len()];
    for c in &w.contacts.list {
        if let Some(u) = used.get_mut(c.model as usize) {
            *u = true;
        } else {
            return Err(format!(
                "corrupt save file: contact {} has model id {}",
                c.id, c.model
            ));
        }
    }
    for s in w
        .cmat
        .defaults
        .iter()
        .flatten()
        .chain(w.cmat.entries.iter().map(|(s, _)| s))
    {
        match used.get_mut(s.model) {
            Some(u) => *u = true,
            None => return Err(format!("corrupt save file: CMAT model id {}", s.model)),
        }
    }
    for (i, n) in saved.iter().enumerate() {
        if !used[i] {
            continue;
        }
        let Some(id) = reg.find(n).filter(|&id| reg.get(id).get().name() == n) else {
            let from = w
                .plugins
                .iter()
                .find(|p| p.models.iter().any(|(m, _)| m == n));
            return Err(match from {
                Some(p) => format!(
                    "the save uses contact model '{n}' of plugin '{}' (file '{}'), which is not loaded; load it first with: program load contactmodelmechanical '{}'",
                    p.name, p.path, p.path
                ),
                None => format!("the save uses contact model '{n}', which is not available"),
            });
        };
        // A plugin model must have the row it had when saved.
        let want = w
            .plugins
            .iter()
            .flat_map(|p| p.models.iter())
            .find(|(m, _)| m == n)
            .map(|(_, k)| *k);
        if let Some(k) = want {
            let have = reg.get(id).get().slots();
            if have != k {
                return Err(format!(
                    "contact model '{n}' now has {have} slots per contact, but the save was made with a version that had {k}; load the plugin the save was made with"
                ));
            }
        }
        map[i] = id;
    }
    for c in &mut w.contacts.list {
        c.model = map[c.model as usize] as u16;
    }
    for s in w.cmat.defaults.iter_mut().flatten() {
        s.model = map[s.model];
    }
    for (s, _) in &mut w.cmat.entries {
        s.model = map[s.model];
    }
    w.registry = reg.clone();
    w.model_names = reg.names().iter().map(|s| s.to_string()).collect();
    w.plugins = plugins.to_vec();
    Ok(())
}

/// Serde for `Vec<f64>` that may hold NaN (JSON has no NaN): NaN travels as
/// `null` and comes back as NaN. Use with `#[serde(with = "...::nan_vec")]`.
pub mod nan_vec {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Writes NaN as null.
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        let o: Vec<Option<f64>> = v
            .iter()
            .map(|x| if x.is_finite() { Some(*x) } else { None })
            .collect();
        o.serialize(s)
    }

    /// Reads null as NaN.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let o: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(o.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }
}

/// [`nan_vec`] for a map of named columns (ball surface properties).
pub mod nan_map {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use std::collections::BTreeMap;

    /// Writes NaN as null.
    pub fn serialize<S: Serializer>(
        m: &BTreeMap<String, Vec<f64>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let o: BTreeMap<&String, Vec<Option<f64>>> = m
            .iter()
            .map(|(k, v)| {
                (
                    k,
                    v.iter()
                        .map(|x| if x.is_finite() { Some(*x) } else { None })
                        .collect(),
                )
            })
            .collect();
        o.serialize(s)
    }

    /// Reads null as NaN.
    pub fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<BTreeMap<String, Vec<f64>>, D::Error> {
        let o: BTreeMap<String, Vec<Option<f64>>> = BTreeMap::deserialize(d)?;
        Ok(o.into_iter()
            .map(|(k, v)| (k, v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()))
            .collect())
    }
}
