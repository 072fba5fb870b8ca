"""The Python API (antpath.load_scenario / plan / run): typed results and run status."""

from __future__ import annotations

import pytest

import antpath

TINY = ["planner.ants=4", "planner.iterations=5"]


def test_plan_and_run_agree_with_each_other() -> None:
    scenario = antpath.load_scenario("paper_table1", overrides=TINY)
    plan = antpath.plan(scenario)
    run = antpath.run(scenario)
    assert plan.solved and run.plan.cost == plan.cost
    assert run.status == "reached" and run.to_dict()["tracking"]["status"] == "reached"


def test_status_without_a_drive_says_why() -> None:
    scenario = antpath.load_scenario("paper_table1", overrides=TINY)
    assert antpath.run(scenario, simulate=False).status == "not_driven"
    # the goal (40, 40) is a corner: threats on its three neighbours leave no way in
    ring = "map.threats=[[38, 40], [40, 38], [38, 38]]"
    walled = antpath.load_scenario("paper_table1", overrides=[*TINY, ring])
    run = antpath.run(walled)
    if run.plan.solved:  # pragma: no cover - the ring must close the goal
        pytest.fail("the threat ring around the goal left a path")
    assert run.status == "no_path"


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"overrides": "cost.weight=0.5"}, "overrides"),  # a string, not a list of them
        ({"overrides": [3]}, "overrides"),
        ({"overrides": None}, "overrides"),
        ({"seed": 1.5}, "seed"),
        ({"seed": True}, "seed"),
    ],
)
def test_load_scenario_names_a_bad_argument_not_the_file(kwargs: dict, key: str) -> None:
    from antpath.scenarios import ScenarioError

    with pytest.raises(ScenarioError) as info:
        antpath.load_scenario("paper_table1", **kwargs)
    assert info.value.source == "load_scenario" and info.value.key == key
    assert str(info.value).startswith(f"load_scenario: {key}: must be")
