//! Paired statistics for solver comparisons: Wilcoxon's signed-rank test as SciPy's
//! `scipy.stats.wilcoxon(x, y)` computes it with its default arguments, Holm–Bonferroni
//! adjustment, and the matched-pairs rank-biserial correlation.
//!
//! SciPy 1.17's defaults (`zero_method="wilcox"`, `correction=False`, `method="auto"`):
//! d = x − y; zero differences are dropped; |d| is ranked with average ranks for ties.
//! With at most 50 pairs and neither ties nor zeros, the p-value comes from the exact null
//! distribution of R+; with at most 13 pairs and ties or zeros, from the exact permutation
//! distribution of R+ over all sign flips; otherwise from the normal approximation with the tie
//! correction and no continuity correction.

use statrs::distribution::{ContinuousCDF, Normal};

/// How a p-value was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The exact null distribution of R+ (no ties, no zeros, n ≤ 50).
    Exact,
    /// All 2^n sign flips of the observed ranks (ties or zeros, n ≤ 13).
    Permutation,
    /// The normal approximation with tie correction.
    Normal,
    /// No test: no non-zero difference.
    None,
}

impl Method {
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Permutation => "permutation",
            Method::Normal => "normal",
            Method::None => "none",
        }
    }
}

/// The result of a signed-rank test on paired samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedRank {
    /// Pairs, zeros included.
    pub n: usize,
    /// Pairs with a zero difference (dropped from the ranks).
    pub zeros: usize,
    /// Sum of the ranks of positive differences (x > y).
    pub r_plus: f64,
    /// Sum of the ranks of negative differences (x < y).
    pub r_minus: f64,
    /// min(R+, R−), SciPy's two-sided statistic.
    pub statistic: f64,
    /// Two-sided p-value; NaN when no test is possible.
    pub p_value: f64,
    pub method: Method,
}

impl SignedRank {
    /// Matched-pairs rank-biserial correlation (R+ − R−)/(R+ + R−) in [−1, 1]: positive when
    /// x tends to exceed y; NaN without non-zero differences.
    pub fn rank_biserial(&self) -> f64 {
        let total = self.r_plus + self.r_minus;
        if total > 0.0 {
            (self.r_plus - self.r_minus) / total
        } else {
            f64::NAN
        }
    }
}

/// Average ranks (1-based) of `values`, and Σ (t³ − t) over groups of t equal values (zero
/// when no two are equal).
fn average_ranks(values: &[f64]) -> (Vec<f64>, f64) {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut tie_sum = 0.0;
    let mut i = 0;
    while i < order.len() {
        let mut j = i + 1;
        while j < order.len() && values[order[j]] == values[order[i]] {
            j += 1;
        }
        let average = (i + j + 1) as f64 / 2.0; // ranks i+1 ..= j
        for &k in &order[i..j] {
            ranks[k] = average;
        }
        let t = (j - i) as f64;
        tie_sum += t * t * t - t;
        i = j;
    }
    (ranks, tie_sum)
}

/// Counts of each value of R+ under the null for `n` untied ranks: entry k is the number of
/// subsets of {1, …, n} with sum k (of 2^n).
fn exact_counts(n: usize) -> Vec<f64> {
    let max = n * (n + 1) / 2;
    let mut counts = vec![0.0; max + 1];
    counts[0] = 1.0;
    for rank in 1..=n {
        for k in (rank..=max).rev() {
            counts[k] += counts[k - rank];
        }
    }
    counts
}

