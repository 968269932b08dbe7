//! Positions, radii and speeds of the particles in f32, a world's view for recorders.

use super::world::DemWorld;

/// Positions, radii and speeds of all particles in f32, for recorders (SI units).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleSnapshot {
    /// Centre positions, m (world frame).
    pub positions_m: Vec<[f32; 3]>,
    /// Radii, m.
    pub radii_m: Vec<f32>,
    /// Speeds |v|, m/s.
    pub speeds_m_s: Vec<f32>,
}

impl DemWorld {
    /// Positions (m), radii (m) and speeds (m/s) of every particle, in f32 for recorders,
    /// written into `out` (its buffers are reused, so a recorder allocates once).
    pub fn snapshot_into(&self, out: &mut ParticleSnapshot) {
        let p = &self.particles;
        out.positions_m.clear();
        out.radii_m.clear();
        out.speeds_m_s.clear();
        out.positions_m
            .extend(p.pos.iter().map(|q| [q.x as f32, q.y as f32, q.z as f32]));
        out.radii_m.extend(p.radius.iter().map(|&r| r as f32));
        out.speeds_m_s.extend(p.vel.iter().map(|v| v.norm() as f32));
    }

    /// [`Self::snapshot_into`] into fresh buffers.
    pub fn snapshot(&self) -> ParticleSnapshot {
        let mut s = ParticleSnapshot::default();
        self.snapshot_into(&mut s);
        s
    }
}
