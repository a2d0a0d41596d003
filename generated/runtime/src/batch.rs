//! Batched evaluation: many states through one lane-typed copy of the generated code, with the
//! instruction set chosen at run time.
//!
//! Each robot generated with batches (`Builder::batched`) has `<f>_batch` and `<f>_batch_f32`
//! for `dynamics` (M, C, G, M⁻¹ in one array), `forward_dynamics`, `inverse_dynamics`, `bias`,
//! `gravity`, `mass_matrix`, `tool_pose_jacobian` and `base_regressor`, each taking one array
//! per state and writing one flat array per state (`<F>_LEN` values). They call
//! [`instruction_set`] once per call (a cached atomic load) and run the copy of the code
//! compiled for it:
//!
//! | [`InstructionSet`] | target features | f64 lanes | f32 lanes |
//! |---|---|---|---|
//! | `Sse2` (any x86-64, and every other architecture) | baseline | 1 (the scalar code) | 4 |
//! | `Avx2` | `avx2,fma` | 4 | 8 |
//! | `Avx512` | `avx512f` | 8 | 16 |
//!
//! The widest set the CPU has is used. The environment variable `SYMDYN_ISA` (`sse2`, `avx2` or
//! `avx512`, read once, `std` builds) or [`force_instruction_set`] choose another set the CPU
//! supports (one it does not is ignored: it would fault). Each group of states is first
//! transposed to structure-of-arrays lanes and its results back (`LaneElement`, SSE2 shuffles),
//! so results of many values per state (M, C, G, M⁻¹: 154 for Baxter) pay for the
//! transposition. The `<f>_batch_soa` and `<f>_batch_soa_f32` twins skip it: they write
//! structure-of-arrays results, value k of state s at `out[k · states + s]` (`K · states`
//! values, one contiguous run per result: what NumPy calls a `(K, states)` array), copied out of
//! the lanes as they are ([`run_soa_values`]). A batch of any
//! length works: the last, partial group of lanes is padded with copies of its first state and
//! only the real states are written back. Lanes never mix: a NaN state gives NaN only in its
//! own outputs.

use core::sync::atomic::{AtomicU8, Ordering};

pub use crate::transpose::LaneElement;

/// The instruction sets the batched code is compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum InstructionSet {
    /// SSE2: two f64 or four f32 lanes (every x86-64 CPU; the portable path elsewhere).
    Sse2,
    /// AVX2 with FMA: four f64 or eight f32 lanes.
    Avx2,
    /// AVX-512F: eight f64 or sixteen f32 lanes.
    Avx512,
}

impl InstructionSet {
    /// The name used by `SYMDYN_ISA` and reports: `sse2`, `avx2`, `avx512`.
    pub fn name(self) -> &'static str {
        match self {
            InstructionSet::Sse2 => "sse2",
            InstructionSet::Avx2 => "avx2",
            InstructionSet::Avx512 => "avx512",
        }
    }

    fn from_u8(v: u8) -> Option<InstructionSet> {
        match v {
            1 => Some(InstructionSet::Sse2),
            2 => Some(InstructionSet::Avx2),
            3 => Some(InstructionSet::Avx512),
            _ => None,
        }
    }

    fn to_u8(self) -> u8 {
        match self {
            InstructionSet::Sse2 => 1,
            InstructionSet::Avx2 => 2,
            InstructionSet::Avx512 => 3,
        }
    }
}

/// 0: not chosen yet.
static CHOSEN: AtomicU8 = AtomicU8::new(0);

/// The widest instruction set this CPU supports.
pub fn supported() -> InstructionSet {
    #[cfg(all(feature = "std", any(target_arch = "x86_64", target_arch = "x86")))]
    {
        extern crate std;
        if std::is_x86_feature_detected!("avx512f") {
            return InstructionSet::Avx512;
        }
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return InstructionSet::Avx2;
        }
    }
    #[cfg(all(not(feature = "std"), any(target_arch = "x86_64", target_arch = "x86")))]
    {
        if cfg!(target_feature = "avx512f") {
            return InstructionSet::Avx512;
        }
        if cfg!(all(target_feature = "avx2", target_feature = "fma")) {
            return InstructionSet::Avx2;
        }
    }
    InstructionSet::Sse2
}

