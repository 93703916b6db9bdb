//! The 2D square lattice in the x-z plane: the eight bond slots of a particle
//! (four first neighbours in layer 1, four second neighbours in layer 2).
//!
//! Slot `s` of particle `I` points to the neighbour `J` at grid offset
//! `SLOT_OFFSETS[s]` (in units of `dp`, components `(x, z)`). Slots come in
//! opposite pairs `(s, s ^ 1)`, so the bond `I -> J` in slot `s` is the bond
//! `J -> I` in slot `s ^ 1` of `J`.

/// Number of bond slots per particle in 2D.
pub const SLOTS: usize = 8;

/// Grid offsets `(di, dk)` from particle I to its neighbour J, per slot.
pub const SLOT_OFFSETS: [(i32, i32); SLOTS] = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1), (1, -1), (-1, 1)];

/// Lattice layer of each slot: 0 = first neighbours (length dp), 1 = second
/// neighbours (length sqrt(2) dp).
pub const SLOT_LAYER: [usize; SLOTS] = [0, 0, 0, 0, 1, 1, 1, 1];

/// Neighbour index stored in a slot without a bond (points nowhere).
pub const NO_NEIGHBOUR: u32 = u32::MAX;

/// The slot of `J` that holds the same bond as slot `s` of `I`.
#[inline(always)]
pub const fn opposite(s: usize) -> usize {
    s ^ 1
}

/// Bit mask with all the slots of `layer` set.
pub const fn layer_mask(layer: usize) -> u32 {
    if layer == 0 {
        0x0f
    } else {
        0xf0
    }
}

/// Reference bond vector `X_IJ = X_I - X_J` of slot `s` for spacing `dp`,
/// components `(x, z)`.
#[inline(always)]
pub fn reference_vector(s: usize, dp: f64) -> [f64; 2] {
    let (di, dk) = SLOT_OFFSETS[s];
    [-(di as f64) * dp, -(dk as f64) * dp]
}

/// Reference length `|X_IJ|` of slot `s`.
#[inline(always)]
pub fn reference_length(s: usize, dp: f64) -> f64 {
    if SLOT_LAYER[s] == 0 {
        dp
    } else {
        std::f64::consts::SQRT_2 * dp
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn slots_pair_up() {
        for s in 0..SLOTS {
            let (a, b) = (SLOT_OFFSETS[s], SLOT_OFFSETS[opposite(s)]);
            assert_eq!((a.0 + b.0, a.1 + b.1), (0, 0));
            assert_eq!(SLOT_LAYER[s], SLOT_LAYER[opposite(s)]);
        }
    }
}
