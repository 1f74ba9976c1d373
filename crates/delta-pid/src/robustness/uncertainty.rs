//! The uncertainty set of a Monte-Carlo study and its seeded sampler.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::dynamics::DeltaParameters;
use crate::kinematics::DeltaGeometry;
use crate::robot_sim::{GearBacklash, JointFriction, StribeckFriction};
use crate::simulation::GearedJoint;

/// A closed interval `[min, max]` a parameter is drawn from, uniformly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// Lower end.
    pub min: f64,
    /// Upper end (`≥ min`; equal ends fix the value).
    pub max: f64,
}

impl Interval {
    /// `[min, max]`.
    #[must_use]
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// The single value `value`.
    #[must_use]
    pub const fn fixed(value: f64) -> Self {
        Self::new(value, value)
    }

    /// `Err` naming `name` unless both ends are finite, `min ≤ max` and `min ≥ 0`.
    fn check(&self, name: &'static str) -> Result<(), Error> {
        for value in [self.min, self.max] {
            if !value.is_finite() || value < 0.0 {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    reason: "interval ends must be finite and >= 0",
                });
            }
        }
        if self.min > self.max {
            return Err(Error::InvalidParameter {
                name,
                value: self.min,
                reason: "interval min must be <= max",
            });
        }
        Ok(())
    }

    /// A uniform draw (one draw of `rng` whether or not the interval is a point, so that the
    /// other parameters' draws do not depend on it).
    fn draw(&self, rng: &mut ChaCha8Rng) -> f64 {
        let u: f64 = rng.random();
        self.min + (self.max - self.min) * u
    }
}

/// What varies from run to run of a Monte-Carlo study; each part is sampled independently and
/// uniformly, per run, by a seeded generator ([`Uncertainty::sample`]).
///
/// [`Uncertainty::default`] is a set of **assumptions** (the paper gives no tolerances; its
/// Table V of "real masses" is missing): ±10 % on each link mass and on the motor-side inertia,
/// a load of 0.1–0.3 kg (the two loads of Table VII), friction `Fc ∈ [0.05, 0.15] N·m`,
/// `Fv ∈ [0.02, 0.08] N·m·s/rad` around [`StribeckFriction::ASSUMED_SERVO`], backlash of total
/// play 0.1°–0.3° around [`GearedJoint::ASSUMED`], ±0.5 mm on each of R, r, L1, L2, and a fresh
/// noise seed per run for the Table VI noise (the scenario's noise amplitude and disturbance).
///
/// ```
/// use delta_pid::robustness::Uncertainty;
/// let u = Uncertainty::default();
/// let (a, b) = (u.sample(7, 3)?, u.sample(7, 3)?);
/// assert_eq!(a, b); // the same seed and index give the same run
/// assert_ne!(a, u.sample(7, 4)?); // another index, another run
/// assert!(a.plant.load_mass() >= 0.1 && a.plant.load_mass() <= 0.3);
/// let bad = Uncertainty { mass_percent: 100.0, ..u };
/// assert!(bad.validate().is_err());
/// # Ok::<(), delta_pid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    /// ± percent on each of the upper-arm, elbow, lower-arm and platform masses (each drawn on
    /// its own), in `[0, 100)`.
    pub mass_percent: f64,
    /// ± percent on the motor inertia (the plant's `Im`, or the motor-side inertia of the geared
    /// joint with backlash), in `[0, 100)`.
    pub inertia_percent: f64,
    /// The load mass (kg).
    pub load_mass: Interval,
    /// The joint friction (Coulomb and viscous levels; the static level is 1.5× the Coulomb level,
    /// the Stribeck and regularisation velocities as [`StribeckFriction::ASSUMED_SERVO`]), or
    /// none (a plant without friction).
    pub friction: Option<FrictionUncertainty>,
    /// The total play of the gears (degrees; stiffness, damping and motor inertia as
    /// [`GearedJoint::ASSUMED`]), or none (rigid joints).
    pub backlash_deg: Option<Interval>,
    /// ± mm on each of the base radius R, platform radius r, upper arm L1 and lower arm L2 of the
    /// plant (the controller and the reference keep the nominal geometry), `≥ 0`.
    pub geometry_mm: f64,
}

