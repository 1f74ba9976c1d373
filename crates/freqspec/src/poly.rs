//! Polynomial helpers: complex Horner evaluation, all complex roots (Aberth–Ehrlich, used only at
//! construction time) and allocation-free isolation of the real roots of small real polynomials.
//!
//! Internal conventions: the `*_desc` functions take coefficients highest power first (the public
//! convention of [`crate::TransferFunction`]); the real-root tools take them **lowest power first**
//! (ascending), with at most [`MAX_DEGREE`] + 1 coefficients.

use num_complex::Complex64;

/// Largest degree handled by the allocation-free real-root tools.
pub(crate) const MAX_DEGREE: usize = 8;

/// Evaluates a polynomial (highest power first) at a complex point by Horner's rule.
#[inline]
pub(crate) fn horner_desc(p: &[f64], s: Complex64) -> Complex64 {
    let mut acc = Complex64::new(0.0, 0.0);
    for &c in p {
        acc = acc * s + c;
    }
    acc
}

/// Evaluates a real polynomial (highest power first) at `s = jω`: [`horner_desc`] with the
/// product by `jω` written out, `(a + jb)·jω = −bω + jaω`. The same bits as `horner_desc` at
/// `Complex64::new(0.0, omega)` for finite values (the general product adds `a·0` and `b·0`,
/// which only ever change the sign of a zero), in a third of its multiplications.
#[inline]
pub(crate) fn horner_desc_imaginary(p: &[f64], omega: f64) -> Complex64 {
    let (mut re, mut im) = (0.0, 0.0);
    for &c in p {
        (re, im) = (c - im * omega, re * omega);
    }
    Complex64::new(re, im)
}

/// Evaluates a real polynomial (lowest power first) and its derivative at `x`.
#[inline]
pub(crate) fn horner_asc_with_derivative(p: &[f64], x: f64) -> (f64, f64) {
    let mut v = 0.0;
    let mut d = 0.0;
    for &c in p.iter().rev() {
        d = d * x + v;
        v = v * x + c;
    }
    (v, d)
}

/// Evaluates a real polynomial (lowest power first) at `x`.
#[inline]
pub(crate) fn horner_asc(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * x + c)
}

/// Reusable storage of [`complex_roots_desc_into`] (allocation-free once it has seen a
/// polynomial of the degree at hand).
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct RootScratch {
    monic: Vec<f64>,
    dmonic: Vec<f64>,
    done: Vec<bool>,
    members: Vec<usize>,
    d: Vec<f64>,
    dd: Vec<f64>,
    used: Vec<bool>,
}

impl RootScratch {
    /// Capacity for polynomials of `degree` (no allocation for them afterwards).
    pub(crate) fn reserve(&mut self, degree: usize) {
        let n = degree + 1;
        for v in [&mut self.monic, &mut self.dmonic, &mut self.d, &mut self.dd] {
            v.reserve(n.saturating_sub(v.len()));
        }
        for v in [&mut self.done, &mut self.used] {
            v.reserve(n.saturating_sub(v.len()));
        }
        self.members.reserve(n.saturating_sub(self.members.len()));
    }
}

/// All complex roots of a polynomial given highest power first, whose leading coefficient is
/// non-zero. Aberth–Ehrlich iteration followed by Newton polishing; conjugate pairs are made exact
/// and near-real roots are made real, so callers can rely on the symmetry.
pub(crate) fn complex_roots_desc(p: &[f64]) -> Vec<Complex64> {
    let mut z = Vec::new();
    complex_roots_desc_into(p, &mut RootScratch::default(), &mut z);
    z
}

