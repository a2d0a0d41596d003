//! Extremes of a polynomial on an interval, exactly (up to rounding): the trajectory check
//! needs the largest |q| and |q̇| of every quintic segment, however short or long the segment
//! is, at a cost that does not depend on its duration.

/// Coefficients `c[0] + c[1] s + …`, lowest degree first.
pub(crate) type Poly = [f64; 6];

/// `p` evaluated at `s` (Horner).
pub(crate) fn eval(p: &Poly, s: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * s + c)
}

/// The derivative of `p` (its degree one lower; the top coefficient becomes zero).
pub(crate) fn derivative(p: &Poly) -> Poly {
    let mut d = [0.0; 6];
    for i in 1..6 {
        d[i - 1] = i as f64 * p[i];
    }
    d
}

/// Bounds `[min, max]` on `p` over `[0, h]` (h ≥ 0) from its coefficients alone: cheap, and
/// tight enough that most segments need no roots found.
pub(crate) fn coarse_range(p: &Poly, h: f64) -> (f64, f64) {
    let mut spread = 0.0;
    let mut hi = 1.0;
    for c in &p[1..] {
        hi *= h;
        spread += c.abs() * hi;
    }
    (p[0] - spread, p[0] + spread)
}

/// The points of `[lo, hi]` where `p` can take its extremes on the interval: both ends and
/// the real roots of p′ inside, in increasing order. At most six points.
pub(crate) fn critical_points(p: &Poly, lo: f64, hi: f64) -> Vec<f64> {
    let mut out = vec![lo];
    out.extend(roots(&derivative(p), lo, hi, 4));
    out.push(hi);
    out
}

/// The real roots of `p` (of degree at most `degree`) strictly inside `(lo, hi)`, in
/// increasing order: between consecutive critical points `p` is monotone, so a sign change
/// there brackets exactly one root, found by bisection. Recursion depth is the degree.
fn roots(p: &Poly, lo: f64, hi: f64, degree: usize) -> Vec<f64> {
    if degree == 0 {
        return Vec::new();
    }
    let mut knots = vec![lo];
    knots.extend(roots(&derivative(p), lo, hi, degree - 1));
    knots.push(hi);
    let mut out = Vec::new();
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (fa, fb) = (eval(p, a), eval(p, b));
        if fa == 0.0 && a > lo {
            out.push(a);
        } else if fa * fb < 0.0 {
            out.push(bisect(p, a, b, fa));
        }
    }
    out.dedup();
    out
}

/// The root of `p` in `(a, b)` where `p(a) = fa` and `p(b)` have opposite signs.
fn bisect(p: &Poly, mut a: f64, mut b: f64, fa: f64) -> f64 {
    // Down to a bracket 1e-15 of its starting width (about 50 halvings): the extreme value
    // there is exact to rounding, since p′ vanishes at the root.
    let tolerance = (b - a) * 1e-15;
    while b - a > tolerance {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (eval(p, m) < 0.0) == (fa < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_roots_of_a_product() {
        // (s − 0.1)(s − 0.5)(s − 0.9) = s³ − 1.5 s² + 0.59 s − 0.045
        let p = [-0.045, 0.59, -1.5, 1.0, 0.0, 0.0];
        let r = roots(&p, 0.0, 1.0, 5);
        assert_eq!(r.len(), 3);
        for (x, want) in r.iter().zip([0.1, 0.5, 0.9]) {
            assert!((x - want).abs() < 1e-12, "{x} vs {want}");
        }
    }

    #[test]
    fn critical_points_of_a_parabola() {
        // (s − 0.25)² has its minimum at 0.25.
        let p = [0.0625, -0.5, 1.0, 0.0, 0.0, 0.0];
        let c = critical_points(&p, 0.0, 1.0);
        assert_eq!(c.len(), 3);
        assert!((c[1] - 0.25).abs() < 1e-12);
    }
}