/// Wilcoxon's signed-rank test of paired samples `x` and `y` (equal lengths), two-sided.
pub fn wilcoxon(x: &[f64], y: &[f64]) -> SignedRank {
    let n = x.len().min(y.len());
    let d: Vec<f64> = (0..n).map(|i| x[i] - y[i]).collect();
    let nonzero: Vec<f64> = d.iter().copied().filter(|&v| v != 0.0).collect();
    let zeros = n - nonzero.len();
    let magnitudes: Vec<f64> = nonzero.iter().map(|v| v.abs()).collect();
    let (ranks, tie_sum) = average_ranks(&magnitudes);
    let ties = tie_sum > 0.0;
    let r_plus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, r)| r)
        .sum();
    let r_minus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v < 0.0)
        .map(|(_, r)| r)
        .sum();
    let mut result = SignedRank {
        n,
        zeros,
        r_plus,
        r_minus,
        statistic: r_plus.min(r_minus),
        p_value: f64::NAN,
        method: Method::None,
    };
    let m = nonzero.len();
    if m == 0 {
        return result;
    }
    let (p, method) = if n <= 50 && !ties && zeros == 0 {
        let counts = exact_counts(m);
        let total = 2f64.powi(m as i32);
        // R+ is an integer here; SciPy: 2 · min(P(R+ ≥ r), P(R+ ≤ r)), at most 1.
        let r = r_plus.round() as usize;
        let at_most: f64 = counts[..=r].iter().sum::<f64>() / total;
        let at_least: f64 = counts[r..].iter().sum::<f64>() / total;
        ((2.0 * at_most.min(at_least)).min(1.0), Method::Exact)
    } else if n <= 13 {
        // Every sign flip of the observed ranks (a zero's flip changes nothing, so the zeros
        // only repeat each outcome): the exact permutation distribution of R+.
        let mut at_most = 0u64;
        let mut at_least = 0u64;
        let eps = 1e-9;
        for mask in 0u32..(1u32 << m) {
            let sum: f64 = (0..m)
                .filter(|&i| mask & (1 << i) != 0)
                .map(|i| ranks[i])
                .sum();
            if sum <= r_plus + eps {
                at_most += 1;
            }
            if sum >= r_plus - eps {
                at_least += 1;
            }
        }
        let total = (1u64 << m) as f64;
        let p = 2.0 * (at_most as f64 / total).min(at_least as f64 / total);
        (p.min(1.0), Method::Permutation)
    } else {
        let count = m as f64;
        let mean = count * (count + 1.0) / 4.0;
        let variance = (count * (count + 1.0) * (2.0 * count + 1.0) - tie_sum / 2.0) / 24.0;
        let z = (r_plus - mean) / variance.sqrt();
        let normal = Normal::standard();
        let p = 2.0 * normal.cdf(z).min(normal.sf(z));
        (p.min(1.0), Method::Normal)
    };
    result.p_value = p;
    result.method = method;
    result
}

/// Holm–Bonferroni adjusted p-values of a family (NaN entries stay NaN and are not counted).
pub fn holm(p_values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..p_values.len())
        .filter(|&i| p_values[i].is_finite())
        .collect();
    order.sort_by(|&a, &b| p_values[a].total_cmp(&p_values[b]));
    let family = order.len();
    let mut adjusted = vec![f64::NAN; p_values.len()];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        let value = ((family - rank) as f64 * p_values[i]).min(1.0);
        running = running.max(value); // adjusted p-values never decrease along the order
        adjusted[i] = running;
    }
    adjusted
}

