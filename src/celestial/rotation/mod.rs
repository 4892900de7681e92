//! Titan's rotation, numerically (Sect. 2 and 4.1 of Noyelles, Lemaître & Vienne 2008).
//!
//! * [`hamiltonian`]: eq. (hamilton) in the modified Andoyer variables, Saturn's
//!   direction in the body frame (eq. passage), Hamilton's equations derived by hand,
//!   the typos of the printed equations and their variants, the Jacobi integral of the
//!   circular orbit.
//! * [`system`]: the equations as an [`crate::ode::OdeSystem`] over an orbit source,
//!   with exact Jacobians by forward-mode AD ([`scalar::Dual6`]).
//! * [`stability`]: the periodic orbit (Cassini state) of the full non-averaged problem
//!   on a circular orbit and its Floquet (free-libration) frequencies.
//!
//! The state vector is `[p − n t, P, r, R, ξq, ηq]`, time in Julian years from J1980.

pub mod error;
pub mod hamiltonian;
pub mod run;
pub mod scalar;
pub mod stability;
pub mod system;

pub use error::RotationError;
pub use hamiltonian::{
    reduce_angle_rad, Angles, DerivedAngles, DistanceFactor, Forcing, FreeRotation, ModelVariants,
    RotationModel, RotationState, STATE_DIMENSION,
};
pub use stability::{free_libration_frequencies, FloquetOptions, FreeLibrations};
pub use system::{spin_phase, DirectOrbit, GridOrbit, OrbitSource, RotationSystem};
