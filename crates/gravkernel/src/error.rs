//! The one error type of gravkernel.

/// Everything that can go wrong in gravkernel. Every variant names the offending input so that a
/// user (or the Python layer, which turns each variant into its own subclass of
/// `gravpy.errors.GravpyError`, a `ValueError`) can fix it. More variants may be added, so a
/// `match` needs a wildcard arm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A number outside its allowed range (this includes NaN and infinity).
    #[error("{field} = {} is not allowed: it must be {allowed}", Shown(*.value))]
    OutOfRange {
        /// Dotted name of the field, e.g. `bars[0].mass`.
        field: String,
        /// The value that was given.
        value: f64,
        /// Human-readable allowed range, e.g. `finite and > 0 kg`.
        allowed: String,
    },
    /// A required value that was not given.
    #[error("{field} is missing: it must be {requirement}")]
    Missing {
        /// Dotted name of the field, e.g. `correlation_time`.
        field: String,
        /// What must be given, e.g. `given for this noise, > 0 s`.
        requirement: String,
    },
    /// A value that is not allowed for a reason other than its numeric range: a name that is
    /// not in a list, samples out of order.
    #[error("{field} is not allowed: {reason}")]
    Invalid {
        /// Dotted name of the field, e.g. `noise`.
        field: String,
        /// Why, and what is allowed.
        reason: String,
    },
    /// A transmitter body whose swept volume would intersect the detector (or another body).
    #[error(
        "{body} would hit {other} at d0 = {d0} m (clearance {clearance:.6} m over a full turn); \
         d0 must be greater than {min_d0:.6} m{below}",
        below = clear_below_text(*clear_below)
    )]
    Collision {
        /// Which body, e.g. `bars[0]`.
        body: String,
        /// What it would hit, e.g. `the detector`.
        other: String,
        /// The distance that was asked for, m.
        d0: f64,
        /// Smallest gap over a full turn (negative: overlap), m.
        clearance: f64,
        /// Smallest distance d0 that keeps the body clear, m.
        min_d0: f64,
        /// Largest d0 below the collision at which the body is clear on the other side of the
        /// detector (a body offset along -y by more than its reach), m; 0 when there is none.
        clear_below: f64,
    },
    /// Two transmitter bodies whose swept volumes overlap.
    #[error(
        "{body} and {other} would collide: their swept volumes overlap by {overlap:.6} m; \
         move them apart along x (or in z)", overlap = -gap
    )]
    BodiesOverlap {
        /// The first body, e.g. `bars[0]`.
        body: String,
        /// The second body.
        other: String,
        /// Gap between the swept volumes (negative: overlap), m.
        gap: f64,
    },
    /// A configuration name that cannot be parsed for this setup.
    #[error("unknown configuration '{name}': {reason}")]
    UnknownConfiguration {
        /// The name that was given.
        name: String,
        /// Why it was rejected and what is allowed.
        reason: String,
    },
    /// A detector mode name that is not known.
    #[error(
        "unknown mode '{0}': use bending1, bending2, bending3, translation, rotation, or sampled values"
    )]
    UnknownMode(String),
    /// A setup file that cannot be read as the gravpy schema.
    #[error("setup file: {0}")]
    SetupFile(String),
    /// A request so large that it would exhaust memory or run for hours.
    #[error("{what} is too large: {estimate}; the limit is {limit}")]
    TooLarge {
        /// What is too large, e.g. `resolution`.
        what: String,
        /// Estimated size.
        estimate: String,
        /// The limit.
        limit: String,
    },
    /// A field point where the field is infinite: on a point mass (or on a thin rod's axis
    /// inside it).
    #[error(
        "the field at points[{index}] = {point:?} m is not finite: the point lies on a point \
         mass (or on the rod's axis inside it)"
    )]
    SingularFieldPoint {
        /// Index of the point.
        index: usize,
        /// The point, m.
        point: [f64; 3],
    },
    /// A computation that produced NaN or infinity (never returned silently).
    #[error("numerical failure: {0}")]
    NonFinite(String),
    /// A failure inside gravkernel that no input should cause (please report it).
    #[error("internal error in gravkernel (please report): {0}")]
    Internal(String),
    /// The caller asked to stop (e.g. Ctrl-C) between chunks of work.
    #[error("interrupted")]
    Interrupted,
}

/// Result alias used throughout gravkernel.
pub type Result<T> = std::result::Result<T, Error>;

/// An [`Error::OutOfRange`] for `field`.
pub(crate) fn out_of_range(field: &str, value: f64, allowed: impl Into<String>) -> Error {
    Error::OutOfRange {
        field: field.to_string(),
        value,
        allowed: allowed.into(),
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn check_positive(field: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!("finite and > 0 {unit}").trim_end().to_string(),
        })
    }
}

/// The alternative a collision offers below it, if any.
fn clear_below_text(clear_below: f64) -> String {
    if clear_below > 0.0 {
        format!(" or less than {clear_below:.6} m (the body then passes on the other side)")
    } else {
        String::new()
    }
}

/// Checks that `value` is finite.
pub(crate) fn check_finite(field: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!("finite ({unit})"),
        })
    }
}

/// Checks that an integer count lies in `lo..=hi`.
pub(crate) fn check_count(field: &str, value: usize, lo: usize, hi: usize) -> Result<()> {
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field: field.to_string(),
            value: value as f64,
            allowed: format!("an integer from {lo} to {hi}"),
        })
    }
}

/// A value as an error message shows it: as Rust prints it, except that a magnitude of 1e16
/// or more is in exponent form (`1e300`, not three hundred digits).
struct Shown(f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0.is_finite() && self.0.abs() >= 1e16 {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Error;

    #[test]
    fn a_huge_value_is_shown_in_exponent_form_and_others_as_given() {
        let e = |value: f64| {
            Error::OutOfRange {
                field: "d0".into(),
                value,
                allowed: "at most 1e7 m".into(),
            }
            .to_string()
        };
        assert_eq!(
            e(1e300),
            "d0 = 1e300 is not allowed: it must be at most 1e7 m"
        );
        assert_eq!(e(0.3), "d0 = 0.3 is not allowed: it must be at most 1e7 m");
        assert_eq!(
            e(f64::NAN),
            "d0 = NaN is not allowed: it must be at most 1e7 m"
        );
        assert_eq!(
            e(-2e20),
            "d0 = -2e20 is not allowed: it must be at most 1e7 m"
        );
    }
}
