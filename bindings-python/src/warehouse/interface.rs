//! The world interface in Python: an observation or a command is a dict with exactly the fields
//! of Rust's `Observation` / `Command` (`pass_through::world`), checked key by key, so that a
//! second world (MuJoCo) written in Python hands the executor what the Rust simulator would.
//!
//! Observation: `{"robot": int, "time": float, "odometry": (x, y, yaw), "bumper": bool,
//! "scan": None | {"angle_min", "angle_increment", "range_min", "range_max": float, "ranges":
//! numpy float32 (n,)}}`, ranges in the robot frame with +inf for no return and 0.0 for a
//! dropped beam. Command: `{"robot": int, "linear": float, "angular": float}`.

use del_grid::scan::LaserScan;
use del_grid::Pose2;
use numpy::PyArray1;
use pass_through::world::{Command, Observation, RobotId, Twist};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList};

use crate::arrays;
use crate::error::{Error, Result};
use crate::steps::type_name;

const OBSERVATION_KEYS: [&str; 5] = ["robot", "time", "odometry", "bumper", "scan"];
const SCAN_KEYS: [&str; 5] = [
    "angle_min",
    "angle_increment",
    "range_min",
    "range_max",
    "ranges",
];
const COMMAND_KEYS: [&str; 3] = ["robot", "linear", "angular"];

/// `value` as a dict whose keys are exactly `keys`: a missing key and an unknown one are
/// refused by name (an unknown key is a misspelt one: ignoring it would lose what it carried).
fn dict<'a, 'py>(
    value: &'a Bound<'py, PyAny>,
    what: &str,
    keys: &[&str],
) -> Result<&'a Bound<'py, PyDict>> {
    let d = value.cast::<PyDict>().map_err(|_| {
        Error::Type(format!(
            "{what}: expected a dict with keys {}, got {}",
            keys.join(", "),
            type_name(value)
        ))
    })?;
    for key in keys {
        if !d.contains(key)? {
            return Err(Error::Value(format!("{what}: missing key {key:?}")));
        }
    }
    if d.len() != keys.len() {
        for (key, _) in d.iter() {
            let known = key
                .extract::<String>()
                .is_ok_and(|k| keys.contains(&k.as_str()));
            if !known {
                return Err(Error::Value(format!(
                    "{what}: unknown key {} (the keys are {})",
                    key.repr()
                        .map_or_else(|_| "?".to_owned(), |r| r.to_string()),
                    keys.join(", ")
                )));
            }
        }
    }
    Ok(d)
}

fn item<'py>(d: &Bound<'py, PyDict>, key: &str) -> Result<Bound<'py, PyAny>> {
    d.get_item(key)?
        .ok_or_else(|| Error::Value(format!("missing key {key:?}")))
}

/// A finite float (an int is accepted; a bool or a string is not).
fn number(value: &Bound<'_, PyAny>, what: &str) -> Result<f64> {
    let is_number = value.is_instance_of::<PyFloat>()
        || (value.is_instance_of::<PyInt>() && !value.is_instance_of::<PyBool>())
        || value.hasattr("__float__")? && !value.is_instance_of::<PyBool>();
    if !is_number {
        return Err(Error::Type(format!(
            "{what}: expected a float, got {}",
            type_name(value)
        )));
    }
    let v: f64 = value.extract()?;
    if !v.is_finite() {
        return Err(Error::Value(format!("{what}: {v} is not finite")));
    }
    Ok(v)
}

/// A robot index below `robots`.
fn robot(value: &Bound<'_, PyAny>, what: &str, robots: usize) -> Result<RobotId> {
    if !value.is_instance_of::<PyInt>() || value.is_instance_of::<PyBool>() {
        return Err(Error::Type(format!(
            "{what}: expected a robot index (int), got {}",
            type_name(value)
        )));
    }
    let i: i64 = value.extract()?;
    if !(0..robots as i64).contains(&i) {
        return Err(Error::Value(format!(
            "{what}: {i} is not a robot index (there are {robots} robots, 0..{})",
            robots.saturating_sub(1)
        )));
    }
    Ok(RobotId::new(i as u32))
}

fn pose(value: &Bound<'_, PyAny>, what: &str) -> Result<Pose2> {
    let items: Vec<Bound<'_, PyAny>> = match value.try_iter() {
        Ok(iter) if !value.is_instance_of::<pyo3::types::PyString>() => {
            iter.collect::<PyResult<_>>()?
        }
        _ => {
            return Err(Error::Type(format!(
                "{what}: expected (x, y, yaw), got {}",
                type_name(value)
            )))
        }
    };
    if items.len() != 3 {
        return Err(Error::Value(format!(
            "{what}: expected (x, y, yaw), got {} values",
            items.len()
        )));
    }
    Ok(Pose2::new(
        number(&items[0], &format!("{what}[0] (x)"))?,
        number(&items[1], &format!("{what}[1] (y)"))?,
        number(&items[2], &format!("{what}[2] (yaw)"))?,
    ))
}

fn scan(value: &Bound<'_, PyAny>, what: &str) -> Result<LaserScan> {
    let d = dict(value, what, &SCAN_KEYS)?;
    let field = |key: &str| -> Result<f64> { number(&item(d, key)?, &format!("{what}[{key:?}]")) };
    let (angle_min, angle_increment) = (field("angle_min")?, field("angle_increment")?);
    let (range_min, range_max) = (field("range_min")?, field("range_max")?);
    let ranges = item(d, "ranges")?;
    let ranges = arrays::read_with(
        &ranges,
        &format!("{what}[\"ranges\"]"),
        "float32",
        &[1],
        |_, values: &[f32]| values.to_vec(),
    )?;
    LaserScan::new(angle_min, angle_increment, range_min, range_max, ranges)
        .map_err(|e| Error::Value(format!("{what}: {e}")))
}

