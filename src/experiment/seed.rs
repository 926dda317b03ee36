//! Per-run random streams, derived portably from (scene seed, planner, run index).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::planner::PlannerId;

/// The ChaCha8 generator of one run. The 32-byte key is the little-endian words
/// `(seed, planner stream id, run, 0)`, so every platform draws the same numbers and the
/// streams of different runs and planners never overlap.
pub fn run_rng(seed: u64, planner: PlannerId, run: u32) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[0..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&planner.stream_id().to_le_bytes());
    key[16..24].copy_from_slice(&u64::from(run).to_le_bytes());
    ChaCha8Rng::from_seed(key)
}