/// The friction part of an [`Uncertainty`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionUncertainty {
    /// Coulomb level `Fc` (N·m).
    pub coulomb: Interval,
    /// Viscous coefficient `Fv` (N·m·s/rad).
    pub viscous: Interval,
}

impl Default for Uncertainty {
    fn default() -> Self {
        Self {
            mass_percent: 10.0,
            inertia_percent: 10.0,
            load_mass: Interval::new(0.1, 0.3),
            friction: Some(FrictionUncertainty {
                coulomb: Interval::new(0.05, 0.15),
                viscous: Interval::new(0.02, 0.08),
            }),
            backlash_deg: Some(Interval::new(0.1, 0.3)),
            geometry_mm: 0.5,
        }
    }
}

/// The ratio of the static to the Coulomb friction level in a sampled friction
/// ([`StribeckFriction::ASSUMED_SERVO`]'s 0.15/0.1).
pub const STATIC_TO_COULOMB: f64 = 1.5;

/// One run's draw from an [`Uncertainty`]: the plant's parameters and geometry, its friction
/// and backlash, and the noise seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The run's index in the study (0-based).
    pub index: u64,
    /// The plant's masses and inertia (the controller keeps the nominal model).
    pub plant: DeltaParameters,
    /// The plant's geometry.
    pub geometry: DeltaGeometry,
    /// The plant's joint friction.
    pub friction: Option<JointFriction<3>>,
    /// The geared joints.
    pub backlash: Option<GearedJoint>,
    /// The measurement noise seed.
    pub noise_seed: u64,
}

impl Uncertainty {
    /// No uncertainty: every run the nominal plant with the Table I load (0.1 kg), only the noise
    /// seed changes.
    #[must_use]
    pub fn none() -> Self {
        Self {
            mass_percent: 0.0,
            inertia_percent: 0.0,
            load_mass: Interval::fixed(0.1),
            friction: None,
            backlash_deg: None,
            geometry_mm: 0.0,
        }
    }

