//! Every order condition of the tableaux, from the special Nyström trees.
//!
//! For `q'' = f(q)` the conditions are indexed by the special Nyström trees
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.14): a fat root, fat
//! vertices whose children are meagre, and meagre vertices that are leaves or
//! have one fat child. With `Φ_i` the elementary weight (a meagre leaf gives
//! `c_i`, a meagre vertex over the fat subtree `u` gives `Σ_j ā_ij Φ_j(u)`)
//! and `γ` the density (the product over vertices of their subtree sizes), a
//! method is of order `p` when `Σ b_i Φ_i(t) = 1/γ(t)` for `|t| <= p` and
//! `Σ b̄_i Φ_i(t) = 1/((|t| + 1) γ(t))` for `|t| <= p - 1`.

use rkn::tableau::{DEP_RKN64, DOPRI54, RKN4, Tableau};

#[derive(Debug, Clone)]
struct Fat(Vec<Option<Fat>>);

impl Fat {
    fn size(&self) -> usize {
        1 + self
            .0
            .iter()
            .map(|m| 1 + m.as_ref().map_or(0, Fat::size))
            .sum::<usize>()
    }
    fn density(&self) -> f64 {
        let children: f64 = self
            .0
            .iter()
            .map(|m| match m {
                None => 1.0,
                Some(u) => (1 + u.size()) as f64 * u.density(),
            })
            .product();
        self.size() as f64 * children
    }
    fn weights<const S: usize>(&self, t: &Tableau<S>) -> [f64; S] {
        let mut phi = [1.0; S];
        for m in &self.0 {
            match m {
                None => (0..S).for_each(|i| phi[i] *= t.c[i]),
                Some(u) => {
                    let inner = u.weights(t);
                    for (phi_i, row) in phi.iter_mut().zip(&t.a_bar) {
                        *phi_i *= row.iter().zip(&inner).map(|(a, u)| a * u).sum::<f64>();
                    }
                }
            }
        }
        phi
    }
}

/// Every special Nyström tree with `size` vertices (with repeats, which only
/// repeat a condition).
fn trees(size: usize) -> Vec<Fat> {
    if size == 1 {
        return vec![Fat(Vec::new())];
    }
    let mut out = Vec::new();
    // The first meagre child takes `first` vertices, the rest of the root the remainder.
    for first in 1..size {
        let firsts: Vec<Option<Fat>> = if first == 1 {
            vec![None]
        } else {
            trees(first - 1).into_iter().map(Some).collect()
        };
        for rest in trees(size - first) {
            for f in &firsts {
                let mut children = vec![f.clone()];
                children.extend(rest.0.iter().cloned());
                out.push(Fat(children));
            }
        }
    }
    out
}

/// The largest violation of the conditions up to `order` for weights `(b̄, b)`.
fn worst<const S: usize>(t: &Tableau<S>, b_bar: &[f64; S], b: &[f64; S], order: usize) -> f64 {
    let mut worst = 0.0_f64;
    for size in 1..=order {
        for tree in trees(size) {
            let phi = tree.weights(t);
            let gamma = tree.density();
            let velocity: f64 = (0..S).map(|i| b[i] * phi[i]).sum();
            worst = worst.max((velocity - 1.0 / gamma).abs());
            if size < order {
                let position: f64 = (0..S).map(|i| b_bar[i] * phi[i]).sum();
                worst = worst.max((position - 1.0 / ((size + 1) as f64 * gamma)).abs());
            }
        }
    }
    worst
}

#[test]
fn rkn4_meets_the_conditions_of_order_four() {
    assert!(worst(&RKN4, &RKN4.b_bar, &RKN4.b, 4) <= 1e-15);
    assert!(
        worst(&RKN4, &RKN4.b_bar, &RKN4.b, 5) > 1e-4,
        "RKN4 is not of order five"
    );
}

#[test]
fn rkn64_meets_the_conditions_of_orders_six_and_four() {
    let t = &DEP_RKN64;
    assert!(
        worst(t, &t.b_bar, &t.b, 6) <= 1e-14,
        "{:e}",
        worst(t, &t.b_bar, &t.b, 6)
    );
    assert!(
        worst(t, &t.b_bar_hat, &t.b_hat, 4) <= 1e-14,
        "{:e}",
        worst(t, &t.b_bar_hat, &t.b_hat, 4)
    );
    assert!(
        worst(t, &t.b_bar_hat, &t.b_hat, 5) > 1e-5,
        "the embedded solution is of order four only"
    );
    assert!(
        worst(t, &t.b_bar, &t.b, 7) > 1e-6,
        "the main solution is of order six only"
    );
}

/// The simplifying assumption `Σ_j ā_ij = c_i²/2` and first-same-as-last.
#[test]
fn rows_and_fsal_are_consistent() {
    for (c, row) in DEP_RKN64.c.iter().zip(DEP_RKN64.a_bar) {
        assert!((row.iter().sum::<f64>() - c * c / 2.0).abs() <= 1e-15);
    }
    assert_eq!(DEP_RKN64.a_bar[5], DEP_RKN64.b_bar);
    assert_eq!(DEP_RKN64.c[5], 1.0);
    // The generator reaches every size, with the right number of vertices.
    for size in 1..=6 {
        assert!(trees(size).iter().all(|t| t.size() == size) && !trees(size).is_empty());
    }
}

/// Dormand-Prince in Nyström form meets the Nyström conditions of order
/// five (and its embedded solution those of four), since the Runge-Kutta
/// method it is written from has those orders; its last rows are `b̄` and
/// `b`, so it is first same as last with velocities too.
#[test]
fn dopri54_meets_the_conditions_of_orders_five_and_four() {
    let t = &DOPRI54;
    assert!(
        worst(t, &t.b_bar, &t.b, 5) <= 1e-14,
        "{:e}",
        worst(t, &t.b_bar, &t.b, 5)
    );
    assert!(
        worst(t, &t.b_bar_hat, &t.b_hat, 4) <= 1e-14,
        "{:e}",
        worst(t, &t.b_bar_hat, &t.b_hat, 4)
    );
    assert!(worst(t, &t.b_bar, &t.b, 6) > 1e-6, "order five only");
    assert!(
        worst(t, &t.b_bar_hat, &t.b_hat, 5) > 1e-6,
        "order four only"
    );
    assert_eq!(t.a_bar[6], t.b_bar);
    assert_eq!(t.a.unwrap()[6], t.b);
    for (c, row) in t.c.iter().zip(t.a.unwrap()) {
        assert!((row.iter().sum::<f64>() - c).abs() <= 1e-15);
    }
}
