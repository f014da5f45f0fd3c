//! `--shard K/N`: a deterministic slice of a campaign.
//!
//! Shard K of N (K in 1..=N) runs the contiguous block of case ids
//! `floor((K-1) C / N) .. floor(K C / N)` of a campaign of C cases, so the shards in order are
//! the whole campaign in case order, and `merge` only has to concatenate them.
//!
//! Without `--shard`, a task of a Slurm job array or of a Kubernetes Indexed Job takes its
//! shard from its environment ([`scheduler_shard`]).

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

/// A shard taken from a scheduler's environment, and the variables it came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SchedulerShard {
    /// The shard.
    pub shard: Shard,
    /// The variables read, `NAME=VALUE`, for the log.
    pub source: String,
}

/// The environment variable that carries a Kubernetes Indexed Job's completion count (the Job
/// manifest sets it to `spec.completions`: Kubernetes exports only the index).
pub const SHARD_COUNT_VAR: &str = "TOUCHDOWN_SHARD_COUNT";

/// The shard of this task of a Slurm job array or Kubernetes Indexed Job, read through `var`
/// (an environment lookup), or `None` outside both.
///
/// Slurm: task `SLURM_ARRAY_TASK_ID` of an array of `SLURM_ARRAY_TASK_COUNT` tasks, numbered
/// from `SLURM_ARRAY_TASK_MIN` in steps of `SLURM_ARRAY_TASK_STEP` (1 if unset), so that
/// `--array=0-3`, `1-4` and `0-6:2` all give shards 1/4 to 4/4. Kubernetes:
/// `JOB_COMPLETION_INDEX` (from 0) of [`SHARD_COUNT_VAR`] completions.
///
/// ```
/// use touchdown::campaign::{Shard, scheduler_shard};
/// let env = |k: &str| match k {
///     "SLURM_ARRAY_TASK_ID" => Some("5".to_string()),
///     "SLURM_ARRAY_TASK_MIN" => Some("4".to_string()),
///     "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
///     _ => None,
/// };
/// assert_eq!(scheduler_shard(&env).unwrap().unwrap().shard, Shard { index: 2, count: 4 });
/// ```
pub fn scheduler_shard(var: &dyn Fn(&str) -> Option<String>) -> Result<Option<SchedulerShard>, CampaignError> {
    let mut read = Vec::new();
    let mut number = |name: &str, default: Option<u64>| -> Result<u64, CampaignError> {
        let text = var(name);
        if let Some(v) = &text {
            read.push(format!("{name}={v}"));
        }
        let bad = |read: &[String], problem: String| CampaignError::SchedulerShard { vars: read.join(" "), problem };
        match (text, default) {
            (Some(v), _) => v.trim().parse().map_err(|e: std::num::ParseIntError| {
                let problem = match e.kind() {
                    std::num::IntErrorKind::PosOverflow => {
                        format!("{name}={v} is too large to number a shard: give --shard K/N instead")
                    }
                    _ => format!("{name} must be a whole number, not {v:?}"),
                };
                bad(&read, problem)
            }),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(bad(&read, format!("{name} is not set: give --shard K/N instead"))),
        }
    };
    // A shard number past u64::MAX - 1 would wrap to shard 0: refuse it by name and value.
    let too_large = |read: &[String], name: &str, value: u64| CampaignError::SchedulerShard {
        vars: read.join(" "),
        problem: format!("{name}={value} is too large to number a shard: give --shard K/N instead"),
    };
    let (index, count) = if var("SLURM_ARRAY_TASK_ID").is_some() {
        let id = number("SLURM_ARRAY_TASK_ID", None)?;
        let min = number("SLURM_ARRAY_TASK_MIN", None)?;
        let step = number("SLURM_ARRAY_TASK_STEP", Some(1))?.max(1);
        let count = number("SLURM_ARRAY_TASK_COUNT", None)?;
        let offset = id.checked_sub(min).filter(|o| o % step == 0);
        let index =
            offset.map(|o| (o / step).checked_add(1).ok_or_else(|| too_large(&read, "SLURM_ARRAY_TASK_ID", id)));
        (index.transpose()?, count)
    } else if var("JOB_COMPLETION_INDEX").is_some() {
        let index = number("JOB_COMPLETION_INDEX", None)?;
        let count = number(SHARD_COUNT_VAR, None)?;
        (Some(index.checked_add(1).ok_or_else(|| too_large(&read, "JOB_COMPLETION_INDEX", index))?), count)
    } else {
        return Ok(None);
    };
    let source = read.join(" ");
    match index {
        Some(k) if count > 0 && k <= count => Ok(Some(SchedulerShard { shard: Shard { index: k, count }, source })),
        _ => Err(CampaignError::SchedulerShard {
            vars: source,
            problem: "this task is not one of a contiguous array of that many tasks: submit an array such as \
                      --array=0-3 (or completions = parallelism = N, with TOUCHDOWN_SHARD_COUNT = N), or give --shard K/N"
                .into(),
        }),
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

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| vars.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
    }

    #[test]
    fn scheduler_shards_from_slurm_and_kubernetes() {
        let slurm = |id: &'static str, min: &'static str, step: Option<&'static str>| {
            let mut v =
                vec![("SLURM_ARRAY_TASK_ID", id), ("SLURM_ARRAY_TASK_MIN", min), ("SLURM_ARRAY_TASK_COUNT", "4")];
            v.extend(step.map(|s| ("SLURM_ARRAY_TASK_STEP", s)));
            scheduler_shard(&env(&v)).map(|s| s.map(|s| s.shard.to_string()))
        };
        assert_eq!(slurm("0", "0", None).unwrap().as_deref(), Some("1/4"));
        assert_eq!(slurm("4", "1", Some("1")).unwrap().as_deref(), Some("4/4"));
        assert_eq!(slurm("6", "0", Some("2")).unwrap().as_deref(), Some("4/4"));
        for (id, min, step) in [("5", "1", None), ("0", "1", None), ("3", "0", Some("2"))] {
            let e = slurm(id, min, step).unwrap_err().to_string();
            assert!(e.contains(&format!("SLURM_ARRAY_TASK_ID={id}")) && e.contains("--shard K/N"), "{e}");
        }
        let k8s = [("JOB_COMPLETION_INDEX", "2"), (SHARD_COUNT_VAR, "3")];
        let s = scheduler_shard(&env(&k8s)).unwrap().unwrap();
        assert_eq!(
            (s.shard, s.source.as_str()),
            (Shard { index: 3, count: 3 }, "JOB_COMPLETION_INDEX=2 TOUCHDOWN_SHARD_COUNT=3")
        );
        let e = scheduler_shard(&env(&k8s[..1])).unwrap_err().to_string();
        assert!(e.contains("TOUCHDOWN_SHARD_COUNT is not set"), "{e}");
        assert_eq!(scheduler_shard(&env(&[])).unwrap(), None);
    }

    #[test]
    fn scheduler_indices_past_the_last_shard_number_are_refused() {
        let max = u64::MAX.to_string();
        let over = "18446744073709551616";
        let k8s = |index: &str| {
            scheduler_shard(&env(&[("JOB_COMPLETION_INDEX", index), (SHARD_COUNT_VAR, "4")])).unwrap_err().to_string()
        };
        for index in [max.as_str(), over] {
            let e = k8s(index);
            assert!(e.contains(&format!("JOB_COMPLETION_INDEX={index} is too large")), "{e}");
        }
        let slurm = |id: &str, count: &str| {
            let vars = [("SLURM_ARRAY_TASK_ID", id), ("SLURM_ARRAY_TASK_MIN", "0"), ("SLURM_ARRAY_TASK_COUNT", count)];
            scheduler_shard(&env(&vars)).unwrap_err().to_string()
        };
        for id in [max.as_str(), over] {
            let e = slurm(id, "4");
            assert!(e.contains(&format!("SLURM_ARRAY_TASK_ID={id} is too large")), "{e}");
        }
        let e = slurm("0", over);
        assert!(e.contains(&format!("SLURM_ARRAY_TASK_COUNT={over} is too large")), "{e}");
    }

    #[test]
    fn bad_shards_say_why() {
        for (arg, msg) in [("3", "expected K/N"), ("a/3", "K must be"), ("1/x", "N must be"), ("1/0", "at least 1")] {
            let e = Shard::parse(arg).unwrap_err().to_string();
            assert!(e.starts_with(&format!("--shard {arg}: ")) && e.contains(msg), "{e}");
        }
    }
}
