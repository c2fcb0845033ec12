//! Reproducible random samples (sweeps, support scatter, random rail profiles): the same `seed` gives the same numbers on every
//! machine, build and thread count (nothing here depends on a crate's choice of generator).
//!
//! The generator is xoshiro256** (Blackman and Vigna 2018) seeded through splitmix64, the
//! seeding its authors recommend; normal deviates come from the Box-Muller transform.

/// xoshiro256** pseudo-random generator.
#[derive(Debug, Clone)]
pub struct Generator {
    state: [u64; 4],
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// SplitMix64 generator (Steele, Lea and Flood, OOPSLA 2014): one 64-bit state, integer
/// arithmetic only; the synthesis of random rail profiles draws its phases from it.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        splitmix64(&mut self.state)
    }

    /// Uniform in `[0, 1)` (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

impl Generator {
    /// A generator whose sequence is fixed by `seed`.
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        Generator {
            state: std::array::from_fn(|_| splitmix64(&mut x)),
        }
    }

    /// The next 64 random bits.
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

    /// A uniform deviate in (0, 1) (never 0, so that its logarithm is finite).
    pub fn uniform_open(&mut self) -> f64 {
        // 53 random bits, shifted by half a unit in the last place away from 0.
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal deviate (Box-Muller; one of each pair is used, so the sequence of a
    /// seed does not depend on how many values were asked before).
    pub fn standard_normal(&mut self) -> f64 {
        let u1 = self.uniform_open();
        let u2 = self.uniform_open();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// `samples` values of a lognormal distribution of median `median` and coefficient of
/// variation `cov` (standard deviation over mean): `median exp(sigma z)` with
/// `sigma^2 = ln(1 + cov^2)` and `z` standard normal, drawn from the generator of `seed`.
pub fn lognormal(median: f64, cov: f64, samples: usize, seed: u64) -> Vec<f64> {
    let sigma = (1.0 + cov * cov).ln().sqrt();
    let mut generator = Generator::new(seed);
    (0..samples)
        .map(|_| median * (sigma * generator.standard_normal()).exp())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// xoshiro256** from the state [1, 2, 3, 4]: the first outputs of the authors' reference
    /// code (xoshiro256starstar.c), as listed in the reference test of the rand_xoshiro crate.
    /// The first two follow by hand: rotl(2 * 5, 7) * 9 = 11520, then s[1] = 2 ^ 2 = 0.
    #[test]
    fn xoshiro_matches_the_reference_implementation() {
        let mut g = Generator {
            state: [1, 2, 3, 4],
        };
        let expected = [11520u64, 0, 1509978240, 1215971899390074240];
        for e in expected {
            assert_eq!(g.next_u64(), e);
        }
    }

    /// The seeding: splitmix64 from the seed, as rand's `seed_from_u64` of xoshiro256++ does;
    /// its first xoshiro256++ output for seed 0 is 5987356902031041503 (rand 0.9 test
    /// `stable_seed_from_u64_and_from_seed`). The ++ scrambler is rotl(s0 + s3, 23) + s0.
    #[test]
    fn seeding_matches_splitmix64_of_the_reference() {
        let s = Generator::new(0).state;
        let plus_plus = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        assert_eq!(plus_plus, 5987356902031041503);
    }

    /// Sample statistics of 20,000 lognormal values against the distribution's closed forms:
    /// median `m`, mean `m exp(sigma^2 / 2)`, coefficient of variation `cov`; the mean of the
    /// logarithms within 4 standard errors of `ln m`.
    #[test]
    fn lognormal_samples_have_the_asked_median_and_coefficient_of_variation() {
        let (median, cov, n) = (6.3e4, 0.2, 20_000);
        let v = lognormal(median, cov, n, 1);
        let sigma = (1.0f64 + cov * cov).ln().sqrt();
        let logs: Vec<f64> = v.iter().map(|x| x.ln()).collect();
        let mean_log = logs.iter().sum::<f64>() / n as f64;
        assert!(
            (mean_log - median.ln()).abs() < 4.0 * sigma / (n as f64).sqrt(),
            "mean of logs {mean_log} vs {}",
            median.ln()
        );
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let sample_cov = var.sqrt() / mean;
        assert!((sample_cov - cov).abs() < 0.03 * cov, "cov {sample_cov}");
        let expected_mean = median * (0.5 * sigma * sigma).exp();
        assert!((mean / expected_mean - 1.0).abs() < 0.005, "mean {mean}");
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        let sample_median = sorted[n / 2];
        assert!(
            (sample_median / median - 1.0).abs() < 0.01,
            "median {sample_median}"
        );
        // Same seed, same numbers; another seed, other numbers.
        assert_eq!(lognormal(median, cov, 5, 1), v[..5].to_vec());
        assert_ne!(lognormal(median, cov, 5, 2), v[..5].to_vec());
    }

    /// Reference values of SplitMix64 for seed 1234567 (the generator's published test
    /// vector, e.g. in the Java SplittableRandom and Vigna's C reference code).
    #[test]
    fn splitmix64_reproduces_the_reference_sequence() {
        let mut g = SplitMix64::new(1234567);
        let expected = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for e in expected {
            assert_eq!(g.next_u64(), e);
        }
    }

    #[test]
    fn uniform_values_are_in_the_unit_interval_with_mean_one_half() {
        let mut g = SplitMix64::new(7);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = g.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        // Standard error of the mean 1/sqrt(12 n) = 9.1e-4.
        assert!((sum / n as f64 - 0.5).abs() < 4e-3);
    }
}