/// The median of `values` (NaN when empty).
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (name, x, y, SciPy's statistic, SciPy's p-value, the method SciPy chose).
    type Case<'a> = (&'a str, &'a [f64], &'a [f64], f64, f64, Method);

    /// Reference values computed once with SciPy 1.17.1 (NumPy 2.4.6):
    /// `r = scipy.stats.wilcoxon(x, y)`; `(r.statistic, r.pvalue)`.
    #[test]
    fn p_values_agree_with_scipy() {
        let cases: [Case<'_>; 6] = [
            (
                "exact, 10 pairs",
                &[
                    100.012, 102.987, 97.259, 91.094, 95.453, 90.084, 100.601, 113.402, 95.078,
                    93.795,
                ],
                &[
                    104.461, 106.771, 99.786, 88.442, 97.307, 95.561, 95.88, 113.114, 87.572,
                    89.347,
                ],
                26.0,
                0.921875,
                Method::Exact,
            ),
            (
                "exact, 20 pairs",
                &[
                    81.583, 97.649, 87.326, 102.713, 101.568, 98.131, 74.832, 94.613, 99.515,
                    101.133, 84.699, 95.222, 90.215, 91.912, 110.609, 91.925, 99.675, 108.844,
                    94.164, 98.883,
                ],
                &[
                    81.025, 96.904, 81.426, 102.018, 106.003, 90.942, 77.27, 94.09, 95.949,
                    108.135, 86.748, 89.425, 89.513, 93.219, 108.854, 93.657, 98.409, 110.513,
                    98.918, 95.18,
                ],
                97.0,
                0.7841262817382812,
                Method::Exact,
            ),
            (
                "permutation, 8 pairs with ties and a zero",
                &[3.0, 5.0, 2.0, 8.0, 6.0, 4.0, 7.0, 9.0],
                &[3.0, 4.0, 4.0, 6.0, 5.0, 6.0, 8.0, 6.0],
                12.0,
                0.84375,
                Method::Permutation,
            ),
            (
                "normal, 60 pairs with ties and zeros",
                &[
                    51.0, 48.0, 51.0, 44.0, 47.0, 49.0, 54.0, 56.0, 43.0, 46.0, 53.0, 40.0, 48.0,
                    50.0, 56.0, 53.0, 48.0, 48.0, 49.0, 58.0, 48.0, 48.0, 52.0, 49.0, 49.0, 44.0,
                    50.0, 48.0, 56.0, 53.0, 50.0, 53.0, 48.0, 55.0, 50.0, 53.0, 44.0, 52.0, 42.0,
                    40.0, 48.0, 46.0, 51.0, 61.0, 46.0, 47.0, 51.0, 52.0, 49.0, 49.0, 54.0, 53.0,
                    45.0, 50.0, 50.0, 45.0, 51.0, 46.0, 55.0, 51.0,
                ],
                &[
                    52.0, 47.0, 51.0, 41.0, 45.0, 50.0, 50.0, 58.0, 40.0, 48.0, 52.0, 42.0, 49.0,
                    47.0, 59.0, 56.0, 48.0, 48.0, 49.0, 57.0, 51.0, 47.0, 52.0, 48.0, 48.0, 42.0,
                    53.0, 48.0, 58.0, 54.0, 49.0, 53.0, 47.0, 56.0, 50.0, 53.0, 42.0, 51.0, 46.0,
                    39.0, 46.0, 47.0, 54.0, 59.0, 46.0, 46.0, 48.0, 54.0, 49.0, 50.0, 53.0, 54.0,
                    44.0, 50.0, 48.0, 43.0, 54.0, 45.0, 56.0, 51.0,
                ],
                545.0,
                0.8378545625291852,
                Method::Normal,
            ),
            (
                "normal, 30 pairs with 10 zeros",
                &[
                    47.8, 47.5, 53.2, 48.5, 49.2, 50.1, 55.9, 53.4, 51.9, 47.2, 43.1, 54.7, 54.8,
                    49.3, 52.7, 53.9, 54.2, 54.6, 47.7, 57.6, 43.8, 54.3, 52.5, 54.4, 59.4, 57.4,
                    44.3, 41.6, 54.1, 44.9,
                ],
                &[
                    48.6, 49.1, 52.4, 47.2, 50.3, 50.9, 56.5, 54.2, 51.8, 46.5, 43.7, 54.5, 54.0,
                    50.6, 53.4, 55.1, 54.0, 54.7, 47.5, 57.5, 43.8, 54.3, 52.5, 54.4, 59.4, 57.4,
                    44.3, 41.6, 54.1, 44.9,
                ],
                72.5,
                0.2244446224408112,
                Method::Normal,
            ),
            (
                "normal, 51 pairs without ties",
                &[
                    203.9082, 184.3405, 207.1213, 206.7951, 240.5032, 172.1442, 217.758, 198.2102,
                    199.7194, 171.0027, 190.7961, 214.8639, 198.3504, 201.6211, 194.1857, 223.0914,
                    199.5705, 155.9917, 186.1585, 160.6241, 134.9712, 189.3977, 226.6712, 200.9424,
                    176.5491, 181.186, 222.6123, 203.1525, 200.96, 198.9308, 200.768, 216.1081,
                    211.0513, 204.3141, 179.1426, 210.2222, 186.3151, 221.8769, 174.579, 197.2476,
                    199.8528, 173.5071, 234.4394, 229.2081, 190.7283, 215.4344, 207.5735, 147.7288,
                    205.008, 198.7731, 201.6643,
                ],
                &[
                    202.7167, 185.3759, 208.6577, 212.4273, 243.9115, 173.849, 224.5225, 198.5266,
                    200.5483, 167.2625, 197.4114, 219.9055, 203.0844, 205.644, 196.458, 225.9688,
                    200.8102, 156.9408, 188.183, 166.7658, 137.988, 191.1163, 227.1997, 201.0468,
                    183.1227, 184.5179, 225.0411, 204.1455, 199.6424, 200.7195, 205.3967, 217.0916,
                    212.4801, 205.6941, 181.2628, 207.5454, 187.4721, 221.5325, 178.9785, 196.9083,
                    203.5825, 179.8155, 235.843, 229.6955, 193.2099, 217.5827, 206.6684, 150.5888,
                    213.1046, 199.9865, 203.0723,
                ],
                117.0,
                3.089351859825048e-07,
                Method::Normal,
            ),
        ];
        for (name, x, y, statistic, p, method) in cases {
            let r = wilcoxon(x, y);
            assert_eq!(r.method, method, "{name}");
            assert!(
                (r.statistic - statistic).abs() < 1e-9,
                "{name}: {}",
                r.statistic
            );
            assert!(
                (r.p_value - p).abs() < 1e-6 * p.max(1e-3),
                "{name}: {} vs {p}",
                r.p_value
            );
            // The test is symmetric in its arguments.
            assert!((wilcoxon(y, x).p_value - r.p_value).abs() < 1e-12, "{name}");
        }
    }

    #[test]
    fn exact_distribution_and_effect_size_by_hand() {
        // n = 3: the subsets of {1, 2, 3} have sums 0, 1, 2, 3, 3, 4, 5, 6.
        assert_eq!(exact_counts(3), vec![1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0]);
        // All three differences positive: R+ = 6, p = 2 · 1/8.
        let r = wilcoxon(&[2.0, 3.0, 4.0], &[1.0, 1.0, 1.0]);
        assert_eq!((r.r_plus, r.r_minus, r.method), (6.0, 0.0, Method::Exact));
        assert!((r.p_value - 0.25).abs() < 1e-12);
        assert_eq!(r.rank_biserial(), 1.0);
        // Only zeros: no test.
        let none = wilcoxon(&[1.0, 2.0], &[1.0, 2.0]);
        assert_eq!(none.method, Method::None);
        assert!(none.p_value.is_nan() && none.rank_biserial().is_nan());
    }

    #[test]
    fn holm_adjusts_in_order_and_keeps_monotone() {
        let adjusted = holm(&[0.01, 0.04, 0.03, f64::NAN]);
        assert!((adjusted[0] - 0.03).abs() < 1e-12);
        assert!((adjusted[2] - 0.06).abs() < 1e-12);
        assert!(
            (adjusted[1] - 0.06).abs() < 1e-12,
            "monotone: max(0.04, 0.06)"
        );
        assert!(adjusted[3].is_nan());
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
    }
}
