//! The content hash of checkpoints and of the binary state layout.

/// FNV-1a, 64-bit (Fowler, Noll, Vo): h = (h ⊕ byte) · 0x100000001b3 from 0xcbf29ce484222325.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::fnv1a_64;

    /// The published FNV-1a test vectors (empty string and "a").
    #[test]
    fn fnv1a_matches_the_reference_vectors() {
        assert_eq!(fnv1a_64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
