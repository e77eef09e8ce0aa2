//! Share links: the whole run (scene with every parameter and the fidelity, seed, paused state,
//! steps per frame, share version) as JSON, deflated and base64url-encoded in the URL fragment
//! `#z=…`. A link taken from a running page also holds the mobile spheres' positions and
//! velocities and the clock (`Mobile::Positions`, `Scene::time`), so opening it resumes the run
//! where it was shared. Links of format 2 (`#s=…`, plain JSON) still open.
use crate::page::compare::CompareSpec;
use crate::page::lesson::ViewMode;
use serde::{Deserialize, Serialize};
use stokesbed::Scene;

/// Bumped whenever a share link changes shape (the scene JSON inside it, or these fields).
pub const SHARE_VERSION: u32 = 4;
/// The oldest format that still opens (2: the same fields, not compressed).
pub const OLDEST_SHARE_VERSION: u32 = 2;
/// The longest fragment read (characters) and the most its JSON may inflate to (bytes): a link
/// is refused before it can take more memory than this. The largest run a link can hold
/// (`MAX_SPHERES` spheres with positions and velocities) is about 0.9 MB of JSON and 170 000
/// characters of `#z=` link; parsed, a JSON document takes up to some 12 times its length at
/// the peak, so `MAX_JSON` bounds a link's heap to about 50 MB.
pub const MAX_FRAGMENT: usize = 4 << 20;
pub const MAX_JSON: usize = 4 << 20;

/// What a share link holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShareState {
    pub version: u32,
    pub scene: Scene,
    pub paused: bool,
    pub steps_per_frame: u32,
    /// Basics or Full (format 4; older links open in Full).
    #[serde(default)]
    pub view: ViewMode,
    /// A second run beside this one (format 4).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<CompareSpec>,
}

/// Deflate level of links: 6 of 10 gives nearly all of level 9's size at half its time, which
/// matters on the page's main thread when it refreshes a 2000-sphere link every few seconds.
const DEFLATE_LEVEL: u8 = 6;
const PREFIX: &str = "#z=";
const PLAIN_PREFIX: &str = "#s=";

impl ShareState {
    pub fn new(scene: Scene, paused: bool, steps_per_frame: u32) -> ShareState {
        ShareState { version: SHARE_VERSION, scene, paused, steps_per_frame, view: ViewMode::Full, compare: None }
    }

    /// The URL fragment, including the leading `#`.
    pub fn to_fragment(&self) -> String {
        let json = serde_json::to_string(self).unwrap_or_default();
        let packed = miniz_oxide::deflate::compress_to_vec(json.as_bytes(), DEFLATE_LEVEL);
        format!("{PREFIX}{}", base64url_encode(&packed))
    }

    /// Reads a fragment (`#z=…`, or `#s=…` of format 2); `Ok(None)` when the URL carries no
    /// share state. Every error is a sentence for the page, which then opens the defaults.
    pub fn from_fragment(fragment: &str) -> Result<Option<ShareState>, String> {
        if fragment.is_empty() || fragment == "#" {
            return Ok(None);
        }
        if fragment.len() > MAX_FRAGMENT {
            return Err(format!(
                "this share link is too long ({} characters, at most {MAX_FRAGMENT}); opened the defaults",
                fragment.len()
            ));
        }
        let damaged = |why: &str| format!("this share link is damaged ({why}); opened the defaults");
        let bytes = if let Some(data) = fragment.strip_prefix(PREFIX) {
            let packed = base64url_decode(data).ok_or_else(|| damaged("not base64"))?;
            miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_JSON)
                .map_err(|_| damaged("not deflate data, or larger than a run can be"))?
        } else if let Some(data) = fragment.strip_prefix(PLAIN_PREFIX) {
            base64url_decode(data).ok_or_else(|| damaged("not base64"))?
        } else {
            return Err("this share link is not one of ours (expected #z=…); opened the defaults".into());
        };
        let text = String::from_utf8(bytes).map_err(|_| damaged("not text"))?;
        // The version first, read without building the document: as a `serde_json::Value` every
        // number of a small deflated link would take 32 bytes (half a gigabyte for `MAX_JSON`).
        let version = match serde_json::from_str::<Versioned>(&text) {
            Ok(v) => v.version.and_then(|v| v.as_u64()),
            Err(e) if e.classify() == serde_json::error::Category::Data => None,
            Err(e) => return Err(damaged(&e.to_string())),
        };
        match version {
            Some(v) if (OLDEST_SHARE_VERSION as u64..=SHARE_VERSION as u64).contains(&v) => {}
            Some(v) => {
                return Err(format!(
                    "this share link has format {v}, this page reads {OLDEST_SHARE_VERSION} to {SHARE_VERSION}; \
                     opened the defaults"
                ))
            }
            None => return Err("this share link has no version; opened the defaults".into()),
        }
        let mut state: ShareState = serde_json::from_str(&text)
            .map_err(|e| format!("this share link does not hold a valid run ({e}); opened the defaults"))?;
        state.scene.validate().map_err(|e| format!("the shared scene is invalid ({e}); opened the defaults"))?;
        if state.steps_per_frame == 0 || state.steps_per_frame > crate::shared::protocol::MAX_STEPS_PER_FRAME {
            return Err("the shared speed is out of range; opened the defaults".into());
        }
        state.version = SHARE_VERSION;
        Ok(Some(state))
    }
}

/// A link's `version` alone; every other field is skipped unread.
#[derive(Deserialize)]
struct Versioned {
    #[serde(default)]
    version: Option<serde_json::Value>,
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

mod snapshot;
pub(super) use snapshot::SnapshotFor;
