//! A tiny deterministic generator for the joint optimizers' property tests (xorshift64*; no
//! new dependency): uniform, Gaussian (Box–Muller) draws and random rotations.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// xorshift64*.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in (0, 1].
    pub(crate) fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }
    pub(crate) fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    pub(crate) fn gauss(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
    pub(crate) fn gauss3(&mut self) -> Vector3<f64> {
        Vector3::new(self.gauss(), self.gauss(), self.gauss())
    }
    pub(crate) fn gauss33(&mut self) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.gauss3(), self.gauss3(), self.gauss3()])
    }
    pub(crate) fn rotation(&mut self) -> Matrix3<f64> {
        let q = Quaternion::new(self.gauss(), self.gauss(), self.gauss(), self.gauss());
        UnitQuaternion::from_quaternion(q)
            .to_rotation_matrix()
            .into_inner()
    }
}
