"""Every value a notebook hands to another process pickles and comes back equal: policies
(their JSON), tasks (their ground JSON, delkit's extension keeping the atom names), states
(their task and worlds), verdicts, occupancy grids (numpy), readings and knowledge maps; the
immutable ones copy as themselves, a knowledge map copies into an independent map."""

import copy
import json
import multiprocessing
import pickle

import numpy as np
import pytest

import delkit
from conftest import SHARED
from delkit.grid import KnowledgeMap, OccupancyGrid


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

# Section 5's private sequence (the carrier's knowledge is vacuous at step 4).
PRIVATE_SEQUENCE = [
    "survey_east_t3:e-shut",
    "share-shut_east_west_t3",
    "share-shut_west_carrier_t3",
    "cross_carrier_t1",
]


def round_trip(value):
    return pickle.loads(pickle.dumps(value))


def test_a_task_pickles_through_its_ground_json_and_comes_back_equal(task, private_task):
    for original in [task, private_task]:
        back = round_trip(original)
        assert back == original and back is not original and hash(back) == hash(original)
        assert (back.domain, back.problem, back.goal) == (
            original.domain,
            original.problem,
            original.goal,
        )
        assert back.atoms == original.atoms and back.agents == original.agents
        assert back.actions == original.actions
        for action in original.actions:
            assert back.events(action) == original.events(action)
        # The copy plans the same policy and answers formulas over the same atom names.
        assert back.plan() == original.plan()
        assert back.initial_state().holds("open(t2)") == original.initial_state().holds("open(t2)")
    assert task != private_task and task != "task"


def test_a_task_reads_back_from_its_ground_json_text(task):
    text = task.to_ground_json()
    document = json.loads(text)
    assert "open_t2" in document["language"]["atoms"]
    assert {"predicate": "open", "args": ["t2"]} in document["delkit"]["atoms"]
    assert delkit.Task.from_ground_json(text) == task
    with pytest.raises(delkit.ParseError, match="ground JSON"):
        delkit.Task.from_ground_json("{}")


def test_a_corpus_task_pickles(tmp_path):
    coin = SHARED / "epddl" / "ground-json" / "Coin-in-the-Box__problem_1.json"
    if not coin.exists():
        pytest.skip("the shared EPDDL corpus is not beside the repository")
    task = delkit.load_ground_json(coin)
    back = round_trip(task)
    assert back == task and back.atoms == task.atoms
    assert back.plan().to_json() == task.plan().to_json()


def test_a_state_pickles_with_its_task_and_comes_back_equal(task, private_task):
    for state in [
        task.initial_state(),
        task.state_after(["survey_east_t3"]),
        task.state_after(["survey_east_t3:e-shut", "share-shut_east_carrier_t3"]),
        private_task.state_after(PRIVATE_SEQUENCE[:3]),
    ]:
        back = round_trip(state)
        assert back == state and hash(back) == hash(state)
        assert back.label == state.label and back.world_names == state.world_names
        assert back.designated_worlds == state.designated_worlds
        for w in range(state.worlds):
            assert back.true_atoms(w) == state.true_atoms(w)
        assert back.knowledge_table("open") == state.knowledge_table("open")
        assert back.vacuity() == state.vacuity() and back.is_s5() == state.is_s5()
        assert back.to_dot() == state.to_dot()
    # Equality is of the model: another state of the same task differs.
    assert task.initial_state() == task.initial_state()
    assert task.initial_state() != task.state_after(["survey_east_t3:e-shut"])
    assert task.initial_state() != private_task.initial_state()


def test_a_state_that_does_not_fit_its_task_is_refused(task):
    state = task.initial_state()
    rebuild, (t, worlds, edges, designated, label) = state.__reduce__()
    with pytest.raises(ValueError, match="atom"):
        rebuild(t, [(worlds[0][0], [10_000])], edges, designated, label)
    with pytest.raises(ValueError, match="world"):
        rebuild(t, worlds, edges, [len(worlds)], label)
    with pytest.raises(ValueError, match="relations"):
        rebuild(t, worlds, edges[:-1], designated, label)


