//! The study's table as markdown (docs/ACCURACY.md) and CSV.
use super::{profile_deviation, Report, Row};

fn stats_cells(row: &Row, reference: &Row) -> Vec<String> {
    row.stats
        .iter()
        .zip(&reference.stats)
        .flat_map(|(s, r)| match &s.failure {
            Some(_) => vec!["fails".to_string(); 3],
            None => {
                let (dev, ci) = profile_deviation(s, r);
                vec![s.kinetic_energy.to_string(), s.com_height.to_string(), format!("{dev:.3} (±{ci:.3})")]
            }
        })
        .collect()
}

impl Report {
    /// The table as markdown: one line per setting, the reference first.
    pub fn to_markdown(&self) -> String {
        let mut head = vec!["knob", "setting", "U0 err median", "U0 err worst", "U0 err, gas", "traj. err (t ≤ T)"]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
        for s in &self.config.scenes {
            head.push(format!("{s} KE"));
            head.push(format!("{s} h_cm"));
            head.push(format!("{s} φ(z) dev"));
        }
        head.extend(["ms/step".into(), "steps/s".into(), "ms per t_p".into(), "Pareto".into()]);
        let mut out = format!("| {} |\n|{}\n", head.join(" | "), "---|".repeat(head.len()));
        for r in self.all_rows() {
            let traj = match (&r.trajectory, &r.trajectory_failure) {
                (Some(e), _) => format!("{e:.3}"),
                (None, Some(_)) => "refused".into(),
                _ => "–".into(),
            };
            let mut cells = vec![
                r.setting.knob.clone(),
                r.setting.label.clone(),
                format!("{:.1e}", r.terminal_velocity.median),
                format!("{:.1e}", r.terminal_velocity.worst),
                format!("{:.1e} / {:.1e}", r.terminal_velocity_gas.median, r.terminal_velocity_gas.worst),
                traj,
            ];
            cells.extend(stats_cells(r, &self.reference));
            cells.push(format!("{:.2}", r.ms_per_step));
            cells.push(format!("{:.0}", 1e3 / r.ms_per_step));
            cells.push(format!("{:.1}", r.ms_per_time));
            cells.push(if r.pareto { "●".into() } else { String::new() });
            out += &format!("| {} |\n", cells.join(" | "));
        }
        let failures: Vec<String> = self
            .all_rows()
            .flat_map(|r| {
                let traj = r.trajectory_failure.iter().map(move |f| format!("- {} (trajectory): {f}", r.setting.label));
                let stats = r.stats.iter().filter_map(move |s| {
                    s.failure.as_ref().map(|f| format!("- {} ({}): {f}", r.setting.label, s.scene))
                });
                traj.chain(stats)
            })
            .collect();
        if !failures.is_empty() {
            out += &format!("\nRuns that stopped:\n{}\n", failures.join("\n"));
        }
        out
    }

    /// The table as CSV (one line per setting, the reference first).
    pub fn to_csv(&self) -> String {
        let mut head = vec![
            "knob",
            "setting",
            "u0_err_median",
            "u0_err_worst",
            "u0_gas_err_median",
            "u0_gas_err_worst",
            "trajectory_err",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        for s in &self.config.scenes {
            for q in ["ke_mean", "ke_ci95", "com_mean", "com_ci95", "phi_dev", "phi_dev_ci95"] {
                head.push(format!("{s}_{q}"));
            }
        }
        head.extend(["ms_per_step".into(), "steps_per_second".into(), "ms_per_time".into(), "pareto".into()]);
        let mut out = head.join(",") + "\n";
        for r in self.all_rows() {
            let mut cells = vec![
                r.setting.knob.clone(),
                r.setting.label.clone(),
                r.terminal_velocity.median.to_string(),
                r.terminal_velocity.worst.to_string(),
                r.terminal_velocity_gas.median.to_string(),
                r.terminal_velocity_gas.worst.to_string(),
                r.trajectory.map_or("".into(), |e| e.to_string()),
            ];
            for (s, reference) in r.stats.iter().zip(&self.reference.stats) {
                let ok = s.failure.is_none();
                let (dev, ci) = profile_deviation(s, reference);
                for v in [s.kinetic_energy.mean, s.kinetic_energy.ci95, s.com_height.mean, s.com_height.ci95, dev, ci] {
                    cells.push(if ok { v.to_string() } else { String::new() });
                }
            }
            cells.extend([
                r.ms_per_step.to_string(),
                (1e3 / r.ms_per_step).to_string(),
                r.ms_per_time.to_string(),
                r.pareto.to_string(),
            ]);
            out += &(cells.join(",") + "\n");
        }
        out
    }
}
