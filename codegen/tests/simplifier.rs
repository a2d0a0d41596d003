//! The simplifying constructors of the expression graph are sound: random expression trees
//! evaluated directly in floating point agree with the same trees built through the graph
//! (constant folding, identities, like-term collection, sin² + cos² = 1, hash-consing) and
//! evaluated by its interpreter, and symbolic derivatives agree with central differences.

use proptest::prelude::*;
use symdyn_codegen::expr::{Derivatives, Graph, Id, Var};

/// An expression over three variables, evaluated without any simplification.
#[derive(Debug, Clone)]
enum Tree {
    Var(u32),
    Const(f64),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    /// a / (1 + b²): a division that is never by zero.
    Div(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
}

impl Tree {
    fn eval(&self, x: &[f64]) -> f64 {
        match self {
            Tree::Var(i) => x[*i as usize],
            Tree::Const(c) => *c,
            Tree::Add(a, b) => a.eval(x) + b.eval(x),
            Tree::Sub(a, b) => a.eval(x) - b.eval(x),
            Tree::Mul(a, b) => a.eval(x) * b.eval(x),
            Tree::Div(a, b) => a.eval(x) / (1.0 + b.eval(x) * b.eval(x)),
            Tree::Neg(a) => -a.eval(x),
            Tree::Sin(a) => a.eval(x).sin(),
            Tree::Cos(a) => a.eval(x).cos(),
        }
    }

    /// The sum of the magnitudes of every term: the scale rounding errors are relative to.
    fn scale(&self, x: &[f64]) -> f64 {
        match self {
            Tree::Var(_) | Tree::Const(_) => self.eval(x).abs(),
            Tree::Add(a, b) | Tree::Sub(a, b) => a.scale(x) + b.scale(x),
            Tree::Mul(a, b) => a.scale(x) * b.scale(x),
            Tree::Div(a, b) => a.scale(x) * (1.0 + b.scale(x) * b.scale(x)),
            Tree::Neg(a) => a.scale(x),
            Tree::Sin(_) | Tree::Cos(_) => 1.0,
        }
    }

    fn build(&self, g: &mut Graph) -> Id {
        match self {
            Tree::Var(i) => g.var(Var(*i)),
            Tree::Const(c) => g.c(*c),
            Tree::Add(a, b) => {
                let (a, b) = (a.build(g), b.build(g));
                g.add(a, b)
            }
            Tree::Sub(a, b) => {
                let (a, b) = (a.build(g), b.build(g));
                g.sub(a, b)
            }
            Tree::Mul(a, b) => {
                let (a, b) = (a.build(g), b.build(g));
                g.mul(a, b)
            }
            Tree::Div(a, b) => {
                let (a, b) = (a.build(g), b.build(g));
                let one = g.one();
                let b2 = g.mul(b, b);
                let den = g.add(one, b2);
                g.div(a, den)
            }
            Tree::Neg(a) => {
                let a = a.build(g);
                g.neg(a)
            }
            Tree::Sin(a) => {
                let a = a.build(g);
                g.sin(a)
            }
            Tree::Cos(a) => {
                let a = a.build(g);
                g.cos(a)
            }
        }
    }
}

fn tree() -> impl Strategy<Value = Tree> {
    // Constants include the ones the simplifier treats specially.
    let leaf = prop_oneof![
        (0u32..3).prop_map(Tree::Var),
        prop_oneof![
            Just(0.0),
            Just(1.0),
            Just(-1.0),
            Just(2.0),
            Just(0.5),
            -3.0..3.0f64
        ]
        .prop_map(Tree::Const),
    ];
    leaf.prop_recursive(6, 48, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Add(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Sub(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Mul(a.into(), b.into())),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Div(a.into(), b.into())),
            inner.clone().prop_map(|a| Tree::Neg(a.into())),
            inner.clone().prop_map(|a| Tree::Sin(a.into())),
            inner.prop_map(|a| Tree::Cos(a.into())),
        ]
    })
}

/// sin²u + cos²u with a shared coefficient, the identity the simplifier folds.
fn pythagoras() -> impl Strategy<Value = Tree> {
    (tree(), -3.0..3.0f64).prop_map(|(u, k)| {
        let sq = |t: Tree| Tree::Mul(t.clone().into(), t.into());
        let s = sq(Tree::Sin(u.clone().into()));
        let c = sq(Tree::Cos(u.into()));
        Tree::Add(
            Tree::Mul(Tree::Const(k).into(), s.into()).into(),
            Tree::Mul(Tree::Const(k).into(), c.into()).into(),
        )
    })
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    [-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64]
}

fn agree(t: &Tree, x: &[f64; 3]) -> Result<(), TestCaseError> {
    let mut g = Graph::new();
    let id = t.build(&mut g);
    let got = g.eval(&[id], x)[0];
    let want = t.eval(x);
    let tol = 1e-12 * (1.0 + t.scale(x));
    prop_assert!(
        (got - want).abs() <= tol,
        "graph {got} vs direct {want} (tol {tol:e}) for {t:?} at {x:?}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn simplified_graphs_evaluate_like_the_expressions(t in tree(), x in point()) {
        agree(&t, &x)?;
    }

    #[test]
    fn the_pythagorean_fold_is_exact(t in pythagoras(), x in point()) {
        agree(&t, &x)?;
    }

    #[test]
    fn symbolic_partials_match_central_differences(t in tree(), x in point(), v in 0u32..3) {
        let mut g = Graph::new();
        let id = t.build(&mut g);
        let mut d = Derivatives::partial(&mut g, Var(v));
        let did = d.of(&mut g, id);
        let got = g.eval(&[did], &x)[0];
        let h = 1e-6;
        let (mut xp, mut xm) = (x, x);
        xp[v as usize] += h;
        xm[v as usize] -= h;
        let fd = (t.eval(&xp) - t.eval(&xm)) / (2.0 * h);
        // Central differences: O(h²) truncation, O(ε·scale/h) rounding.
        let tol = 1e-5 * (1.0 + t.scale(&x)).powi(2);
        prop_assert!((got - fd).abs() <= tol, "d/dx{v}: {got} vs {fd} for {t:?} at {x:?}");
    }
}
