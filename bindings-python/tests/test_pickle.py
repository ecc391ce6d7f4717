"""Policies and occupancy grids pickle (through their JSON and numpy forms) and come back equal."""

import pickle

import numpy as np
import pytest

import delkit
from delkit.grid import OccupancyGrid


def test_a_policy_pickles(task):
    policy = task.plan()
    back = pickle.loads(pickle.dumps(policy))
    assert (back.nodes, back.depth, back.leaves) == (9, 5, 3)
    assert back.branches() == policy.branches() and back.to_json() == policy.to_json()
    assert back.stats == policy.stats and repr(back) == repr(policy)
    assert task.validate(back).valid


def test_a_policy_from_json(task):
    policy = task.plan()
    again = delkit.Policy.from_json(policy.to_json())
    assert again.branches() == policy.branches()
    assert again.stats["strategy"] == "json" and again.stats["expansions"] == 0
    with pytest.raises(delkit.ParseError, match="policy JSON"):
        delkit.Policy.from_json('{"root": 0}')
    with pytest.raises(delkit.ParseError, match="policy JSON"):
        delkit.Policy.from_json("not json")


def test_an_occupancy_grid_pickles():
    data = np.full((4, 6), -1, dtype=np.int8)
    data[1, 2], data[3, 5] = 100, 0
    grid = OccupancyGrid.from_numpy(data, 0.05, origin=(-1.5, 2.0, 0.25))
    back = pickle.loads(pickle.dumps(grid))
    assert back == grid and back.origin == grid.origin and back.resolution == grid.resolution
    assert np.array_equal(back.to_numpy(), data)
