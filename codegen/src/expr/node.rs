//! Expression nodes and their handles.

/// Handle to a node in a [`super::Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

impl Id {
    /// Index into the graph's node vector.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An input variable, numbered by the caller (symdyn numbers q as 0..n, q̇ as n..2n, τ as 2n..3n).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(pub u32);

/// One operation. Constants are stored by their bit pattern so that nodes can be hashed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant (`f64::to_bits`, with −0 normalized to +0).
    Const(u64),
    /// An input variable.
    Var(Var),
    /// `a + b`, operands in canonical order.
    Add(Id, Id),
    /// `a − b`.
    Sub(Id, Id),
    /// `a · b`, a constant operand first, otherwise canonical order.
    Mul(Id, Id),
    /// `a / b`.
    Div(Id, Id),
    /// `−a`.
    Neg(Id),
    /// `sin a`.
    Sin(Id),
    /// `cos a`.
    Cos(Id),
    /// `sign a`, with sign(0) = 0 (joint friction).
    Sign(Id),
    /// `tanh a` (smooth joint friction).
    Tanh(Id),
}

impl Node {
    /// The node's operands.
    pub fn operands(self) -> impl Iterator<Item = Id> {
        let (a, b) = match self {
            Node::Const(_) | Node::Var(_) => (None, None),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                (Some(a), Some(b))
            }
            Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sign(a) | Node::Tanh(a) => {
                (Some(a), None)
            }
        };
        a.into_iter().chain(b)
    }

    /// The constant value, if this is a constant.
    pub fn constant(&self) -> Option<f64> {
        match *self {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }
}
