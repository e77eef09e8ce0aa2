//! Physical units (thesis §2.8, docs/MODEL.md §Dimensional numbers): from a particle and a gas to the
//! terminal velocity and the dimensionless numbers. u_t uses ρ_p, as the thesis does (with ρ_f of
//! air the buoyancy correction ρ_p − ρ_f changes u_t by under 0.1 %).

/// Boltzmann constant (J/K).
pub const K_B: f64 = 1.380_649e-23;

/// A particle in a gas, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physical {
    /// Particle radius a (m).
    pub radius: f64,
    /// Particle density ρ_p (kg/m³).
    pub rho_p: f64,
    /// Gas density ρ_f (kg/m³).
    pub rho_f: f64,
    /// Gas viscosity μ (Pa s).
    pub mu: f64,
    /// Gravity g (m/s²).
    pub g: f64,
    /// Temperature T (K), for the Péclet number.
    pub temperature: f64,
}

impl Default for Physical {
    /// 10 µm FCC-like powder (ρ_p 1670) in air at room temperature (docs/MODEL.md §Dimensional numbers).
    fn default() -> Self {
        Physical { radius: 10e-6, rho_p: 1670.0, rho_f: 1.2, mu: 1.825e-5, g: 9.81, temperature: 293.0 }
    }
}

/// What follows from [`Physical`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derived {
    /// Terminal velocity u_t = 2a²ρ_p g/(9μ) (m/s).
    pub u_t: f64,
    /// Particle Reynolds number Re_p = ρ_f a u_t/μ.
    pub re_p: f64,
    /// Stokes number St = 2ρ_p a u_t/(9μ).
    pub st: f64,
    /// Péclet number Pe = 6πμa²u_t/(k_B T).
    pub pe: f64,
    /// Real time per time unit t_p = a/u_t (s).
    pub t_p: f64,
    /// Re_p ≳ 1: outside the Stokes regime the model assumes.
    pub outside_stokes: bool,
}

impl Physical {
    /// Checks every input is positive and finite; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        let fields = [
            ("particle radius", self.radius),
            ("particle density", self.rho_p),
            ("gas density", self.rho_f),
            ("gas viscosity", self.mu),
            ("g", self.g),
            ("temperature", self.temperature),
        ];
        match fields.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
            Some((name, v)) => Err(format!("{name} must be a positive number, got {v}")),
            None => Ok(()),
        }
    }

    pub fn derived(&self) -> Result<Derived, String> {
        self.validate()?;
        let Physical { radius: a, rho_p, rho_f, mu, g, temperature } = *self;
        let u_t = 2.0 * a * a * rho_p * g / (9.0 * mu);
        let re_p = rho_f * a * u_t / mu;
        Ok(Derived {
            u_t,
            re_p,
            st: 2.0 * rho_p * a * u_t / (9.0 * mu),
            pe: 6.0 * std::f64::consts::PI * mu * a * a * u_t / (K_B * temperature),
            t_p: a / u_t,
            outside_stokes: re_p >= 0.5,
        })
    }
}
