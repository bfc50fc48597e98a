//! The data layout of the parallel parts, and the energy account.

/// Nodes per parallel task in the node update (fixed).
pub const CHUNK: usize = 2048;

/// Tets per part (about; fixed, so results do not depend on threads).
/// Larger parts leave fewer elements crossing parts (10.6 % of the
/// cohesive elements on Case 4 at 1024), which go through slots.
pub const PART_TETS: usize = 1024;

/// Models with fewer parts run on one thread: below it the cost of
/// waking the pool exceeds the work.
pub const PARALLEL_PARTS: usize = 3;

/// A contiguous range of tets and the nodes they own, with the cohesive
/// elements that touch only those nodes and the crossing elements it
/// computes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    /// Tets.
    pub tets: std::ops::Range<usize>,
    /// Nodes owned.
    pub nodes: std::ops::Range<usize>,
    /// Cohesive elements on its own nodes only (model order).
    pub cohesive: std::ops::Range<usize>,
    /// Its tets that use nodes of other parts (indices into `Model::cross_tets`).
    pub cross_tets: std::ops::Range<usize>,
    /// Cohesive elements crossing parts whose lowest part it is (model order).
    pub cross_cohesive: std::ops::Range<usize>,
    /// Slots of its crossing elements in `Model::slots`: 4 per tet, then 6
    /// per cohesive element.
    pub slots: std::ops::Range<usize>,
    /// Its entries of `Model::gather`.
    pub gather: std::ops::Range<usize>,
}

/// Energies of the model at one instant (N mm).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Energy {
    /// Strain energy of the tets.
    pub tets: f64,
    /// Recoverable energy of the cohesive elements.
    pub cohesive: f64,
    /// Kinetic energy.
    pub kinetic: f64,
    /// Dissipated by cohesive damage.
    pub dissipated: f64,
    /// Stored or dissipated by the other force contributors
    /// ([`super::contributor`]; none in the paper's scene).
    #[serde(skip_serializing_if = "is_zero")]
    pub other: f64,
    /// Brought in by insertion: the energy of the shifted extrinsic
    /// elements' offsets at their insertion (docs/theory.md#shifted-insertion),
    /// which the external work does not supply; zero otherwise.
    #[serde(skip_serializing_if = "is_zero")]
    pub inserted: f64,
    /// Work done on the model by the contributors' prescribed motions
    /// (a platen's travel, [`super::platen`]), supplied like the external
    /// work; zero otherwise.
    #[serde(skip_serializing_if = "is_zero")]
    pub driven: f64,
    /// Damaged cohesive points in penalty contact (closed normal
    /// opening), [`super::cohesive::CohesiveEnergy::damaged_closed`].
    pub damaged_closed: usize,
}

/// For [`Energy::other`]'s serialization.
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Energy {
    /// Everything stored or dissipated.
    pub fn total(&self) -> f64 {
        self.tets + self.cohesive + self.kinetic + self.dissipated + self.other
    }

    /// What supplied it, given the external work `work` (N mm): the work,
    /// the energy brought in by insertion and the contributors' work.
    pub fn supplied(&self, work: f64) -> f64 {
        work + self.inserted + self.driven
    }
}

/// Splits the first `n` items off `rest` (fewer if it is shorter).
pub(crate) fn split_front<'a, X>(rest: &mut &'a mut [X], n: usize) -> &'a mut [X] {
    let n = n.min(rest.len());
    let (head, tail) = core::mem::take(rest).split_at_mut(n);
    *rest = tail;
    head
}