def test_a_validation_pickles(private_task):
    verdict = private_task.validate(PRIVATE_SEQUENCE)
    assert not verdict.valid and verdict.vacuous
    back = round_trip(verdict)
    assert back == verdict and hash(back) == hash(verdict) and repr(back) == repr(verdict)
    assert back.vacuous == verdict.vacuous and back.reason == verdict.reason
    assert back != private_task.validate(PRIVATE_SEQUENCE, lenient=True)


def test_a_policy_compares_by_its_plan(task):
    policy = task.plan()
    assert policy == task.plan() and hash(policy) == hash(task.plan())
    assert policy == delkit.Policy.from_json(policy.to_json())
    # The empty plan (the goal holds initially) is another one.
    empty = delkit.Policy.from_json(json.dumps({"root": None, "nodes": []}))
    assert empty != policy and empty.nodes == 0 and policy != policy.to_json()


def knowledge_map():
    data = np.full((3, 4), -1, dtype=np.int8)
    data[0, :2] = 0
    mine = OccupancyGrid.from_numpy(data, 0.1, (0.5, -0.5, 0.0))
    sent = np.full((3, 4), -1, dtype=np.int8)
    sent[0, 1], sent[2, 3] = 100, 0
    k = KnowledgeMap(mine)
    k.add_source("scout")
    k.add_source("carrier")
    k.merge("scout", mine)
    k.merge("carrier", OccupancyGrid.from_numpy(sent, 0.1, (0.5, -0.5, 0.0)))
    mask = np.zeros((3, 4), dtype=bool)
    mask[0, :] = True
    k.add_region("corridor", mask)
    return k


def test_a_knowledge_map_pickles_and_copies():
    k = knowledge_map()
    back = round_trip(k)
    assert back == k and back.sources == k.sources and back.regions == k.regions
    assert back.fused() == k.fused() and back.layer("carrier") == k.layer("carrier")
    assert back.contradictions()["count"] == k.contradictions()["count"] == 1
    assert np.array_equal(back.contradictions()["mask"], k.contradictions()["mask"])
    assert back.read("corridor") == k.read("corridor")
    for copied in [copy.copy(k), copy.deepcopy(k)]:
        assert copied == k and copied is not k
        copied.add_source("third")
        assert copied != k and k.sources == ["scout", "carrier"]


def test_a_reading_pickles():
    reading = knowledge_map().read("corridor")
    back = round_trip(reading)
    assert back == reading and hash(back) == hash(reading) and repr(back) == repr(reading)
    assert back.verdict == "blocked"


def test_immutable_values_copy_as_themselves(task):
    grid = OccupancyGrid.unknown(3, 2, 0.05)
    for value in [task, task.initial_state(), task.plan(), task.validate(task.plan()), grid]:
        assert copy.copy(value) is value and copy.deepcopy(value) is value
    # Inside a container, deepcopy still gives equal values.
    nested = copy.deepcopy({"task": task, "states": [task.initial_state()]})
    assert nested["task"] == task and nested["states"][0] == task.initial_state()


def plan_nodes(task):
    return task.plan().nodes


def test_tasks_travel_to_worker_processes(task, private_task):
    # What a notebook's multiprocessing pool does: pickle the task into each worker.
    context = multiprocessing.get_context("spawn")
    with context.Pool(2) as pool:
        assert pool.map(plan_nodes, [task, task]) == [9, 9]


def test_states_of_one_task_pickle_it_once(task):
    states = [
        task.initial_state(),
        *task.initial_state().apply("survey_east_t3"),
        task.state_after(["survey_east_t3:e-shut", "share-shut_east_carrier_t3"]),
    ]
    assert len(states) == 4 and all(s.task is task for s in states)
    data = pickle.dumps(states)
    assert data.count(b"planning-task-info") == 1
    back = pickle.loads(data)
    assert back == states
    assert all(s.task is back[0].task for s in back) and back[0].task == task
    # A state of the copy's task applies the copy's actions.
    assert back[0].apply("survey_east_t3", "e-shut") == states[0].apply("survey_east_t3", "e-shut")
