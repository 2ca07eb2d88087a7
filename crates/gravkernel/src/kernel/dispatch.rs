//! Which code path computes the modal sum: the fastest this CPU supports, or the one
//! `GRAVKERNEL_KERNEL` names.

use super::packed::{PackedNodes, Sources, LANES};
use super::portable::portable_sum;
use super::yukawa::{portable_sum_yukawa, YukawaLaw};
use crate::geometry::PointCloud;
use std::sync::OnceLock;

/// A kernel implementation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelPath {
    /// Plain Rust, exact sqrt and division.
    Portable,
    /// AVX2 + FMA, exact sqrt and division.
    Avx2,
    /// AVX-512F, refined reciprocal square root.
    Avx512,
}

impl KernelPath {
    /// The name used by `GRAVKERNEL_KERNEL`.
    pub fn name(self) -> &'static str {
        match self {
            KernelPath::Portable => "portable",
            KernelPath::Avx2 => "avx2",
            KernelPath::Avx512 => "avx512",
        }
    }

    /// True when this CPU can run the path.
    pub fn is_supported(self) -> bool {
        match self {
            KernelPath::Portable => true,
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The fastest path this CPU supports, unless `GRAVKERNEL_KERNEL` names a supported one.
    pub fn active() -> KernelPath {
        static ACTIVE: OnceLock<KernelPath> = OnceLock::new();
        *ACTIVE.get_or_init(|| {
            let forced = std::env::var("GRAVKERNEL_KERNEL").ok();
            let all = [KernelPath::Avx512, KernelPath::Avx2, KernelPath::Portable];
            if let Some(name) = forced {
                if let Some(p) = all.iter().find(|p| p.name() == name && p.is_supported()) {
                    return *p;
                }
            }
            all.into_iter()
                .find(|p| p.is_supported())
                .unwrap_or(KernelPath::Portable)
        })
    }
}

/// The projected sum S over all pairs, on the fastest supported path.
pub fn modal_sum(nodes: &PackedNodes, sources: &PointCloud) -> f64 {
    modal_sum_with(KernelPath::active(), nodes, sources)
}

/// The projected sum S on a chosen path; an unsupported path falls back to `Portable`.
pub fn modal_sum_with(path: KernelPath, nodes: &PackedNodes, sources: &PointCloud) -> f64 {
    let src = Sources::new(sources);
    let fast = match path {
        #[cfg(target_arch = "x86_64")]
        KernelPath::Avx512 => super::x86::avx512(nodes, &src),
        #[cfg(target_arch = "x86_64")]
        KernelPath::Avx2 => super::x86::avx2(nodes, &src),
        _ => None,
    };
    fast.unwrap_or_else(|| portable_sum(nodes, &src))
}

/// The Yukawa sum (docs/design.md#yukawa-interaction) on the fastest supported path: a
/// separate loop from [`modal_sum`], chosen once per call, so the Newton loop is untouched.
pub fn modal_sum_yukawa(nodes: &PackedNodes, sources: &PointCloud, law: YukawaLaw) -> f64 {
    modal_sum_yukawa_with(KernelPath::active(), nodes, sources, law)
}

/// The Yukawa sum on a chosen path; an unsupported path falls back to `Portable`.
pub fn modal_sum_yukawa_with(
    path: KernelPath,
    nodes: &PackedNodes,
    sources: &PointCloud,
    law: YukawaLaw,
) -> f64 {
    let src = Sources::new(sources);
    let fast = match path {
        #[cfg(target_arch = "x86_64")]
        KernelPath::Avx512 => super::x86_yukawa::avx512_yukawa(nodes, &src, law),
        #[cfg(target_arch = "x86_64")]
        KernelPath::Avx2 => super::x86_yukawa::avx2_yukawa(nodes, &src, law),
        _ => None,
    };
    fast.unwrap_or_else(|| portable_sum_yukawa(nodes, &src, law))
}

/// The modal sum under `law`: Newton's loop when it is `None`, the Yukawa loop otherwise.
pub fn modal_sum_under(nodes: &PackedNodes, sources: &PointCloud, law: Option<YukawaLaw>) -> f64 {
    match law {
        None => modal_sum(nodes, sources),
        Some(law) => modal_sum_yukawa(nodes, sources, law),
    }
}

/// e^(-x) on each of `x` through `path`'s vector exponential (the portable one where the
/// path is the portable one or unsupported), for tests of its accuracy.
pub fn exp_neg_with(path: KernelPath, x: [f64; LANES]) -> [f64; LANES] {
    #[cfg(target_arch = "x86_64")]
    match path {
        KernelPath::Avx512 => {
            if let Some(v) = super::x86_yukawa::exp_neg_lanes_avx512(x) {
                return v;
            }
        }
        KernelPath::Avx2 => {
            let (lo, hi) = (
                super::x86_yukawa::exp_neg_lanes_avx2([x[0], x[1], x[2], x[3]]),
                super::x86_yukawa::exp_neg_lanes_avx2([x[4], x[5], x[6], x[7]]),
            );
            if let (Some(lo), Some(hi)) = (lo, hi) {
                return [lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]];
            }
        }
        KernelPath::Portable => {}
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = path;
    x.map(super::exp::exp_neg)
}
