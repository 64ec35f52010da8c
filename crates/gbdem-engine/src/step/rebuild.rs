//! Stage 3, detection: rebuild the neighbour list when anything has moved more than half the
//! skin since the last build ([`crate::detection`]), keeping the contact history.

use crate::world::World;

impl World {
    pub(super) fn needs_rebuild(&self) -> bool {
        let half = 0.5 * self.params.skin;
        self.max_displacement + self.radius_growth > half
            || self.walls.iter().any(|w| w.moved_since_rebuild > half)
    }

    /// Rebuild the neighbour list now (contact history is kept).
    pub fn rebuild(&mut self) {
        let p = &self.particles;
        let skin = self.params.skin;
        let pairs = crate::detection::neighbors::ball_pairs(&p.pos, &p.radius, skin);
        let wall_pairs =
            crate::detection::neighbors::wall_pairs(&p.pos, &p.radius, &self.walls, skin);
        self.contacts.merge_pairs(pairs);
        self.contacts.merge_walls(&wall_pairs);
        self.contacts.rebuild_index(p.len());
        self.contacts.reference_pos.clone_from(&p.pos);
        self.contacts.rebuilds += 1;
        self.max_displacement = 0.0;
        self.radius_growth = 0.0;
        for w in &mut self.walls {
            w.moved_since_rebuild = 0.0;
        }
    }
}