/// The instruction set batched calls use: the widest supported ([`supported`]), or `SYMDYN_ISA`'s if it
/// names a supported one, or the one [`force_instruction_set`] chose. Decided once per process.
pub fn instruction_set() -> InstructionSet {
    if let Some(isa) = InstructionSet::from_u8(CHOSEN.load(Ordering::Relaxed)) {
        return isa;
    }
    let best = supported();
    #[cfg(feature = "std")]
    let isa = asked_instruction_set(best).unwrap_or(best);
    #[cfg(not(feature = "std"))]
    let isa = best;
    CHOSEN.store(isa.to_u8(), Ordering::Relaxed);
    isa
}

/// `SYMDYN_ISA`'s instruction set, if it names one no wider than `best`.
#[cfg(feature = "std")]
fn asked_instruction_set(best: InstructionSet) -> Option<InstructionSet> {
    extern crate std;
    let v = std::env::var("SYMDYN_ISA").ok()?;
    [
        InstructionSet::Sse2,
        InstructionSet::Avx2,
        InstructionSet::Avx512,
    ]
    .into_iter()
    .find(|i| i.name() == v.trim())
    .filter(|a| *a <= best)
}

/// Makes batched calls use `isa` from now on; refused (returns the one in use) if the CPU
/// does not support it.
pub fn force_instruction_set(isa: InstructionSet) -> InstructionSet {
    if isa <= supported() {
        CHOSEN.store(isa.to_u8(), Ordering::Relaxed);
        isa
    } else {
        instruction_set()
    }
}

/// Batch lengths that disagree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchLengthError {
    /// The argument.
    pub argument: &'static str,
    /// States in the first argument (for a structure-of-arrays result: values, `K` per state).
    pub expected: usize,
    /// States in this one (for a structure-of-arrays result: values).
    pub found: usize,
    /// Values per state of the argument as counted here: 1 for one array per state, `K` for a
    /// structure-of-arrays result.
    pub values_per_state: usize,
}

impl core::fmt::Display for BatchLengthError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.values_per_state == 1 {
            write!(
                f,
                "batch argument `{}` has {} states, expected {}",
                self.argument, self.found, self.expected
            )
        } else {
            write!(
                f,
                "batch argument `{}` has {} values, expected {} ({} per state)",
                self.argument, self.found, self.expected, self.values_per_state
            )
        }
    }
}

impl core::error::Error for BatchLengthError {}

