//! Serde helpers for the model's saved types: values that may be NaN,
//! which JSON cannot hold (a history sample of an undefined quantity, a
//! surface property not set on a ball). A leaf module, so that the model
//! and the save file format both use it without depending on each other.
//!
//! A new such type gets a module here with `serialize` and `deserialize`,
//! used as `#[serde(with = "crate::serde_util::NAME")]`.

/// Serde for `Vec<f64>` that may hold NaN (JSON has no NaN): NaN travels as
/// `null` and comes back as NaN. Use with `#[serde(with = "crate::serde_util::nan_vec")]`.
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
