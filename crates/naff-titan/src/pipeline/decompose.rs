//! The eighteen decompositions of a run: the six variables in both samples, and the
//! second sample again with the alternate window of the reliability test.

use super::reliability;
use crate::pipeline::settings::{PipelineError, Variable};
use crate::rotation::run::RunOutput;
use naff::term::Decomposition;
use naff::Naff;

/// The decompositions of one variable: the two samples with the default window, and the
/// second (864-step) sample again with the window of order
/// [`reliability::ALTERNATE_WINDOW_ORDER`], for the reliability test.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableDecompositions {
    /// The 848- and 864-step samples, window order 1.
    pub samples: [Decomposition; 2],
    /// The 864-step sample, window order [`reliability::ALTERNATE_WINDOW_ORDER`].
    pub alternate_window: Decomposition,
}

/// The resolution rule of the Titan decompositions, in bins `2π/T`: super-resolution
/// (the engine's default is the main-lobe half-width, `p + 1`), as in the NAFF of the
/// paper (Sect. 4.2). The integration is quasi-periodic to round-off, so close lines can
/// be split; the reliability test ([`reliability`]) then judges each free mode by its
/// stability under a change of window. With the default rule, a run shorter than about
/// 2400 years merges φw with the forced line φ6 − Φ6 (0.46 bins apart over 1130 years)
/// into one blended term, and T_w is pulled by 2.4 % with a window shift of only 0.1 %;
/// over the full 9059.6 years the two are 3.9 bins apart and either rule gives the same
/// periods.
pub const MIN_SEPARATION_BINS: f64 = 0.25;

/// Decomposes the six variables in both samples, and the second sample once more with the
/// alternate window (eighteen decompositions, in parallel). Phases are at J1980 (the
/// engine's default origin).
pub fn decompose_all(run: &RunOutput) -> Result<Vec<VariableDecompositions>, PipelineError> {
    use rayon::prelude::*;
    let engine_error = |stage, variable: Variable| {
        move |source| PipelineError::Engine {
            stage,
            variable: variable.key(),
            source,
        }
    };
    let alternate = reliability::ALTERNATE_WINDOW_ORDER;
    let jobs: Vec<(Variable, usize, u32)> = Variable::ALL
        .iter()
        .flat_map(|&v| [(v, 0, 1), (v, 1, 1), (v, 1, alternate)])
        .collect();
    let results: Vec<Result<Decomposition, PipelineError>> = jobs
        .par_iter()
        .map(|&(v, sample, window_order)| {
            let samples = &run.series[sample];
            let series = v.series(samples).map_err(engine_error("series", v))?;
            let n_terms = v.n_terms().min(naff::engine::max_supported_terms(
                series.len(),
                window_order,
            ));
            // A plan per (length, term count): cheap next to the decomposition itself.
            let plan = Naff::builder()
                .max_terms(n_terms)
                .window_order(window_order)
                .min_separation(MIN_SEPARATION_BINS)
                .build(series.len())
                .map_err(engine_error("plan", v))?;
            plan.decompose(&series)
                .map_err(engine_error("decomposition", v))
        })
        .collect();
    let mut out = Vec::new();
    let mut it = results.into_iter();
    while let (Some(a), Some(b), Some(c)) = (it.next(), it.next(), it.next()) {
        out.push(VariableDecompositions {
            samples: [a?, b?],
            alternate_window: c?,
        });
    }
    Ok(out)
}
