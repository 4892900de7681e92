//! Adams–Bashforth and Adams–Moulton coefficients, derived exactly.
//!
//! Source: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I* (2nd ed.,
//! 1993), Sect. III.1. In backward differences the k-step methods read
//! `y_{n+1} = y_n + h Σ_{m<k} γ_m ∇^m f_n` (explicit, Adams–Bashforth, order k) and
//! `y_{n+1} = y_n + h Σ_{m<k} γ*_m ∇^m f_{n+1}` (implicit, Adams–Moulton, order k),
//! where the γ follow from the generating functions `-t/((1-t) ln(1-t))` and
//! `-t/ln(1-t)`, i.e. the recurrences
//! `Σ_{i=0}^{m} γ_i/(m+1-i) = 1` and `Σ_{i=0}^{m} γ*_i/(m+1-i) = 0` (m ≥ 1), γ_0 = γ*_0 = 1.
//! Expanding `∇^m f_n = Σ_j (-1)^j C(m,j) f_{n-j}` gives the Lagrange-form weights
//! `β_j = (-1)^j Σ_{m=j}^{k-1} γ_m C(m, j)`.
//!
//! Everything is done in exact rational arithmetic ([`Ratio`]); nothing is typed by hand.

use super::rational::Ratio;

/// Highest order supported (denominators and binomials stay well inside `i128`).
pub const MAX_ORDER: usize = 16;
/// Lowest order supported.
pub const MIN_ORDER: usize = 1;

fn binomial(m: usize, j: usize) -> i128 {
    let mut c: i128 = 1;
    for i in 0..j {
        c = c * (m - i) as i128 / (i + 1) as i128;
    }
    c
}

/// The backward-difference coefficients γ_0..γ_{k-1} of Adams–Bashforth (HNW I, III.1).
pub fn bashforth_gammas(k: usize) -> Vec<Ratio> {
    gammas(k, Ratio::ONE)
}

/// The backward-difference coefficients γ*_0..γ*_{k-1} of Adams–Moulton (HNW I, III.1).
pub fn moulton_gammas(k: usize) -> Vec<Ratio> {
    gammas(k, Ratio::ZERO)
}

/// Solves `Σ_{i=0}^{m} γ_i/(m+1-i) = rhs` for m ≥ 1 with γ_0 = 1.
fn gammas(k: usize, rhs: Ratio) -> Vec<Ratio> {
    let mut g = Vec::with_capacity(k);
    if k == 0 {
        return g;
    }
    g.push(Ratio::ONE);
    for m in 1..k {
        let mut sum = Ratio::ZERO;
        for (i, gi) in g.iter().enumerate() {
            sum = sum + *gi * Ratio::new(1, (m + 1 - i) as i128);
        }
        g.push(rhs - sum);
    }
    g
}

fn lagrange_weights(gammas: &[Ratio]) -> Vec<Ratio> {
    let k = gammas.len();
    (0..k)
        .map(|j| {
            let mut s = Ratio::ZERO;
            for (m, gm) in gammas.iter().enumerate().skip(j) {
                s = s + *gm * Ratio::from_integer(binomial(m, j));
            }
            if j % 2 == 1 {
                -s
            } else {
                s
            }
        })
        .collect()
}

/// Adams–Bashforth weights of order `k`: `y_{n+1} = y_n + h Σ_{j<k} β_j f_{n-j}`.
///
/// # Panics
/// If `k` is outside `MIN_ORDER..=MAX_ORDER`.
pub fn adams_bashforth(k: usize) -> Vec<Ratio> {
    assert!(
        (MIN_ORDER..=MAX_ORDER).contains(&k),
        "order {k} out of range"
    );
    lagrange_weights(&bashforth_gammas(k))
}

/// Adams–Moulton weights of order `k`: `y_{n+1} = y_n + h Σ_{j<k} β*_j f_{n+1-j}`
/// (β*_0 multiplies the new value f_{n+1}).
///
/// # Panics
/// If `k` is outside `MIN_ORDER..=MAX_ORDER`.
pub fn adams_moulton(k: usize) -> Vec<Ratio> {
    assert!(
        (MIN_ORDER..=MAX_ORDER).contains(&k),
        "order {k} out of range"
    );
    lagrange_weights(&moulton_gammas(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i128, d: i128) -> Ratio {
        Ratio::new(n, d)
    }

    /// The classical low-order tables (HNW I, Tables III.1.1 and III.1.2).
    #[test]
    fn low_orders_match_textbook_tables() {
        assert_eq!(adams_bashforth(2), vec![r(3, 2), r(-1, 2)]);
        assert_eq!(
            adams_bashforth(4),
            vec![r(55, 24), r(-59, 24), r(37, 24), r(-9, 24)]
        );
        assert_eq!(adams_moulton(2), vec![r(1, 2), r(1, 2)]);
        assert_eq!(
            adams_moulton(4),
            vec![r(9, 24), r(19, 24), r(-5, 24), r(1, 24)]
        );
        assert_eq!(
            bashforth_gammas(6),
            vec![r(1, 1), r(1, 2), r(5, 12), r(3, 8), r(251, 720), r(95, 288)]
        );
    }

    /// Independent check: a method of order k integrates s^q exactly on [0, 1] for
    /// q < k, with nodes at s = -j (Bashforth) or s = 1 - j (Moulton):
    /// Σ_j β_j node_j^q = 1/(q+1), exactly.
    #[test]
    fn weights_satisfy_exact_order_conditions_up_to_max_order() {
        for k in MIN_ORDER..=MAX_ORDER {
            for (weights, shift) in [(adams_bashforth(k), 0i128), (adams_moulton(k), 1)] {
                for q in 0..k as u32 {
                    let mut sum = Ratio::ZERO;
                    for (j, b) in weights.iter().enumerate() {
                        let node = shift - j as i128;
                        sum = sum + *b * Ratio::from_integer(node.pow(q));
                    }
                    assert_eq!(sum, r(1, q as i128 + 1), "k={k} q={q} shift={shift}");
                }
            }
        }
    }

    #[test]
    fn order_ten_denominators() {
        // Both order-10 tables share the denominator 7257600 = 2·10!.
        let ab = adams_bashforth(10);
        assert_eq!(ab[0], r(30277247, 7257600));
        let am = adams_moulton(10);
        assert_eq!(am[0], r(2082753, 7257600));
    }
}
