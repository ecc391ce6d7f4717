//! Where a mission's wall time goes: planning (AO*), SLAM (every scan matched and integrated),
//! fusion (own maps taken into knowledge maps, exchanges merged), μ (every evaluation of W) and
//! navigation (costmaps, A* and the follower), each measured around the code that does it.

use std::time::{Duration, Instant};

use serde::Serialize;

/// Seconds of wall time a mission spent in each of its parts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    /// Strict AO* on the EPDDL problem.
    pub planning_s: f64,
    /// Every robot's scan matching and integration.
    pub slam_s: f64,
    /// Own maps taken into knowledge maps, and the exchanges' merges.
    pub fusion_s: f64,
    /// Every evaluation of W by del-mu.
    pub mu_s: f64,
    /// Navigation maps, global plans and path following, less the fusion they trigger.
    pub navigation_s: f64,
}

impl Timings {
    /// The seconds of every part, named as in the closing report.
    pub fn parts(&self) -> [(&'static str, f64); 5] {
        [
            ("planning", self.planning_s),
            ("slam", self.slam_s),
            ("fusion", self.fusion_s),
            ("mu", self.mu_s),
            ("navigation", self.navigation_s),
        ]
    }

    /// The seconds measured in the parts together.
    pub fn total(&self) -> f64 {
        self.parts().iter().map(|(_, s)| s).sum()
    }

    /// Each part's share of `wall_s`, and `rest` for what no part measured (the world itself:
    /// the simulator, or MuJoCo and Python; and the executor's own bookkeeping).
    pub fn shares(&self, wall_s: f64) -> Vec<(&'static str, f64)> {
        let wall = wall_s.max(self.total()).max(f64::MIN_POSITIVE);
        let mut shares: Vec<(&'static str, f64)> =
            self.parts().iter().map(|&(n, s)| (n, s / wall)).collect();
        shares.push(("rest", (wall - self.total()) / wall));
        shares
    }

    /// The sum of two measurements, part by part.
    pub fn plus(&self, other: &Timings) -> Timings {
        Timings {
            planning_s: self.planning_s + other.planning_s,
            slam_s: self.slam_s + other.slam_s,
            fusion_s: self.fusion_s + other.fusion_s,
            mu_s: self.mu_s + other.mu_s,
            navigation_s: self.navigation_s + other.navigation_s,
        }
    }
}

/// Runs `f`, adding its wall time to `into`.
pub(crate) fn timed<T>(into: &mut Duration, f: impl FnOnce() -> T) -> T {
    let started = Instant::now();
    let value = f();
    *into += started.elapsed();
    value
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_add_up_to_one_with_the_rest() {
        let t = Timings {
            planning_s: 0.5,
            slam_s: 2.0,
            fusion_s: 0.5,
            mu_s: 1.0,
            navigation_s: 1.0,
        };
        let shares = t.shares(10.0);
        assert_eq!(shares.len(), 6);
        assert!((shares.iter().map(|s| s.1).sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(shares[1], ("slam", 0.2));
        assert_eq!(shares[5].0, "rest");
        assert!((shares[5].1 - 0.5).abs() < 1e-12);
        // A wall time shorter than the parts (a caller's clock) never gives a negative rest.
        assert!(t.shares(1.0)[5].1.abs() < 1e-12);
    }
}
