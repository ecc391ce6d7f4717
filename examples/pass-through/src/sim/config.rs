//! How a simulation runs: its seed, its time steps, and the noise of its sensors. Noise and drift
//! are on by default; [`SimConfig::without_noise`] is for tests that need exact answers.

/// Range noise and dropout of every lidar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LidarNoise {
    /// Standard deviation of the Gaussian noise added to each return, metres.
    pub range_sigma: f64,
    /// Probability that a beam returns nothing valid (reported as 0.0, below `range_min`, as
    /// LDS-01 class scanners report a missing return).
    pub dropout: f64,
}

impl LidarNoise {
    /// No noise: every return is the exact distance.
    pub const NONE: LidarNoise = LidarNoise {
        range_sigma: 0.0,
        dropout: 0.0,
    };
}

impl Default for LidarNoise {
    /// 1 cm of range noise and one beam in a hundred dropped: an LDS-01's datasheet accuracy at
    /// the ranges of a warehouse aisle.
    fn default() -> LidarNoise {
        LidarNoise {
            range_sigma: 0.01,
            dropout: 0.01,
        }
    }
}

/// Wheel odometry's errors: random noise on each wheel's increments and a systematic bias.
///
/// Each robot's bias is fixed for the run: its wheels' scale errors are
/// `±scale_bias ∓ yaw_bias / 2` (left) and `±scale_bias ± yaw_bias / 2` (right), the signs drawn
/// once from the seed. A scale error makes distances long or short; the difference between the
/// wheels makes the heading drift by `yaw_bias / wheel_base` radians per metre driven, which is
/// what bends a long straight drive (Section 8's carrier).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OdometryNoise {
    /// Standard deviation of each wheel's increment per square-root metre it rolls
    /// (σ = wheel_sigma · √|d| for an increment d: a random walk in distance).
    pub wheel_sigma: f64,
    /// Magnitude of the common scale error of both wheels (0.005 = 0.5 %).
    pub scale_bias: f64,
    /// The difference between the right and the left wheel's scale errors.
    pub yaw_bias: f64,
}

impl OdometryNoise {
    /// No noise and no bias: odometry is ground truth.
    pub const NONE: OdometryNoise = OdometryNoise {
        wheel_sigma: 0.0,
        scale_bias: 0.0,
        yaw_bias: 0.0,
    };
}

impl OdometryNoise {
    /// The report's drifted carrier (Section 8, `--drift`): the default noise with the wheels
    /// 0.1 % apart, so that the carrier (0.4 m wheel base) drifts 2.5 mrad per metre driven.
    pub fn drifted() -> OdometryNoise {
        OdometryNoise {
            yaw_bias: 0.001,
            ..OdometryNoise::default()
        }
    }
}

impl Default for OdometryNoise {
    /// 2 mm per √m on each wheel, a 0.5 % scale error and a 0.05 % difference between the
    /// wheels: the carrier (0.4 m wheel base) drifts 1.25 mrad per metre, 4.3° over the 60 m
    /// drive, several metres sideways without correction.
    fn default() -> OdometryNoise {
        OdometryNoise {
            wheel_sigma: 0.002,
            scale_bias: 0.005,
            yaw_bias: 0.0005,
        }
    }
}

/// A simulation's settings, by value (`SimConfig::new().with_seed(7)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    pub(crate) seed: u64,
    pub(crate) control_period: f64,
    pub(crate) physics_steps: u32,
    pub(crate) lidar: LidarNoise,
    pub(crate) odometry: OdometryNoise,
}

impl Default for SimConfig {
    fn default() -> SimConfig {
        SimConfig::new()
    }
}

impl SimConfig {
    /// Seed 0, a 50 ms control period of five 10 ms physics steps, default noise and drift.
    pub fn new() -> SimConfig {
        SimConfig {
            seed: 0,
            control_period: 0.05,
            physics_steps: 5,
            lidar: LidarNoise::default(),
            odometry: OdometryNoise::default(),
        }
    }

    /// The seed every random draw of the run derives from.
    pub fn with_seed(mut self, seed: u64) -> SimConfig {
        self.seed = seed;
        self
    }

    /// The period of one [`crate::world::World::step`], seconds (the lidar's period must be a
    /// whole number of them; checked when the simulator is built).
    pub fn with_control_period(mut self, seconds: f64) -> SimConfig {
        self.control_period = seconds;
        self
    }

    /// How many physics steps one control period is cut into (motion and collisions are
    /// resolved per physics step).
    pub fn with_physics_steps(mut self, steps: u32) -> SimConfig {
        self.physics_steps = steps;
        self
    }

    /// The lidars' noise.
    pub fn with_lidar_noise(mut self, noise: LidarNoise) -> SimConfig {
        self.lidar = noise;
        self
    }

    /// The odometry's noise and bias.
    pub fn with_odometry_noise(mut self, noise: OdometryNoise) -> SimConfig {
        self.odometry = noise;
        self
    }

    /// Exact sensors: no lidar noise, no dropout, odometry equal to ground truth.
    pub fn without_noise(self) -> SimConfig {
        self.with_lidar_noise(LidarNoise::NONE)
            .with_odometry_noise(OdometryNoise::NONE)
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The control period, seconds.
    pub fn control_period(&self) -> f64 {
        self.control_period
    }

    /// The physics step, seconds.
    pub fn physics_step(&self) -> f64 {
        self.control_period / f64::from(self.physics_steps.max(1))
    }

    /// The lidars' noise.
    pub fn lidar_noise(&self) -> LidarNoise {
        self.lidar
    }

    /// The odometry's noise.
    pub fn odometry_noise(&self) -> OdometryNoise {
        self.odometry
    }
}
