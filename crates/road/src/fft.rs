//! The inverse discrete Fourier transform
//! `x_j = Σ_k c_k e^{2πi jk/N}`, `N` a power of two, by iterative radix-2
//! decimation in time (Cooley and Tukey, *Math. Comp.* 19 (1965) 297-301).
//!
//! The twiddles come from the `libm` crate's `sin` and `cos`, a pure-Rust
//! port of musl's, and the butterflies are plain IEEE arithmetic in a fixed
//! order, so a seed's road is the same bits on every machine and compiler
//! target, which a platform `libm` or a SIMD FFT would not promise.

/// `(re, im)` pairs, transformed in place; `len` must be a power of two.
pub fn inverse_in_place(data: &mut [(f64, f64)]) {
    let n = data.len();
    assert!(
        n.is_power_of_two(),
        "the transform's length must be a power of two"
    );
    if n < 2 {
        return;
    }
    bit_reverse(data);
    let twiddles: Vec<(f64, f64)> = (0..n / 2)
        .map(|k| {
            let angle = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            (libm::cos(angle), libm::sin(angle))
        })
        .collect();
    let mut size = 2;
    while size <= n {
        let stride = n / size;
        for start in (0..n).step_by(size) {
            for k in 0..size / 2 {
                let (wr, wi) = twiddles[k * stride];
                let (ar, ai) = data[start + k];
                let (br, bi) = data[start + k + size / 2];
                let (tr, ti) = (wr * br - wi * bi, wr * bi + wi * br);
                data[start + k] = (ar + tr, ai + ti);
                data[start + k + size / 2] = (ar - tr, ai - ti);
            }
        }
        size *= 2;
    }
}

fn bit_reverse(data: &mut [(f64, f64)]) {
    let n = data.len();
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            data.swap(i, j);
        }
    }
}
