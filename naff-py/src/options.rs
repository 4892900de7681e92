//! Engine options from the keyword arguments of the Python API (a dict built by
//! `naff_rs._options`): every key is an option of `naff::NaffBuilder` under the same name,
//! `None` is the engine's default, and an unknown key is an error.

use crate::errors::invalid_option;
use naff::{NaffBuilder, Polish, Stability};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The option names, in the order the documentation lists them.
pub const OPTION_NAMES: [&str; 12] = [
    "terms",
    "window_order",
    "min_signal_to_noise",
    "min_separation",
    "min_relative_amplitude",
    "duplicate_tolerance",
    "max_refinement_iterations",
    "refinement_tolerance",
    "phase_origin",
    "padding",
    "polish",
    "stability",
];

/// The builder of `options` (`None`: every default). The options are validated when the
/// plan is built.
pub fn builder(options: Option<&Bound<'_, PyDict>>) -> PyResult<NaffBuilder> {
    let mut b = NaffBuilder::default();
    let Some(options) = options else {
        return Ok(b);
    };
    for (key, value) in options.iter() {
        let key: String = key.extract()?;
        if value.is_none() {
            continue;
        }
        let bad = |e: PyErr| invalid_option(format!("option {key}: {e}"));
        b = match key.as_str() {
            "terms" => b.max_terms(value.extract().map_err(bad)?),
            "window_order" => b.window_order(value.extract().map_err(bad)?),
            "min_signal_to_noise" => b.min_signal_to_noise(value.extract().map_err(bad)?),
            "min_separation" => b.min_separation(value.extract().map_err(bad)?),
            "min_relative_amplitude" => b.min_relative_amplitude(value.extract().map_err(bad)?),
            "duplicate_tolerance" => b.duplicate_tolerance(value.extract().map_err(bad)?),
            "max_refinement_iterations" => {
                b.max_refinement_iterations(value.extract().map_err(bad)?)
            }
            "refinement_tolerance" => b.refinement_tolerance(value.extract().map_err(bad)?),
            "phase_origin" => b.phase_origin(value.extract().map_err(bad)?),
            "padding" => b.padding(value.extract().map_err(bad)?),
            "polish" => {
                let name: String = value.extract().map_err(bad)?;
                b.polish(match name.as_str() {
                    "auto" => Polish::Auto,
                    "never" | "off" => Polish::Off,
                    "always" | "on" => Polish::On,
                    _ => {
                        return Err(invalid_option(format!(
                            "option polish = {name:?}: must be \"auto\", \"never\" or \"always\""
                        )))
                    }
                })
            }
            "stability" => {
                let name: String = value.extract().map_err(bad)?;
                let test: Stability = name.parse().map_err(|_| {
                    invalid_option(format!(
                        "option stability = {name:?}: must be \"off\", \"window\" or \"halves\""
                    ))
                })?;
                b.stability(test)
            }
            "frequency_band" => {
                let (min, max): (f64, f64) = value.extract().map_err(bad)?;
                b.frequency_band(min, max)
            }
            other => {
                return Err(invalid_option(format!(
                    "unknown option {other:?}; the options are {}, frequency_band",
                    OPTION_NAMES.join(", ")
                )))
            }
        };
    }
    Ok(b)
}