    /// `Err` naming the first bad field: percents in `[0, 100)`, intervals finite with
    /// `0 ≤ min ≤ max`, the geometry error finite and `≥ 0` (NaN fails everywhere).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] with the field's name (`"mass_percent"`, `"inertia_percent"`,
    /// `"load_mass"`, `"friction.coulomb"`, `"friction.viscous"`, `"backlash_deg"`,
    /// `"geometry_mm"`).
    pub fn validate(&self) -> Result<(), Error> {
        for (name, value) in [
            ("mass_percent", self.mass_percent),
            ("inertia_percent", self.inertia_percent),
        ] {
            if !(value.is_finite() && (0.0..100.0).contains(&value)) {
                return Err(Error::InvalidParameter {
                    name,
                    value,
                    reason: "a percentage must be in [0, 100)",
                });
            }
        }
        self.load_mass.check("load_mass")?;
        if let Some(f) = &self.friction {
            f.coulomb.check("friction.coulomb")?;
            f.viscous.check("friction.viscous")?;
        }
        if let Some(b) = &self.backlash_deg {
            b.check("backlash_deg")?;
        }
        if !(self.geometry_mm.is_finite() && self.geometry_mm >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "geometry_mm",
                value: self.geometry_mm,
                reason: "must be finite and >= 0",
            });
        }
        Ok(())
    }

    /// The draw of run `index` of the study with seed `seed`, around the nominal plant `nominal`
    /// and geometry `geometry`: a ChaCha8 generator seeded with `seed` on stream `index`, so that
    /// every run is independent of the others and of the order they run in.
    ///
    /// # Errors
    /// As [`Uncertainty::validate`]; a drawn geometry or friction the component crates refuse
    /// (a ±mm error larger than a link) as their errors.
    pub fn sample_around(
        &self,
        nominal: &DeltaParameters,
        geometry: &DeltaGeometry,
        seed: u64,
        index: u64,
    ) -> Result<Sample, Error> {
        self.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        // The draw order is fixed (part of the study's definition): masses, inertia, load,
        // friction, backlash, geometry, noise seed; every part draws even when it is off.
        let factor = |percent: f64, rng: &mut ChaCha8Rng| {
            Interval::new(1.0 - percent / 100.0, 1.0 + percent / 100.0).draw(rng)
        };
        let m = self.mass_percent;
        let upper = nominal.upper_arm_mass() * factor(m, &mut rng);
        let elbow = nominal.elbow_mass() * factor(m, &mut rng);
        let lower = nominal.lower_arm_mass() * factor(m, &mut rng);
        let platform = nominal.platform_mass() * factor(m, &mut rng);
        let inertia = factor(self.inertia_percent, &mut rng);
        let load = self.load_mass.draw(&mut rng);
        let (coulomb, viscous) = match &self.friction {
            Some(f) => (f.coulomb.draw(&mut rng), f.viscous.draw(&mut rng)),
            None => (rng.random::<f64>(), rng.random::<f64>()),
        };
        let width_deg = match &self.backlash_deg {
            Some(b) => b.draw(&mut rng),
            None => rng.random::<f64>(),
        };
        let e = self.geometry_mm * 1e-3;
        let length = |nominal: f64, rng: &mut ChaCha8Rng| {
            nominal + Interval::new(0.0, 2.0 * e).draw(rng) - e
        };
        let base = length(geometry.base_radius(), &mut rng);
        let platform_r = length(geometry.platform_radius(), &mut rng);
        let l1 = length(geometry.upper_arm(), &mut rng);
        let l2 = length(geometry.lower_arm(), &mut rng);
        let noise_seed: u64 = rng.random();

        let plant = nominal
            .with_upper_arm_mass(upper)?
            .with_elbow_mass(elbow)?
            .with_lower_arm_mass(lower)?
            .with_platform_mass(platform)?
            .with_load_mass(load)?
            .with_motor_inertia(nominal.motor_inertia() * inertia)?;
        let mut plant_geometry = if self.geometry_mm > 0.0 {
            DeltaGeometry::new(base, platform_r, l1, l2)?.with_arm_angles(geometry.arm_angles())?
        } else {
            *geometry
        };
        if let Some(limits) = geometry.joint_limits() {
            plant_geometry = plant_geometry.with_joint_limits(*limits);
        }
        let friction = match &self.friction {
            Some(_) => {
                let f = StribeckFriction::ASSUMED_SERVO;
                Some(JointFriction::uniform(StribeckFriction::new(
                    coulomb,
                    STATIC_TO_COULOMB * coulomb,
                    f.stribeck_velocity(),
                    viscous,
                    f.smoothing(),
                )?))
            }
            None => None,
        };
        let backlash = match &self.backlash_deg {
            Some(_) => {
                let a = GearedJoint::ASSUMED;
                Some(GearedJoint {
                    gear: GearBacklash::new(
                        width_deg.to_radians(),
                        a.gear.stiffness(),
                        a.gear.damping(),
                    )?,
                    motor_inertia: a.motor_inertia * inertia,
                })
            }
            None => None,
        };
        Ok(Sample {
            index,
            plant,
            geometry: plant_geometry,
            friction,
            backlash,
            noise_seed,
        })
    }

    /// [`Uncertainty::sample_around`] the paper's plant ([`DeltaParameters::paper`],
    /// [`DeltaGeometry::paper`]).
    ///
    /// # Errors
    /// As [`Uncertainty::sample_around`].
    pub fn sample(&self, seed: u64, index: u64) -> Result<Sample, Error> {
        self.sample_around(
            &DeltaParameters::paper(),
            &DeltaGeometry::paper(),
            seed,
            index,
        )
    }
}