/// One observation dict, for a world of `robots` robots.
pub fn observation(value: &Bound<'_, PyAny>, what: &str, robots: usize) -> Result<Observation> {
    let d = dict(value, what, &OBSERVATION_KEYS)?;
    let bumper = item(d, "bumper")?;
    // Python's bool or numpy's (`numpy.bool_`, `numpy.bool`); an int is not a bumper reading.
    let numpy_bool = matches!(type_name(&bumper).as_str(), "bool_" | "bool");
    if !bumper.is_instance_of::<PyBool>() && !numpy_bool {
        return Err(Error::Type(format!(
            "{what}[\"bumper\"]: expected a bool, got {}",
            type_name(&bumper)
        )));
    }
    let bumper = bumper.is_truthy()?;
    let time = number(&item(d, "time")?, &format!("{what}[\"time\"]"))?;
    if time < 0.0 {
        return Err(Error::Value(format!(
            "{what}[\"time\"]: {time} s is before the start of the run"
        )));
    }
    let scan_value = item(d, "scan")?;
    Ok(Observation {
        robot: robot(&item(d, "robot")?, &format!("{what}[\"robot\"]"), robots)?,
        time,
        odometry: pose(&item(d, "odometry")?, &format!("{what}[\"odometry\"]"))?,
        scan: if scan_value.is_none() {
            None
        } else {
            Some(scan(&scan_value, &format!("{what}[\"scan\"]"))?)
        },
        bumper,
    })
}

/// A list of observation dicts, at most one per robot.
pub fn observations(value: &Bound<'_, PyAny>, robots: usize) -> Result<Vec<Observation>> {
    let list = sequence(value, "observations")?;
    let mut seen = vec![false; robots];
    list.iter()
        .enumerate()
        .map(|(k, o)| {
            let o = observation(o, &format!("observations[{k}]"), robots)?;
            if std::mem::replace(&mut seen[o.robot.index()], true) {
                return Err(Error::Value(format!(
                    "observations[{k}][\"robot\"]: robot {} is observed twice in one step",
                    o.robot.index()
                )));
            }
            Ok(o)
        })
        .collect()
}

/// One command dict, for a world of `robots` robots.
pub fn command(value: &Bound<'_, PyAny>, what: &str, robots: usize) -> Result<Command> {
    let d = dict(value, what, &COMMAND_KEYS)?;
    Ok(Command {
        robot: robot(&item(d, "robot")?, &format!("{what}[\"robot\"]"), robots)?,
        twist: Twist::new(
            number(&item(d, "linear")?, &format!("{what}[\"linear\"]"))?,
            number(&item(d, "angular")?, &format!("{what}[\"angular\"]"))?,
        ),
    })
}

/// A list of command dicts (two for one robot are refused by the world itself).
pub fn commands(value: &Bound<'_, PyAny>, robots: usize) -> Result<Vec<Command>> {
    sequence(value, "commands")?
        .iter()
        .enumerate()
        .map(|(k, c)| command(c, &format!("commands[{k}]"), robots))
        .collect()
}

fn sequence<'py>(value: &Bound<'py, PyAny>, what: &str) -> Result<Vec<Bound<'py, PyAny>>> {
    if value.is_instance_of::<PyDict>() || value.is_instance_of::<pyo3::types::PyString>() {
        return Err(Error::Type(format!(
            "{what}: expected a list of dicts, got one {} (wrap it in a list)",
            type_name(value)
        )));
    }
    match value.try_iter() {
        Ok(iter) => Ok(iter.collect::<PyResult<_>>()?),
        Err(_) => Err(Error::Type(format!(
            "{what}: expected a list of dicts, got {}",
            type_name(value)
        ))),
    }
}

/// An observation as its dict (the scan's ranges a new float32 array).
pub fn observation_dict<'py>(py: Python<'py>, o: &Observation) -> Result<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("robot", o.robot.index())?;
    d.set_item("time", o.time)?;
    d.set_item("odometry", (o.odometry.x, o.odometry.y, o.odometry.yaw))?;
    d.set_item("bumper", o.bumper)?;
    match &o.scan {
        None => d.set_item("scan", py.None())?,
        Some(s) => {
            let scan = PyDict::new(py);
            scan.set_item("angle_min", s.angle_min())?;
            scan.set_item("angle_increment", s.angle_increment())?;
            scan.set_item("range_min", s.range_min())?;
            scan.set_item("range_max", s.range_max())?;
            scan.set_item("ranges", PyArray1::from_slice(py, s.ranges()))?;
            d.set_item("scan", scan)?;
        }
    }
    Ok(d)
}

/// Observations as a list of dicts.
pub fn observation_list<'py>(py: Python<'py>, list: &[Observation]) -> Result<Bound<'py, PyList>> {
    let items = list
        .iter()
        .map(|o| observation_dict(py, o))
        .collect::<Result<Vec<_>>>()?;
    Ok(PyList::new(py, items)?)
}

/// Commands as a list of dicts.
pub fn command_list<'py>(py: Python<'py>, list: &[Command]) -> Result<Bound<'py, PyList>> {
    let items = list
        .iter()
        .map(|c| {
            let d = PyDict::new(py);
            d.set_item("robot", c.robot.index())?;
            d.set_item("linear", c.twist.linear)?;
            d.set_item("angular", c.twist.angular)?;
            Ok(d)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(PyList::new(py, items)?)
}
