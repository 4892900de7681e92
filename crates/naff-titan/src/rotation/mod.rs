//! Titan's rotation, numerically (Sect. 2 and 4.1 of Noyelles, Lemaître & Vienne 2008).
//!
//! * [`hamiltonian`]: eq. (21) \[equ:hamilton\] in the modified Andoyer variables, Saturn's
//!   direction in the body frame (eq. (26) \[equ:passage\]), Hamilton's equations derived by hand,
//!   the typos of the printed equations and their variants ([`ModelVariants`]), the
//!   Jacobi integral of the circular orbit.
//! * [`system`]: the equations as an [`crate::ode::OdeSystem`] over an [`OrbitSource`]
//!   ([`GridOrbit`] for runs, [`DirectOrbit`] for checks), with exact Jacobians by
//!   forward-mode AD ([`scalar::Dual6`]).
//! * [`stability`]: the periodic Cassini state of the full non-averaged problem on a
//!   circular orbit and its Floquet (free-libration) frequencies.
//! * [`run`]: Table 8 \[tab:condini1\] ("Initial conditions"), the ABM-10 run with decimated samples, CSV and
//!   JSON manifest.
//!
//! The state vector is `[p − n t, P, r, R, ξq, ηq]`, time in Julian years from J1980.
//!
//! # A run, as the Titan pipeline makes it
//! ```no_run
//! use naff_titan::constants::{HamiltonianCoefficients, SatelliteParameters};
//! use naff_titan::ephemeris::compact;
//! use naff_titan::rotation::run::{integrate, Column, RunSettings};
//! use naff_titan::rotation::{GridOrbit, ModelVariants, RotationModel};
//!
//! let coefficients = HamiltonianCoefficients::new(&SatelliteParameters::titan_2008())?;
//! let model = RotationModel::new(coefficients, ModelVariants::default());
//! let settings = RunSettings::default(); // −4500 yr, 9059.5584 yr, h = 1.6e-4, 848 and 864
//! let ephemeris = compact::compact();
//! let source = GridOrbit::new(&ephemeris, settings.start_years, settings.step_years)?;
//! let output = integrate(model, source, &settings, &mut |_progress| {})?;
//! let every_864 = output.series(864).expect("decimation 864 was requested");
//! let sigma = every_864.column(Column::Sigma); // dt = every_864.dt_years, t0 = −4500
//! output.write_to_dir("titan-integration")?; // samples_848.csv, samples_864.csv, manifest.json
//! // Later, without integrating again:
//! let stored = naff_titan::rotation::read_run_dir("titan-integration")?;
//! assert_eq!(stored.series(864), Some(every_864));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod error;
pub mod hamiltonian;
pub mod run;
pub mod scalar;
pub mod stability;
pub mod system;

pub use error::RotationError;
pub use hamiltonian::{
    reduce_angle_rad, spin_phase, Angles, DerivedAngles, DistanceFactor, Forcing, FreeRotation,
    ModelVariants, RotationModel, RotationState, STATE_DIMENSION,
};
pub use run::{
    initial_conditions, integrate, read_run_dir, Column, InitialConditionSettings,
    InitialConditions, ObliquityFormula, Progress, RunOutput, RunSettings, Sample, SampleSeries,
    StoredRun,
};
pub use stability::{free_libration_frequencies, FloquetOptions, FreeLibrations};
pub use system::{DirectOrbit, GridOrbit, OrbitSource, RotationSystem};
