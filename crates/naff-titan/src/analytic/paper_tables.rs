//! The paper's printed values, as printed, for comparison only (never used as inputs).
//!
//! Each value is kept as its printed text so that its printed precision (half a unit of
//! the last printed digit) is known exactly.

/// A value as printed in the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Printed {
    /// The row label, as in the paper.
    pub label: &'static str,
    /// The printed number, in Rust float syntax.
    pub text: &'static str,
}

impl Printed {
    pub const fn new(label: &'static str, text: &'static str) -> Self {
        Self { label, text }
    }
    /// The printed number.
    ///
    /// # Panics
    /// If `text` is not a number (a typo in this file, caught by the tests).
    pub fn value(&self) -> f64 {
        self.text.parse().expect("printed value parses")
    }
    /// Half a unit of the last printed digit.
    pub fn half_unit(&self) -> f64 {
        let (mantissa, exponent) = match self.text.split_once(['e', 'E']) {
            Some((m, e)) => (m, e.parse::<i32>().expect("exponent parses")),
            None => (self.text, 0),
        };
        let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
        0.5 * 10f64.powi(exponent - decimals)
    }
    /// Whether `computed` rounds to the printed value (|computed − printed| ≤ half a unit,
    /// with a 1e-6 margin for the binary representation of the printed decimal).
    pub fn is_reproduced_by(&self, computed: f64) -> bool {
        (computed - self.value()).abs() <= self.half_unit() * (1.0 + 1e-6)
    }
}

/// Table 2 \[tab:coef\] ("Values used in the Hamiltonian").
pub const TABLE_COEF: [Printed; 7] = [
    Printed::new("d0 (km)", "1222345.284"),
    Printed::new("n* (rad/y)", "143.8339397847"),
    Printed::new("gamma1", "1.016129e-4"),
    Printed::new("gamma2", "7.248387e-5"),
    Printed::new("delta1", "-1.522286e-4"),
    Printed::new("delta2", "-1.085897e-4"),
    Printed::new("delta_s", "9.247193e-5"),
];

/// Table 3 \[tab:ab\] ("Numerical values of a_i and b_i").
pub const TABLE_AB: [Printed; 8] = [
    Printed::new("a1", "-4.9990584229813e-1"),
    Printed::new("a2", "1.12039208002146e-2"),
    Printed::new("a3", "1.56929503117011e-5"),
    Printed::new("b1", "2.49984306803404e-1"),
    Printed::new("b2", "5.60213623923651e-3"),
    Printed::new("b3", "4.70788509351034e-5"),
    Printed::new("b4", "1.75839129195533e-7"),
    Printed::new("b5", "2.46284149427823e-10"),
];

/// Eqs. (35) \[equ:Kstar\], (36) \[equ:Pstar\], (37) \[equ:Rstar\]; K* also in arcseconds.
pub const EQUILIBRIUM: [Printed; 4] = [
    Printed::new("K* (rad)", "1.1204858615e-2"),
    Printed::new("K* (arcsec)", "2311.168"),
    Printed::new("P*", "1"),
    Printed::new("R*", "6.2773771522e-5"),
];

/// Table 4 \[tab:muga\] ("Numerical values of the coefficients μ_xx and γ_xx").
pub const TABLE_MUGA: [Printed; 8] = [
    Printed::new("gamma_sigma_sigma", "2.1717941364e-4"),
    Printed::new("gamma_sigma_rho", "1.3632529077e-8"),
    Printed::new("gamma_rho_rho", "1.6372888272e-8"),
    Printed::new("gamma_qq", "3.4788181236e-4"),
    Printed::new("mu_sigma_sigma", "5.0000000409e-1"),
    Printed::new("mu_sigma_rho", "-6.5206613577e-5"),
    Printed::new("mu_rho_rho", "1.0387557096"),
    Printed::new("mu_qq", "1.4564940392e-5"),
];

/// Table 5 \[tab:decoupl\]: ζ1, ζ2, ζ3, ψ1, ψ2, ψ3, α, β.
pub const TABLE_DECOUPL: [Printed; 8] = [
    Printed::new("zeta1", "2.1717941364e-4"),
    Printed::new("zeta2", "1.6372032547e-8"),
    Printed::new("zeta3", "3.4788181236e-4"),
    Printed::new("psi1", "0.5000000000"),
    Printed::new("psi2", "1.0387557096"),
    Printed::new("psi3", "1.4564940392e-5"),
    Printed::new("alpha", "-6.1404734778e-9"),
    Printed::new("beta", "6.2770815833e-5"),
];

/// Table 6 \[tab:frek\] (C/MR² = 0.31): ω (rad/y) and T (years) for u, v, w.
pub const TABLE_FREK_OMEGA: [Printed; 3] = [
    Printed::new("u", "2.9998383244"),
    Printed::new("v", "3.7541492157e-2"),
    Printed::new("w", "2.0491499350e-2"),
];
pub const TABLE_FREK_PERIOD: [Printed; 3] = [
    Printed::new("u", "2.0945079794"),
    Printed::new("v", "167.36642435"),
    Printed::new("w", "306.62399075"),
];

/// Table 18 \[tab:frekdr\] (C/MR² = 0.35): ω (rad/y) and T (years) for u, v, w.
pub const TABLE_FREKDR_OMEGA: [Printed; 3] = [
    Printed::new("u", "2.822839"),
    Printed::new("v", "3.324655e-2"),
    Printed::new("w", "1.814709e-2"),
];
pub const TABLE_FREKDR_PERIOD: [Printed; 3] = [
    Printed::new("u", "2.225839"),
    Printed::new("v", "188.987571"),
    Printed::new("w", "346.236493"),
];