/// Checks that every batch argument has `expected` states.
#[doc(hidden)]
pub fn check_batch(lengths: &[(&'static str, usize)]) -> Result<(), BatchLengthError> {
    let expected = lengths.first().map_or(0, |l| l.1);
    match lengths.iter().find(|l| l.1 != expected) {
        Some(&(argument, found)) => Err(BatchLengthError {
            argument,
            expected,
            found,
            values_per_state: 1,
        }),
        None => Ok(()),
    }
}

/// [`check_batch`] for an entry point with a structure-of-arrays result: the inputs agree, and
/// `out` holds `values` per state of them.
#[doc(hidden)]
pub fn check_batch_values(
    inputs: &[(&'static str, usize)],
    out: usize,
    values: usize,
) -> Result<(), BatchLengthError> {
    check_batch(inputs)?;
    let states = inputs.first().map_or(0, |l| l.1);
    // A product past usize is a length no `out` can have (saturating keeps it unequal).
    let expected = states.saturating_mul(values);
    if out == expected {
        Ok(())
    } else {
        Err(BatchLengthError {
            argument: "out",
            expected,
            found: out,
            values_per_state: values,
        })
    }
}

/// Runs the states in groups of `L` through a structure-of-arrays lane function `soa`
/// (inputs `a`, `b`, `c` transposed to `[[T; L]; N]`; `b` and `c` may be empty, for functions
/// of fewer inputs, and are then zeros), or through `scalar`
/// state by state for a group whose first input (the joint positions) has an entry that is
/// NaN or not below `limit` in magnitude (the lane `sin_cos` has no fallback). The partial last
/// group is padded with its first state. The results go to `out`, one array per state.
#[doc(hidden)]
#[inline(always)]
pub fn run_soa<T: LaneElement, const L: usize, const N: usize, const K: usize>(
    a: &[[T; N]],
    b: &[[T; N]],
    c: &[[T; N]],
    out: &mut [[T; K]],
    limit: T,
    mut soa: impl FnMut(&[[T; L]; N], &[[T; L]; N], &[[T; L]; N], &mut [[T; L]; K]),
    mut scalar: impl FnMut(&[T; N], &[T; N], &[T; N]) -> [T; K],
) {
    let zero = [T::default(); N];
    let mut lanes_in = [[[T::default(); L]; N]; 3];
    let mut lanes_out = [[T::default(); L]; K];
    let in_range = |x: &[[T; N]]| x.iter().flatten().all(|&v| v < limit && v > -limit);
    let (full, _) = out.as_chunks_mut::<L>();
    let (a_full, b_full, c_full) = (
        a.as_chunks::<L>().0,
        b.as_chunks::<L>().0,
        c.as_chunks::<L>().0,
    );
    for (g, rows) in full.iter_mut().enumerate() {
        if !in_range(&a_full[g]) {
            for (i, o) in rows.iter_mut().enumerate() {
                let s = g * L + i;
                *o = scalar(&a[s], b.get(s).unwrap_or(&zero), c.get(s).unwrap_or(&zero));
            }
            continue;
        }
        T::transpose(&a_full[g], &mut lanes_in[0]);
        for (x, to) in [(b_full, 1), (c_full, 2)] {
            if let Some(rows) = x.get(g) {
                T::transpose(rows, &mut lanes_in[to]);
            }
        }
        let [la, lb, lc] = &lanes_in;
        soa(la, lb, lc, &mut lanes_out);
        T::transpose(&lanes_out, rows);
    }
    let start = a.len() / L * L;
    if start == a.len() {
        return;
    }
    if !in_range(&a[start..]) {
        for i in start..a.len() {
            out[i] = scalar(&a[i], b.get(i).unwrap_or(&zero), c.get(i).unwrap_or(&zero));
        }
        return;
    }
    for (x, to) in [(a, 0), (b, 1), (c, 2)] {
        gather_padded(x, start, &mut lanes_in[to]);
    }
    let [la, lb, lc] = &lanes_in;
    soa(la, lb, lc, &mut lanes_out);
    scatter_partial(&lanes_out, &mut out[start..]);
}

/// [`run_soa`] with the results in structure-of-arrays layout: value k of state s at
/// `out[k · states + s]` (`out` holds `K · a.len()` values). A full group's results are copied
/// out of the lanes as they are, one contiguous run of `L` values per result, so this layout
/// skips the transposition that [`run_soa`] pays. The loop is [`run_soa`]'s with the other
/// writes (a shared loop over a result sink measured 30 % slower for both layouts).
#[doc(hidden)]
#[inline(always)]
pub fn run_soa_values<T: LaneElement, const L: usize, const N: usize, const K: usize>(
    a: &[[T; N]],
    b: &[[T; N]],
    c: &[[T; N]],
    out: &mut [T],
    limit: T,
    mut soa: impl FnMut(&[[T; L]; N], &[[T; L]; N], &[[T; L]; N], &mut [[T; L]; K]),
    mut scalar: impl FnMut(&[T; N], &[T; N], &[T; N]) -> [T; K],
) {
    let states = a.len();
    let zero = [T::default(); N];
    let mut lanes_in = [[[T::default(); L]; N]; 3];
    let mut lanes_out = [[T::default(); L]; K];
    let in_range = |x: &[[T; N]]| x.iter().flatten().all(|&v| v < limit && v > -limit);
    let (a_full, b_full, c_full) = (
        a.as_chunks::<L>().0,
        b.as_chunks::<L>().0,
        c.as_chunks::<L>().0,
    );
    for (g, group) in a_full.iter().enumerate() {
        if !in_range(group) {
            for (s, qs) in (g * L..).zip(group) {
                let r = scalar(qs, b.get(s).unwrap_or(&zero), c.get(s).unwrap_or(&zero));
                scatter_values(out, states, s, r);
            }
            continue;
        }
        T::transpose(group, &mut lanes_in[0]);
        for (x, to) in [(b_full, 1), (c_full, 2)] {
            if let Some(rows) = x.get(g) {
                T::transpose(rows, &mut lanes_in[to]);
            }
        }
        let [la, lb, lc] = &lanes_in;
        soa(la, lb, lc, &mut lanes_out);
        // A fixed-size copy per result (a slice copy of run-time length would call memcpy).
        for (k, lane) in lanes_out.iter().enumerate() {
            let at = k * states + g * L;
            let run: &mut [T; L] = (&mut out[at..at + L]).try_into().expect("L values");
            *run = *lane;
        }
    }
    let start = states / L * L;
    if start == states {
        return;
    }
    if !in_range(&a[start..]) {
        for (s, qs) in (start..).zip(&a[start..]) {
            let r = scalar(qs, b.get(s).unwrap_or(&zero), c.get(s).unwrap_or(&zero));
            scatter_values(out, states, s, r);
        }
        return;
    }
    for (x, to) in [(a, 0), (b, 1), (c, 2)] {
        gather_padded(x, start, &mut lanes_in[to]);
    }
    let [la, lb, lc] = &lanes_in;
    soa(la, lb, lc, &mut lanes_out);
    for (k, lane) in lanes_out.iter().enumerate() {
        let at = k * states + start;
        out[at..at + (states - start)].copy_from_slice(&lane[..states - start]);
    }
}

/// Writes one state's results `r` in the structure-of-arrays layout of [`run_soa_values`]:
/// the scalar path of an entry point that has no lanes.
#[doc(hidden)]
#[inline(always)]
pub fn scatter_values<T: Copy, const K: usize>(out: &mut [T], states: usize, s: usize, r: [T; K]) {
    for (k, v) in r.into_iter().enumerate() {
        out[k * states + s] = v;
    }
}

/// The lanes of the partial last group, from the states from `start` on, padded with the first
/// of them (nothing if `x` is empty). Not inlined, like [`scatter_partial`]: it runs once per
/// batch, and inlined into AVX-512 code its strided loads become slow `vgather`s.
#[inline(never)]
fn gather_padded<T: Copy, const L: usize, const N: usize>(
    x: &[[T; N]],
    start: usize,
    to: &mut [[T; L]; N],
) {
    let Some(first) = x.get(start) else {
        return;
    };
    for (j, lanes) in to.iter_mut().enumerate() {
        for (lane, v) in lanes.iter_mut().enumerate() {
            *v = x.get(start + lane).unwrap_or(first)[j];
        }
    }
}

/// Writes the first `rows.len()` lanes of `lanes` to `rows` (the partial last group).
#[inline(never)]
fn scatter_partial<T: Copy, const L: usize, const K: usize>(
    lanes: &[[T; L]; K],
    rows: &mut [[T; K]],
) {
    for (lane, row) in rows.iter_mut().enumerate().take(L) {
        for (k, v) in row.iter_mut().enumerate() {
            *v = lanes[k][lane];
        }
    }
}
