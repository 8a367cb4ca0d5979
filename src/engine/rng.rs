//! A small deterministic pseudo-random number generator: xoshiro256** seeded by SplitMix64.
//!
//! Source: D. Blackman and S. Vigna, "Scrambled linear pseudorandom number generators",
//! ACM Trans. Math. Softw. 47 (2021); reference code `xoshiro256starstar.c` and `splitmix64.c`
//! (public domain, <https://prng.di.unimi.it/>). The 64-bit seed is expanded into the 256-bit
//! state by four SplitMix64 outputs, as the authors recommend, so that nearby seeds give
//! unrelated streams and the all-zero state (the one bad state) cannot occur.
//!
//! Same seed, same sequence, on every platform: the generator uses only wrapping integer
//! arithmetic, and [`Rng::uniform`] converts the top 53 bits exactly into an `f64`.

/// SplitMix64 (Steele, Lea and Flood 2014): a 64-bit state advanced by the golden-ratio
/// increment and mixed by two multiply–xorshift rounds. Used to seed [`Rng`]; good enough on its
/// own for jitter and property tests (period 2⁶⁴).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator starting from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 uniformly distributed bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform `f64` in [0, 1) from the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform `f64` in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// xoshiro256** generator state (256 bits). Period 2²⁵⁶ − 1; passes BigCrush.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rng {
    state: [u64; 4],
}

impl Rng {
    /// A generator whose state is four consecutive SplitMix64 outputs from `seed`.
    pub fn new(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        let state = [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()];
        Rng { state }
    }

    /// Next 64 random bits: result = rotl(s₁·5, 7)·9, then the xoshiro linear update.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform `f64` in [0, 1): the top 53 bits times 2⁻⁵³, so every value is a multiple of 2⁻⁵³
    /// and 1.0 is never returned.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform `f64` in [lo, hi) (for lo < hi; returns `lo` when lo == hi).
    pub fn uniform_range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in [0, n) without modulo bias (Lemire's multiply-and-reject method,
    /// ACM TOMACS 29, 2019). `n` must be positive; `below(0)` returns 0.
    pub fn below(&mut self, n: u64) -> u64 {
        if n == 0 {
            return 0;
        }
        // Reject the low products that would over-represent some residues.
        let threshold = n.wrapping_neg() % n;
        loop {
            let product = u128::from(self.next_u64()) * u128::from(n);
            if (product as u64) >= threshold {
                return (product >> 64) as u64;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64 from seed 1234567: values printed by the authors' reference C code
    /// (`splitmix64.c`, compiled with gcc); the same vector appears in Apache Commons RNG's tests.
    #[test]
    fn splitmix64_matches_reference_code() {
        let mut s = SplitMix64::new(1_234_567);
        let expected = [
            6_457_827_717_110_365_317u64,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
            4_593_380_528_125_082_431,
            16_408_922_859_458_223_821,
        ];
        for e in expected {
            assert_eq!(s.next_u64(), e);
        }
        // Seed 0, as published with the algorithm.
        let mut z = SplitMix64::new(0);
        assert_eq!(z.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(z.next_u64(), 0x6e78_9e6a_a1b9_65f4);
        let u = z.uniform(2.0, 3.0);
        assert!((2.0..3.0).contains(&u));
    }

    /// xoshiro256** seeded with four SplitMix64(42) outputs: first five values from the
    /// authors' reference C code (`xoshiro256starstar.c`) compiled with gcc.
    #[test]
    fn xoshiro256starstar_matches_reference_code() {
        let mut rng = Rng::new(42);
        let expected = [
            1_546_998_764_402_558_742u64,
            6_990_951_692_964_543_102,
            12_544_586_762_248_559_009,
            17_057_574_109_182_124_193,
            18_295_552_978_065_317_476,
        ];
        for e in expected {
            assert_eq!(rng.next_u64(), e);
        }
    }

    #[test]
    fn same_seed_same_stream_different_seed_different_stream() {
        let a: Vec<u64> = {
            let mut r = Rng::new(7);
            (0..100).map(|_| r.next_u64()).collect()
        };
        let b: Vec<u64> = {
            let mut r = Rng::new(7);
            (0..100).map(|_| r.next_u64()).collect()
        };
        let c: Vec<u64> = {
            let mut r = Rng::new(8);
            (0..100).map(|_| r.next_u64()).collect()
        };
        assert_eq!(a, b);
        // Two independent 64-bit streams agree at a position with probability 2⁻⁶⁴.
        assert!(a.iter().zip(&c).all(|(x, y)| x != y));
    }

    /// Chi-square test of 200 000 uniforms in 20 equal bins. With 19 degrees of freedom the
    /// statistic exceeds 43.8 with probability 0.001, so a correct generator fails this fixed-seed
    /// test only if the seed happened to be one in a thousand (it is deterministic: it either
    /// always passes or always fails).
    #[test]
    fn uniform_is_uniform_in_unit_interval() {
        let mut rng = Rng::new(2024);
        let n = 200_000usize;
        let bins = 20usize;
        let mut counts = vec![0usize; bins];
        let mut sum = 0.0;
        for _ in 0..n {
            let u = rng.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
            counts[(u * bins as f64) as usize] += 1;
        }
        let expected = n as f64 / bins as f64;
        let chi2: f64 = counts
            .iter()
            .map(|&c| (c as f64 - expected).powi(2) / expected)
            .sum();
        assert!(chi2 < 43.8, "chi2 = {chi2}");
        // Mean of n uniforms has standard deviation 1/√(12 n) = 6.5e-4; allow 5σ.
        let mean = sum / n as f64;
        assert!((mean - 0.5).abs() < 5.0 * (1.0 / (12.0 * n as f64)).sqrt());
    }

    #[test]
    fn ranges_stay_inside_bounds() {
        let mut rng = Rng::new(3);
        for _ in 0..10_000 {
            let x = rng.uniform_range(-2.0, 5.0);
            assert!((-2.0..5.0).contains(&x));
            assert!(rng.below(7) < 7);
        }
        // Each of 7 residues over 70 000 draws: expected 10 000, σ ≈ 93; allow 5σ.
        let mut counts = [0usize; 7];
        for _ in 0..70_000 {
            counts[rng.below(7) as usize] += 1;
        }
        for c in counts {
            assert!((c as f64 - 10_000.0).abs() < 5.0 * 93.0, "{counts:?}");
        }
        assert_eq!(rng.below(0), 0);
    }
}
