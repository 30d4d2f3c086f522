"""The sac plugin trains and is evaluated end to end on the smoke budget."""

from benchsuite import plugins
from benchsuite.testing import run_smoke


def test_sac_smoke_cells_on_every_protocol():
    assert plugins.suite().plugins["sac"].distribution == "benchsuite-sac"
    for record in run_smoke("sac"):
        assert record["interface"] == "direct" and len(record["episodes"]) == 2 and record["curve"]
        assert record["hyperparameters"]["policy_kwargs"] == {"net_arch": [64, 64]}