/// [`complex_roots_desc`] into `z` (cleared first), with the storage of `scratch`: the same
/// roots, bit for bit.
pub(crate) fn complex_roots_desc_into(
    p: &[f64],
    scratch: &mut RootScratch,
    z: &mut Vec<Complex64>,
) {
    z.clear();
    let n = p.len().saturating_sub(1);
    if n == 0 {
        return;
    }
    let lead = p[0];
    let monic = &mut scratch.monic;
    monic.clear();
    monic.extend(p.iter().map(|c| c / lead));
    let dmonic = &mut scratch.dmonic;
    dmonic.clear();
    dmonic.extend((0..n).map(|k| monic[k] * (n - k) as f64));
    // Initial guesses on a circle of the Fujiwara-like radius, rotated off the real axis.
    let radius = monic[1..]
        .iter()
        .enumerate()
        .map(|(k, c)| c.abs().powf(1.0 / (k as f64 + 1.0)))
        .fold(0.0_f64, f64::max)
        .max(1e-3);
    z.extend((0..n).map(|k| {
        let angle = 2.0 * core::f64::consts::PI * (k as f64) / (n as f64) + 0.4;
        Complex64::from_polar(radius, angle)
    }));
    for _ in 0..800 {
        let mut biggest = 0.0_f64;
        for i in 0..n {
            let pv = horner_desc(monic, z[i]);
            let dv = horner_desc(dmonic, z[i]);
            if pv.norm() == 0.0 {
                continue;
            }
            let ratio = pv / dv;
            let mut sum = Complex64::new(0.0, 0.0);
            for j in 0..n {
                if j != i {
                    sum += (z[i] - z[j]).inv();
                }
            }
            let w = ratio / (Complex64::new(1.0, 0.0) - ratio * sum);
            if w.is_finite() {
                z[i] -= w;
                biggest = biggest.max(w.norm() / z[i].norm().max(1e-300));
            }
        }
        if biggest < 1e-15 {
            break;
        }
    }
    // Newton polish on the monic polynomial.
    for zi in z.iter_mut() {
        for _ in 0..3 {
            let pv = horner_desc(monic, *zi);
            let dv = horner_desc(dmonic, *zi);
            let step = pv / dv;
            if step.is_finite() && step.norm() < 1e-3 * zi.norm().max(1e-12) {
                *zi -= step;
            }
        }
    }
    average_clusters(z, scratch);
    symmetrize(z, &mut scratch.used);
}

/// Replaces each cluster of m roots closer than 1e-6 relative (the scatter of an m-fold root is
/// ~eps^(1/m)) by one m-fold root: the cluster mean refined by Newton's method on the (m−1)-th
/// derivative of `p` (`scratch.monic`, highest power first), of which an m-fold root of `p` is
/// a simple root.
fn average_clusters(z: &mut [Complex64], scratch: &mut RootScratch) {
    let n = z.len();
    let RootScratch {
        monic: p,
        done,
        members,
        d,
        dd,
        ..
    } = scratch;
    done.clear();
    done.resize(n, false);
    for i in 0..n {
        if done[i] {
            continue;
        }
        let tol = 1e-6 * z[i].norm().max(1e-300);
        let mut sum = Complex64::new(0.0, 0.0);
        members.clear();
        for j in i..n {
            if !done[j] && (z[j] - z[i]).norm() <= tol {
                sum += z[j];
                members.push(j);
            }
        }
        let m = members.len();
        let mut mean = sum / m as f64;
        if m > 1 {
            d.clear();
            d.extend_from_slice(p);
            for _ in 0..m - 1 {
                let deg = d.len() - 1;
                for (k, dk) in d.iter_mut().enumerate().take(deg) {
                    *dk *= (deg - k) as f64;
                }
                d.truncate(deg);
            }
            let deg = d.len() - 1;
            dd.clear();
            dd.extend((0..deg).map(|k| d[k] * (deg - k) as f64));
            for _ in 0..5 {
                let step = horner_desc(d, mean) / horner_desc(dd, mean);
                if step.is_finite() && step.norm() <= tol {
                    mean -= step;
                }
            }
        }
        for &j in members.iter() {
            z[j] = mean;
            done[j] = true;
        }
    }
}

