//! `--set key=value`: one field of a scene changed by its dotted path.
use super::*;

impl Scene {
    /// The scene with one field changed and validated: `key` is a dotted path (`st`, `gas.u`,
    /// `fidelity.stepper`, `cohesion.f_max`, `cell[2]`, …) and `value` JSON or a bare string.
    pub fn with_set(&self, key: &str, value: &str) -> Result<Scene> {
        let scene = self.apply_set(key, value)?;
        scene.validate()?;
        Ok(scene)
    }

    /// The scene with every `(key, value)` applied in order, then validated once: the result
    /// does not depend on the order (`mobile.random.count` before or after the `z_range` that
    /// makes room for it).
    pub fn with_sets<K: AsRef<str>, V: AsRef<str>>(&self, sets: &[(K, V)]) -> Result<Scene> {
        let mut scene = self.clone();
        for (key, value) in sets {
            scene = scene.apply_set(key.as_ref(), value.as_ref())?;
        }
        scene.validate()?;
        Ok(scene)
    }

    /// [`Scene::with_set`] without the validation (the schema is still enforced): for several
    /// changes validated together.
    pub fn apply_set(&self, key: &str, value: &str) -> Result<Scene> {
        let mut doc = serde_json::to_value(self).map_err(|e| Error::invalid("scene", e.to_string()))?;
        let parsed: serde_json::Value =
            serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_string()));
        // `gas.u` on a scene without gas turns on a uniform gas (a sweep over u* from a
        // sedimentation scene); the serde tag would otherwise drop the value silently.
        if key == "gas.u" && doc.pointer("/gas/kind").and_then(|k| k.as_str()) == Some("none") {
            doc["gas"] = serde_json::json!({"kind": "uniform"});
        }
        let mut node = &mut doc;
        let parts: Vec<&str> = key.split('.').collect();
        if parts.iter().any(|p| p.is_empty()) {
            let field = if key.is_empty() { "scene" } else { key };
            return Err(Error::invalid(field, format!("{key:?} is not a dotted path of field names")));
        }
        for (depth, part) in parts.iter().enumerate() {
            let last = depth + 1 == parts.len();
            // `cell[2]`: element 2 of the array `cell`.
            let (name, index) = match part.strip_suffix(']').and_then(|p| p.split_once('[')) {
                Some((name, i)) => (name, Some(i.parse::<usize>().map_err(|_| Error::invalid(key, "bad index"))?)),
                None => (*part, None),
            };
            let obj = node
                .as_object_mut()
                .ok_or_else(|| Error::invalid(key, format!("{} is not an object", parts[..depth].join("."))))?;
            let new_field = last && index.is_none();
            if !new_field && !obj.contains_key(name) {
                return Err(Error::invalid(key, format!("no field {name:?}")));
            }
            if let Some(i) = index {
                let slot = obj
                    .get_mut(name)
                    .and_then(|v| v.as_array_mut())
                    .and_then(|a| a.get_mut(i))
                    .ok_or_else(|| Error::invalid(key, format!("{name} has no element {i}")))?;
                if last {
                    *slot = parsed;
                    break;
                }
                node = slot;
                continue;
            }
            if last {
                obj.insert(name.to_string(), parsed);
                break;
            }
            node = obj.get_mut(name).expect("checked above");
        }
        serde_json::from_value(doc).map_err(|e| Error::invalid(key, e.to_string()))
    }
}
