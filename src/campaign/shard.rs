//! `--shard K/N`: a deterministic slice of a campaign.
//!
//! Shard K of N (K in 1..=N) runs the contiguous block of case ids
//! `floor((K-1) C / N) .. floor(K C / N)` of a campaign of C cases, so the shards in order are
//! the whole campaign in case order, and `merge` only has to concatenate them.

use std::fmt;
use std::ops::Range;

use super::error::CampaignError;

/// Which slice of the campaign a run computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: u64,
    /// N.
    pub count: u64,
}

impl Shard {
    /// The whole campaign, `1/1`.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Reads `K/N`.
    ///
    /// ```
    /// use touchdown::campaign::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
    /// assert!(Shard::parse("5/4").is_err());
    /// assert!(Shard::parse("0/4").is_err());
    /// ```
    pub fn parse(arg: &str) -> Result<Shard, CampaignError> {
        let bad = |problem: &str| CampaignError::Shard { arg: arg.to_string(), problem: problem.to_string() };
        let (k, n) = arg.split_once('/').ok_or_else(|| bad("expected K/N, such as 2/4 (the second of 4 shards)"))?;
        let k: u64 = k.trim().parse().map_err(|_| bad("K must be a whole number, as in 2/4"))?;
        let n: u64 = n.trim().parse().map_err(|_| bad("N must be a whole number, as in 2/4"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        if k == 0 || k > n {
            return Err(bad("K must be between 1 and N (shards are numbered from 1)"));
        }
        Ok(Shard { index: k, count: n })
    }

    /// The case ids of this shard in a campaign of `cases` cases.
    pub fn range(&self, cases: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(cases) / u128::from(self.count)) as u64;
        at(self.index - 1)..at(self.index)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_campaign_in_order() {
        for (cases, n) in [(10u64, 3u64), (7, 7), (3, 5), (1_000_001, 4)] {
            let mut next = 0;
            for k in 1..=n {
                let r = Shard { index: k, count: n }.range(cases);
                assert_eq!(r.start, next);
                next = r.end;
            }
            assert_eq!(next, cases);
        }
    }

    #[test]
    fn bad_shards_say_why() {
        for (arg, msg) in [("3", "expected K/N"), ("a/3", "K must be"), ("1/x", "N must be"), ("1/0", "at least 1")] {
            let e = Shard::parse(arg).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--shard {arg}: ")) && e.contains(msg), "{e}");
        }
    }
}
