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

/// Reads a save file; the returned world is ready to cycle.
pub fn restore(path: &str) -> Result<(World, serde_json::Value), String> {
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
    let names = w.registry.names();
    for (i, n) in w.model_names.iter().enumerate() {
        if names.get(i).copied() != Some(n.as_str()) {
            return Err(format!(
                "the save uses contact model '{n}', which is not available (load its plugin first)"
            ));
        }
    }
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