/// Makes near-real roots real and pairs the rest into exact conjugates.
fn symmetrize(z: &mut [Complex64], used: &mut Vec<bool>) {
    let n = z.len();
    for zi in z.iter_mut() {
        if zi.im.abs() <= 1e-7 * zi.norm().max(1e-300) {
            zi.im = 0.0;
        }
    }
    used.clear();
    used.resize(n, false);
    for i in 0..n {
        if used[i] || zi_is_real(z[i]) {
            continue;
        }
        // Find the closest unused partner to conj(z[i]).
        let target = z[i].conj();
        let mut best = None;
        let mut best_d = f64::INFINITY;
        for j in 0..n {
            if j != i && !used[j] && !zi_is_real(z[j]) {
                let d = (z[j] - target).norm();
                if d < best_d {
                    best_d = d;
                    best = Some(j);
                }
            }
        }
        if let Some(j) = best {
            let re = 0.5 * (z[i].re + z[j].re);
            let im = 0.5 * (z[i].im.abs() + z[j].im.abs());
            z[i] = Complex64::new(re, im);
            z[j] = Complex64::new(re, -im);
            used[i] = true;
            used[j] = true;
        } else {
            // An unpaired complex root of a real polynomial can only be a rounding artefact of a
            // multiple real root.
            z[i].im = 0.0;
        }
    }
}

#[inline]
fn zi_is_real(z: Complex64) -> bool {
    z.im == 0.0
}

/// Number of sign changes in a coefficient sequence, zeros skipped (Descartes' rule of signs).
#[inline]
fn sign_changes(p: &[f64]) -> usize {
    let mut count = 0;
    let mut last = 0.0_f64;
    for &c in p {
        if c != 0.0 {
            if last != 0.0 && (c > 0.0) != (last > 0.0) {
                count += 1;
            }
            last = c;
        }
    }
    count
}

/// Descartes bound on the number of real roots of `p` (ascending) in `(a, ∞)`: the number of sign
/// changes of the Taylor-shifted polynomial `p(a + y)`. Zero means certainly no root there.
pub(crate) fn descartes_bound_above(p: &[f64], a: f64) -> usize {
    let n = p.len();
    let mut q = [0.0; MAX_DEGREE + 1];
    q[..n].copy_from_slice(p);
    // Repeated synthetic division (Taylor shift) in place.
    for i in 0..n {
        for j in (i..n - 1).rev() {
            q[j] += a * q[j + 1];
        }
    }
    sign_changes(&q[..n])
}

/// Descartes bound on the number of real roots of `p` (ascending) in the open interval `(0, b)`:
/// the sign changes of `(1 + y)^n p(b / (1 + y))`.
pub(crate) fn descartes_bound_in_zero_to(p: &[f64], b: f64) -> usize {
    let n = p.len() - 1;
    let mut q = [0.0; MAX_DEGREE + 1];
    // Σ_k p_k b^k (1 + y)^{n-k}
    let mut bk = 1.0;
    for (k, &pk) in p.iter().enumerate() {
        let c = pk * bk;
        bk *= b;
        // add c·(1+y)^{n-k}: binomial coefficients
        let m = n - k;
        let mut binom = 1.0;
        for (i, qi) in q.iter_mut().enumerate().take(m + 1) {
            *qi += c * binom;
            binom = binom * (m - i) as f64 / (i + 1) as f64;
        }
    }
    sign_changes(&q[..=n])
}

/// Safeguarded Newton–bisection for a root of `p` in `[a, b]` where `p(a)` and `p(b)` differ in
/// sign (or one is zero), started at the midpoint.
pub(crate) fn bracketed_root(p: &[f64], a: f64, b: f64) -> f64 {
    bracketed_root_from(p, a, b, 0.5 * (a + b))
}

