"""Shared fixtures: the repository's paths and the report's two tasks."""

from pathlib import Path

import pytest

import delkit

REPO = Path(__file__).resolve().parents[2]
EPDDL = REPO / "examples" / "pass-through" / "epddl"
SHARED = REPO.parent / "shared"
LAYOUT = REPO / "examples" / "pass-through" / "layout" / "warehouse.toml"


@pytest.fixture(scope="session")
def task():
    """The pass-through domain with semi-private exchanges (Figure 1, Table 2)."""
    return delkit.load(EPDDL / "domain.epddl", EPDDL / "problem.epddl")


@pytest.fixture(scope="session")
def private_task():
    """The private variant of Section 5 (Table 3)."""
    return delkit.load(EPDDL / "domain-private.epddl", EPDDL / "problem-private.epddl")
