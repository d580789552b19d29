//! Which controller a [`super::ControllerData`] was made for (Pinocchio's
//! `model.check(data)`): a fingerprint of the model and the settings.

use core::fmt::Write;

/// FNV-1a, 64 bit (Fowler, Noll, Vo; http://www.isthe.com/chongo/tech/comp/fnv/), fed with
/// formatted text.
struct Fnv(u64);

impl Write for Fnv {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for b in s.bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
        Ok(())
    }
}

/// The fingerprint of `parts` (their `Debug` text: every field, floats to the last bit).
/// Equal models and settings give equal fingerprints; computed once, by
/// [`super::Controller::new`].
pub(super) fn fingerprint(parts: &dyn core::fmt::Debug) -> u64 {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    // Writing into the hasher cannot fail.
    let _ = write!(h, "{parts:?}");
    h.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_golden_vectors() {
        // From the FNV reference test suite: "" and "a".
        assert_eq!(fingerprint(&format_args!("")), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fingerprint(&format_args!("a")), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn a_last_bit_changes_the_fingerprint() {
        let a = fingerprint(&[0.1_f64, 0.2]);
        let b = fingerprint(&[0.1_f64, f64::from_bits(0.2_f64.to_bits() + 1)]);
        assert_ne!(a, b);
        assert_eq!(a, fingerprint(&[0.1_f64, 0.2]));
    }
}