/// As [`bracketed_root`], started at `x0` (clamped into the bracket).
pub(crate) fn bracketed_root_from(p: &[f64], mut a: f64, mut b: f64, x0: f64) -> f64 {
    let fa = horner_asc(p, a);
    if fa == 0.0 {
        return a;
    }
    let fb = horner_asc(p, b);
    if fb == 0.0 {
        return b;
    }
    let a_negative = fa < 0.0;
    let mut x = if x0 >= a && x0 <= b {
        x0
    } else {
        0.5 * (a + b)
    };
    for _ in 0..200 {
        let (f, d) = horner_asc_with_derivative(p, x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == a_negative {
            a = x;
        } else {
            b = x;
        }
        let step = f / d;
        if step.is_finite() {
            let newton = x - step;
            if step.abs() <= 4.0 * f64::EPSILON * x.abs() {
                return newton;
            }
            if newton > a && newton < b {
                x = newton;
                continue;
            }
        }
        let mid = 0.5 * (a + b);
        if b - a <= 4.0 * f64::EPSILON * b.abs().max(a.abs()) {
            return mid;
        }
        x = mid;
    }
    x
}

/// Real roots of `p` (ascending, degree ≤ [`MAX_DEGREE`]) in `[lo, hi]`, sorted, written to `out`;
/// returns how many. Recursion on the derivative: between consecutive critical points `p` is
/// monotone, so each interval holds at most one root, found by [`bracketed_root`]. Roots of even
/// multiplicity that do not change sign are found only if they are also critical points at which
/// `p` is exactly zero.
pub(crate) fn real_roots_in(p: &[f64], lo: f64, hi: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
    roots_rec(p, lo, hi, out, false)
}

/// As [`real_roots_in`], but only the roots where `p` changes sign from + to − (the maxima of a
/// function whose derivative has the sign of `p`), plus any exact zeros.
pub(crate) fn falling_roots_in(p: &[f64], lo: f64, hi: f64, out: &mut [f64; MAX_DEGREE]) -> usize {
    roots_rec(p, lo, hi, out, true)
}

fn roots_rec(
    p: &[f64],
    lo: f64,
    hi: f64,
    out: &mut [f64; MAX_DEGREE],
    only_falling: bool,
) -> usize {
    // Trim zero leading (highest) coefficients.
    let mut len = p.len();
    while len > 0 && p[len - 1] == 0.0 {
        len -= 1;
    }
    let p = &p[..len];
    if len <= 1 {
        return 0;
    }
    if len == 2 {
        let r = -p[0] / p[1];
        if r >= lo && r <= hi {
            out[0] = r;
            return 1;
        }
        return 0;
    }
    if len == 3 {
        return quadratic_roots_in(p[2], p[1], p[0], lo, hi, out);
    }
    let mut dp = [0.0; MAX_DEGREE];
    for k in 1..len {
        dp[k - 1] = p[k] * k as f64;
    }
    let mut crit = [0.0; MAX_DEGREE];
    let nc = roots_rec(&dp[..len - 1], lo, hi, &mut crit, false);
    let mut count = 0;
    let mut left = lo;
    let mut f_left = horner_asc(p, left);
    if f_left == 0.0 {
        out[count] = left;
        count += 1;
    }
    for right in crit.iter().take(nc).copied().chain(core::iter::once(hi)) {
        if right <= left {
            continue;
        }
        let f_right = horner_asc(p, right);
        if f_right == 0.0 {
            if count < MAX_DEGREE {
                out[count] = right;
                count += 1;
            }
        } else if f_left != 0.0
            && (f_left < 0.0) != (f_right < 0.0)
            && !(only_falling && f_left < 0.0)
            && count < MAX_DEGREE
        {
            out[count] = bracketed_root(p, left, right);
            count += 1;
        }
        left = right;
        f_left = f_right;
    }
    count
}

/// Real roots of a x² + b x + c (a ≠ 0) in [lo, hi], sorted; the cancellation-free form
/// q = −(b + sign(b)√Δ)/2, roots q/a and c/q, each polished by one Newton step.
fn quadratic_roots_in(
    a: f64,
    b: f64,
    c: f64,
    lo: f64,
    hi: f64,
    out: &mut [f64; MAX_DEGREE],
) -> usize {
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return 0;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (mut r1, mut r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    if r1 > r2 {
        core::mem::swap(&mut r1, &mut r2);
    }
    let polish = |x: f64| {
        let d = 2.0 * a * x + b;
        let step = ((a * x + b) * x + c) / d;
        if step.is_finite() { x - step } else { x }
    };
    let mut n = 0;
    for r in [r1, r2] {
        let r = polish(r);
        if r >= lo && r <= hi && (n == 0 || r > out[n - 1]) {
            out[n] = r;
            n += 1;
        }
    }
    n
}

/// An upper bound on the moduli of all roots of `p` (ascending), Fujiwara's bound.
pub(crate) fn root_bound(p: &[f64]) -> f64 {
    let mut len = p.len();
    while len > 0 && p[len - 1] == 0.0 {
        len -= 1;
    }
    if len <= 1 {
        return 0.0;
    }
    let n = len - 1;
    let lead = p[n].abs();
    let mut bound = 0.0_f64;
    for k in 1..=n {
        let mut c = p[n - k].abs() / lead;
        if k == n {
            c *= 0.5;
        }
        bound = bound.max(c.powf(1.0 / k as f64));
    }
    2.0 * bound
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn aberth_finds_known_roots() {
        // (s + 1)(s + 2)(s^2 + 2 s + 5) = s^4 + 5 s^3 + 13 s^2 + 19 s + 10
        let mut r = complex_roots_desc(&[1.0, 5.0, 13.0, 19.0, 10.0]);
        r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        // Sorted: −2, −1 − 2j, −1, −1 + 2j.
        assert_relative_eq!(r[0].re, -2.0, epsilon = 1e-12);
        for rk in &r[1..] {
            assert_relative_eq!(rk.re, -1.0, epsilon = 1e-12);
        }
        assert_relative_eq!(r[1].im, -2.0, epsilon = 1e-12);
        assert_relative_eq!(r[3].im, 2.0, epsilon = 1e-12);
        // Real roots are exactly real, the pair exactly conjugate.
        assert!(r[0].im == 0.0 && r[2].im == 0.0);
        assert!(r[1] == r[3].conj());
    }

    #[test]
    fn real_roots_of_a_product() {
        // (x - 1)(x - 2)(x - 5)(x + 3) ascending: x^4 -5x^3 -7x^2 +41x -30
        let p = [-30.0, 41.0, -7.0, -5.0, 1.0];
        let mut out = [0.0; MAX_DEGREE];
        let n = real_roots_in(&p, 0.0, 100.0, &mut out);
        assert_eq!(n, 3);
        assert_relative_eq!(out[0], 1.0, epsilon = 1e-12);
        assert_relative_eq!(out[1], 2.0, epsilon = 1e-12);
        assert_relative_eq!(out[2], 5.0, epsilon = 1e-12);
        assert!(root_bound(&p) >= 5.0);
    }

    #[test]
    fn quadratic_level_is_exact() {
        // (x − 1e-8)(x − 1e8): a cancellation-prone pair.
        let p = [1.0, -(1e8 + 1e-8), 1.0];
        let mut out = [0.0; MAX_DEGREE];
        assert_eq!(real_roots_in(&p, 0.0, 1e9, &mut out), 2);
        assert_relative_eq!(out[0], 1e-8, max_relative = 1e-14);
        assert_relative_eq!(out[1], 1e8, max_relative = 1e-14);
        assert_eq!(real_roots_in(&p, 0.5, 1e9, &mut out), 1);
        assert_eq!(real_roots_in(&[1.0, 0.0, 1.0], -10.0, 10.0, &mut out), 0);
    }

    #[test]
    fn falling_roots_are_the_maxima() {
        // p = −(x − 1)(x − 2)(x − 3) (ascending): + → − at 1 and 3, − → + at 2.
        let p = [6.0, -11.0, 6.0, -1.0];
        let mut out = [0.0; MAX_DEGREE];
        let n = falling_roots_in(&p, 0.0, 10.0, &mut out);
        assert_eq!(n, 2);
        assert_relative_eq!(out[0], 1.0, epsilon = 1e-12);
        assert_relative_eq!(out[1], 3.0, epsilon = 1e-12);
        assert_eq!(real_roots_in(&p, 0.0, 10.0, &mut out), 3);
    }

    #[test]
    fn descartes_certificates() {
        let p = [-30.0, 41.0, -7.0, -5.0, 1.0];
        assert_eq!(descartes_bound_above(&p, 5.5), 0);
        assert!(descartes_bound_above(&p, 4.0) >= 1);
        assert_eq!(descartes_bound_in_zero_to(&p, 0.9), 0);
        assert!(descartes_bound_in_zero_to(&p, 1.5) >= 1);
    }
}
