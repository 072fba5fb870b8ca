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


@pytest.mark.parametrize(
    ("changes", "field", "message"),
    [
        ({"seed": -5}, "scenario.seed", "must be an integer in [0, 2**63), got -5"),
        ({"seed": 2**63}, "scenario.seed", "must be an integer in [0, 2**63), got 9223372036"),
        ({"seed": 1.5}, "scenario.seed", "must be an integer in [0, 2**63), got 1.5"),
        ({"name": "../x"}, "scenario.name", "'/' not allowed, got '../x'"),
        ({"name": ".."}, "scenario.name", "a leading or trailing dot or space not allowed"),
        ({"name": "a\\b"}, "scenario.name", "'\\\\' not allowed"),
        ({"name": ""}, "scenario.name", "must be 1 to 100 characters"),
    ],
)
def test_plan_and_run_check_a_replaced_seed_and_name(
    changes: dict, field: str, message: str
) -> None:
    import dataclasses

    from antpath.errors import ConfigError

    scenario = dataclasses.replace(antpath.load_scenario("paper_table1", overrides=TINY), **changes)
    for call in (antpath.plan, antpath.run):
        with pytest.raises(ConfigError) as info:
            call(scenario)
        assert info.value.field == field and message in info.value.message, info.value


@pytest.mark.parametrize("simulate", ["no", 1, None])
def test_run_refuses_a_simulate_that_is_not_a_bool(simulate: object) -> None:
    from antpath.errors import ConfigError

    scenario = antpath.load_scenario("paper_table1", overrides=TINY)
    with pytest.raises(ConfigError, match=r"^simulate: must be True or False, got "):
        antpath.run(scenario, simulate=simulate)  # type: ignore[arg-type]


def test_plan_refuses_what_is_no_scenario() -> None:
    from antpath.errors import ConfigError

    with pytest.raises(ConfigError, match=r"^scenario: must be a Scenario .*, got 42$"):
        antpath.plan(42)  # type: ignore[arg-type]
