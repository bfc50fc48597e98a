//! Shards: which runs of a study's plan a process does.

use serde::{Deserialize, Serialize};

use crate::Error;

/// Which runs of a study this process does: those with `index % count == index_of_shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 0-based (`--shard i/n` takes 1-based `i`).
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// Parses `i/n` with 1 <= i <= n.
    pub fn parse(text: &str) -> Result<Self, Error> {
        let bad = || Error::InvalidValue {
            field: "--shard".into(),
            reason: format!("`{text}` is not i/n with 1 <= i <= n"),
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let i: usize = i.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if i == 0 || n == 0 || i > n {
            return Err(bad());
        }
        Ok(Shard {
            index: i - 1,
            count: n,
        })
    }

    /// True if this shard runs the spec at `index` of the plan.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_parse_works() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 1, count: 3 });
        assert!(Shard::parse("0/3").is_err());
        assert!(Shard::parse("4/3").is_err());
        assert!(Shard::parse("x").is_err());
        let s = [Shard::parse("1/2").unwrap(), Shard::parse("2/2").unwrap()];
        for i in 0..10 {
            assert_eq!(s.iter().filter(|s| s.owns(i)).count(), 1);
        }
    }
}
