//! How the engine's parallel passes split their items into work items (no result changes).

/// Particles per parallel work item at most.
pub(super) const PARTICLE_CHUNK: usize = 512;
/// Items per parallel work item at least, so that rayon's scheduling stays a small fraction.
const MIN_CHUNK: usize = 128;

/// Items per parallel work item for `len` items: about four items per thread so that the
/// threads balance on a small world, within `MIN_CHUNK..=max`. Every item is computed on
/// its own and sums run in item order, so the split does not change any result.
pub(super) fn chunk_len(len: usize, max: usize) -> usize {
    len.div_ceil(4 * rayon::current_num_threads())
        .clamp(MIN_CHUNK, max)
}
