//! The force kernel: Newton's law between point masses and detector nodes, projected on a mode.
//!
//! For sources (r_e, m_e) and detector nodes (r_n, p_n) it returns
//! S = sum_n sum_e m_e p_n . (r_e - r_n) / |r_e - r_n|^3, so that the modal force is G S
//! (paper Eq. 1 and App. B; docs/design.md#newtonian-force). Memory is O(nodes + sources): there is no
//! nodes x sources temporary. The summation order is fixed by the code, never by the number
//! of threads, so results are bitwise reproducible on a given machine and code path.
//!
//! Three code paths compute the same sum, chosen at run time from the CPU's features (the
//! shipped build targets baseline x86-64, so a wheel runs anywhere):
//! - `Avx512`: 8 lanes, r^-3 from the `vrsqrt14pd` estimate refined by a short series
//!   (relative error a few 1e-16, far below the 1e-14 the results need);
//! - `Avx2`: 4 lanes x 2, exact `vsqrtpd` and `vdivpd` with FMA;
//! - `Portable`: the same chunked loop in plain Rust, exact sqrt and division.
//!
//! `GRAVKERNEL_KERNEL=portable|avx2|avx512` forces a path (for tests and comparisons).
//!
//! The Yukawa interaction (docs/design.md#yukawa-interaction) has its own loops on every path,
//! the Newton factor 1/r^3 times newton + alpha (1 + r/lambda) e^(-r/lambda), chosen once per
//! call ([`modal_sum_under`]) so that the Newton loops stay as they are.
//!
//! Files: `packed` (the padded node layout the loops read), `portable` (the plain-Rust loop,
//! the reference double loop and the field of a cloud), `x86` (the SIMD loops: with
//! `x86_field`, `x86_yukawa` and `x86_field_yukawa`, the only modules of the crate allowed
//! `unsafe` code), `yukawa` (the Yukawa
//! parameters and its portable loops), `exp` (the exponential the Yukawa loops evaluate) and
//! `dispatch` (which path runs).
//!
//! Depends on the geometry (point clouds) and the detector (nodes) only.

mod dispatch;
mod exp;
mod generalised;
mod packed;
mod portable;
#[cfg(target_arch = "x86_64")]
mod x86;
#[cfg(target_arch = "x86_64")]
mod x86_field;
#[cfg(target_arch = "x86_64")]
mod x86_field_yukawa;
#[cfg(target_arch = "x86_64")]
mod x86_yukawa;
mod yukawa;

pub use dispatch::{
    exp_neg_with, modal_sum, modal_sum_under, modal_sum_with, modal_sum_yukawa,
    modal_sum_yukawa_with, KernelPath,
};
pub use exp::{exp_neg, EXP_UNDERFLOW, EXP_ZERO};
pub use generalised::{generalised_magnitudes, generalised_sums, generalised_sums_with};
pub use packed::{PackedNodes, LANES};
pub use portable::{field_and_nearest_over_g, field_over_g, modal_sum_reference, term_magnitudes};
pub use yukawa::{
    field_and_nearest_over_g_yukawa, field_over_g_yukawa, modal_sum_yukawa_reference, YukawaLaw,
};

#[cfg(test)]
mod tests;
