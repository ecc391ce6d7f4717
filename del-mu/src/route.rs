//! Witness routes: from a cell of a least fixed point's region down to stage 1, one grid move
//! at a time, each to a cell of the previous stage.

use crate::error::{ResultError, ResultErrorKind};
use crate::result::{FixedPointKind, MuResult};

pub(crate) fn route<Region: AsRef<[bool]>, Stages: AsRef<[i32]>>(
    result: &MuResult<Region, Stages>,
    world: usize,
    x: usize,
    y: usize,
) -> Result<Vec<(usize, usize)>, ResultError> {
    let layout = &result.layout;
    if world >= layout.num_worlds || x >= layout.width || y >= layout.height {
        return Err(ResultError::new(
            ResultErrorKind::OutOfRange,
            format!("cell ({x}, {y}) of world {world}"),
        ));
    }
    if result.kind != Some(FixedPointKind::Least) {
        return Err(ResultError::new(
            ResultErrorKind::NotLeastFixedPoint,
            "route",
        ));
    }
    let Some(mut stage) = result.stage(world, x, y) else {
        return Err(ResultError::new(
            ResultErrorKind::NotInRegion,
            format!("cell ({x}, {y}) of world {world}"),
        ));
    };
    let mut here = (x, y);
    let mut path = vec![here];
    while stage > 1 {
        let next = result.connectivity.moves().iter().find_map(|&(dx, dy)| {
            let nx = here.0.checked_add_signed(dx as isize)?;
            let ny = here.1.checked_add_signed(dy as isize)?;
            (result.stage(world, nx, ny) == Some(stage - 1)).then_some((nx, ny))
        });
        let Some(next) = next else {
            return Err(ResultError::new(
                ResultErrorKind::NoDecreasingNeighbour,
                format!(
                    "cell ({}, {}) of stage {stage} in world {world}",
                    here.0, here.1
                ),
            ));
        };
        here = next;
        stage -= 1;
        path.push(here);
    }
    Ok(path)
}
