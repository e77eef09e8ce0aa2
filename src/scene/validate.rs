//! A scene's validation: every field in its range, the spheres inside the cell and apart, what
//! random placement can reach.
use super::*;

impl Scene {
    /// Checks ranges and geometry; never panics.
    pub fn validate(&self) -> Result<()> {
        let cell = Cell::new(self.cell)?;
        for (side, p) in self.cell.iter().zip(&par::CELL) {
            p.check(*side)?;
        }
        par::ST.check(self.st)?;
        par::DT.check(self.dt)?;
        par::TIME.check(self.time)?;
        par::SEED.check(self.seed as f64)?;
        let mobile = match &self.mobile {
            Mobile::Random { count, z_range } => {
                par::COUNT.check(*count as f64)?;
                let [lo, hi] = z_range.unwrap_or([0.0, self.cell[2]]);
                if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo && hi <= self.cell[2]) {
                    return Err(Error::invalid("mobile.random.z_range", "must satisfy 0 <= lo < hi <= L3"));
                }
                let area_fraction = *count as f64 * std::f64::consts::PI / (self.cell[0] * (hi - lo));
                if area_fraction > crate::packing::MAX_RANDOM_AREA_FRACTION {
                    return Err(Error::invalid(
                        "mobile.random.count",
                        format!(
                            "{count} spheres cover {:.0}% of the region; random placement reaches at most {:.0}%",
                            100.0 * area_fraction,
                            100.0 * crate::packing::MAX_RANDOM_AREA_FRACTION
                        ),
                    ));
                }
                *count
            }
            Mobile::Positions { positions, velocities, omega } => {
                check_points("mobile.positions", positions, &cell)?;
                if let Some(v) = velocities {
                    if v.len() != positions.len() {
                        return Err(Error::invalid("mobile.velocities", "needs one velocity per position"));
                    }
                    if v.iter().flatten().any(|c| !c.is_finite()) {
                        return Err(Error::invalid("mobile.velocities", "must be finite"));
                    }
                }
                if let Some(w) = omega {
                    if w.len() != positions.len() || w.iter().any(|c| !c.is_finite()) {
                        return Err(Error::invalid("mobile.omega", "needs one finite angular velocity per position"));
                    }
                }
                positions.len()
            }
            Mobile::Prepared(name) => {
                let state = prepared::PreparedState::shipped(name)?;
                state.check_scene(self)?;
                check_points("mobile.prepared", &state.positions, &cell)?;
                state.mobile
            }
        };
        check_points("fixed", &self.fixed, &cell)?;
        if mobile == 0 {
            return Err(Error::invalid("mobile", "needs at least one mobile sphere"));
        }
        if mobile + self.fixed.len() > MAX_SPHERES {
            return Err(Error::invalid("mobile", format!("at most {MAX_SPHERES} spheres in all")));
        }
        self.gas.check(self.cell[0])?;
        let f = &self.fidelity;
        par::LUBRICATION_CUTOFF.check(f.lubrication_cutoff)?;
        par::XI_MIN.check(f.xi_min)?;
        par::SOLVER_TOLERANCE.check(f.solver_tolerance)?;
        par::RECYCLED_VECTORS.check(f.recycled_vectors as f64)?;
        match f.far_field {
            FarField::Table { spacing } => {
                let nodes = par::table_nodes(self.cell, par::SPACING.check(spacing)?);
                // A table the auto solver replaces by the spectral far field is never built.
                let built =
                    crate::hydro::HydroConfig::from(f).for_size(mobile + self.fixed.len()).far_field == f.far_field;
                if f.hydrodynamics != Hydrodynamics::FreeDraining && built && nodes > par::MAX_TABLE_NODES {
                    return Err(Error::invalid(
                        "fidelity.far_field.spacing",
                        format!(
                            "the pair table would need {nodes:.0} nodes (at most {}) in this cell; use a coarser spacing or the spectral far field",
                            par::MAX_TABLE_NODES
                        ),
                    ));
                }
                spacing
            }
            FarField::Direct { tolerance } => par::TOLERANCE.check(tolerance)?,
            FarField::Spectral { tolerance } => par::SPECTRAL_TOLERANCE.check(tolerance)?,
        };
        if f.rotation && mobile + self.fixed.len() > par::MAX_DENSE_SPHERES {
            return Err(Error::invalid(
                "fidelity.rotation",
                format!("rotating spheres are solved densely: at most {} spheres", par::MAX_DENSE_SPHERES),
            ));
        }
        if let Some(c) = &self.cohesion {
            par::COHESION_M.check(c.m)?;
            par::COHESION_N.check(c.n)?;
            if c.n >= c.m {
                return Err(Error::invalid("cohesion.n", "must be smaller than m"));
            }
            par::COHESION_S_F0.check(c.s_f0)?;
            par::COHESION_F_MAX.check(c.f_max)?;
            match &c.cohesive {
                Cohesive::All => {}
                Cohesive::Fraction(x) => {
                    par::COHESIVE_FRACTION.check(*x)?;
                }
                Cohesive::Indices(ix) => {
                    if let Some(i) = ix.iter().find(|&&i| i >= mobile) {
                        return Err(Error::invalid("cohesion.cohesive.indices", format!("{i} is not a mobile sphere")));
                    }
                }
            }
        }
        Ok(())
    }
}

fn check_points(field: &str, points: &[[f64; 2]], cell: &Cell) -> Result<()> {
    for (i, p) in points.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() || !cell.contains(*p) {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("[{}, {}] is not a finite point inside the cell", p[0], p[1]),
            ));
        }
    }
    Ok(())
}
