//! Share links: the whole run (scene with every parameter and the fidelity, seed, paused state,
//! steps per frame, share version) as JSON, base64url-encoded in the URL fragment `#s=…`.
//! Opening the link re-creates the scene; the same seed gives the same trajectory.
use serde::{Deserialize, Serialize};
use stokesbed::Scene;

/// Bumped whenever a share link changes shape (the scene JSON inside it, or these fields).
pub const SHARE_VERSION: u32 = 2;

/// What a share link holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShareState {
    pub version: u32,
    pub scene: Scene,
    pub paused: bool,
    pub steps_per_frame: u32,
}

const PREFIX: &str = "#s=";

impl ShareState {
    pub fn new(scene: Scene, paused: bool, steps_per_frame: u32) -> ShareState {
        ShareState { version: SHARE_VERSION, scene, paused, steps_per_frame }
    }

    /// The URL fragment, including the leading `#`.
    pub fn to_fragment(&self) -> String {
        let json = serde_json::to_string(self).unwrap_or_default();
        format!("{PREFIX}{}", base64url_encode(json.as_bytes()))
    }

    /// Reads a fragment (`#s=…`); `Ok(None)` when the URL carries no share state. Every error is
    /// a sentence for the page, which then opens the defaults.
    pub fn from_fragment(fragment: &str) -> Result<Option<ShareState>, String> {
        if fragment.is_empty() || fragment == "#" {
            return Ok(None);
        }
        let Some(data) = fragment.strip_prefix(PREFIX) else {
            return Err("this share link is not one of ours (expected #s=…); opened the defaults".into());
        };
        let bytes = base64url_decode(data).ok_or("this share link is damaged (not base64); opened the defaults")?;
        let text =
            String::from_utf8(bytes).map_err(|_| "this share link is damaged (not text); opened the defaults")?;
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| format!("this share link is damaged ({e}); opened the defaults"))?;
        match value.get("version").and_then(|v| v.as_u64()) {
            Some(v) if v == SHARE_VERSION as u64 => {}
            Some(v) => {
                return Err(format!(
                    "this share link is from an older version (format {v}, now {SHARE_VERSION}); opened the defaults"
                ))
            }
            None => return Err("this share link has no version; opened the defaults".into()),
        }
        let state: ShareState = serde_json::from_value(value)
            .map_err(|e| format!("this share link does not hold a valid run ({e}); opened the defaults"))?;
        state.scene.validate().map_err(|e| format!("the shared scene is invalid ({e}); opened the defaults"))?;
        if state.steps_per_frame == 0 || state.steps_per_frame > crate::protocol::MAX_STEPS_PER_FRAME {
            return Err("the shared speed is out of range; opened the defaults".into());
        }
        Ok(Some(state))
    }
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// Base64url without padding.
pub fn base64url_encode(data: &[u8]) -> String {
    let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
    for chunk in data.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..=chunk.len() {
            out.push(ALPHABET[(n >> (18 - 6 * i) & 63) as usize] as char);
        }
    }
    out
}

/// Inverse of [`base64url_encode`]; `None` on any character outside the alphabet.
pub fn base64url_decode(text: &str) -> Option<Vec<u8>> {
    let digits: Vec<u32> = text
        .trim_end_matches('=')
        .bytes()
        .map(|c| ALPHABET.iter().position(|&a| a == c).map(|p| p as u32))
        .collect::<Option<_>>()?;
    if digits.len() % 4 == 1 {
        return None;
    }
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n = chunk.iter().enumerate().fold(0u32, |n, (i, d)| n | d << (18 - 6 * i));
        for i in 0..chunk.len() - 1 {
            out.push((n >> (16 - 8 * i) & 255) as u8);
        }
    }
    Some(out)
}
