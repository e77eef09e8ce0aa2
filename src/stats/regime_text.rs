//! A window's label and the evidence that decided it, in words (the page's regime badge, the
//! CLI's `classify`): "bubbling: 1.4 voids per sample, up to 9 radii, rising at 0.12 u_t".
//! Lengths in radii, velocities in u_t (docs/REGIMES.md names each number).
use super::regime::{Regime, WindowLabel};

impl WindowLabel {
    /// The label, a colon, and the numbers that decided it.
    pub fn sentence(&self) -> String {
        let e = &self.evidence;
        let expansion = e.expansion.map(|x| format!(", bed height {x:.2}× packed")).unwrap_or_default();
        let words = match self.label {
            Regime::Packed => format!("at rest (E {:.1e}){expansion}", e.kinetic_energy),
            Regime::Settling => format!("falling at {:.3} u_t{expansion}", -e.mean_uz),
            Regime::Homogeneous => format!("expanded without voids{expansion}"),
            Regime::Bubbling => {
                let rise = e.void_rise_velocity.map(|v| format!(", rising at {v:.2} u_t")).unwrap_or_default();
                format!("{:.1} voids per sample, up to {:.0} radii{rise}", e.voids, e.void_diameter_max)
            }
            Regime::Slugging => {
                let period = e.period.map(|p| format!(", h(t) period {p:.0}")).unwrap_or_default();
                let across = e.spanning.max(e.wide_void);
                format!("voids across the width in {:.0} % of samples{period}", 100.0 * across)
            }
            Regime::Channeling => {
                let bed = e.bed_fraction.map(|f| format!(" of a bed at area fraction {f:.2}")).unwrap_or_default();
                format!("a column {:.0} % below the mean{bed}", 100.0 * e.channel)
            }
            Regime::Spouting => match (e.jet_uz, e.annulus_uz, e.jet_porosity, e.annulus_porosity) {
                (Some(j), Some(a), _, _) => format!("up the jet at {j:.2} u_t, the annulus at {a:.2}"),
                (_, _, Some(j), Some(a)) => format!("an open jet, void fraction {j:.2} against {a:.2}"),
                _ => "a jet through the bed".to_string(),
            },
            Regime::Transport => format!("no bed surface, spheres carried at {:.2} u_t", e.mean_uz),
            Regime::Agglomerated => format!(
                "clusters of {:.0} spheres, the largest {:.0} % of the bed",
                e.cluster_size.unwrap_or(f64::NAN),
                100.0 * e.largest_cluster.unwrap_or(f64::NAN)
            ),
        };
        format!("{}: {words}", self.label.name())
    }
}
