//! The projector profile's link parameter: `projector=1` among a fragment's `&`-separated
//! parameters (`#lesson=NAME&step=K&projector=1`, `#z=…&projector=1`, or `#projector=1` alone),
//! kept by every address the page writes, so that a teacher's link opens as it was projected.

/// The parameter as the address carries it.
pub const PARAM: &str = "projector=1";

/// The fragment without any `projector=…` parameter, and whether it asked for the profile
/// (`projector=1`; `projector=0` and no parameter leave it off).
pub fn split(fragment: &str) -> (String, bool) {
    let Some(body) = fragment.strip_prefix('#') else { return (fragment.to_string(), false) };
    let mut on = false;
    let kept: Vec<&str> = body
        .split('&')
        .filter(|p| match p.strip_prefix("projector=") {
            Some(v) => {
                on = v == "1";
                false
            }
            None => true,
        })
        .collect();
    let rest = kept.join("&");
    (if rest.is_empty() { String::new() } else { format!("#{rest}") }, on)
}

/// `fragment` with the parameter when the profile is on.
pub fn join(fragment: &str, on: bool) -> String {
    match (on, fragment.strip_prefix('#')) {
        (false, _) => fragment.to_string(),
        (true, Some(body)) if !body.is_empty() => format!("#{body}&{PARAM}"),
        (true, _) => format!("#{PARAM}"),
    }
}
