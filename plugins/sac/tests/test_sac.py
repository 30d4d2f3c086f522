"""The sac plugin trains and is evaluated end to end on the smoke budget."""

from benchsuite import plugins, runner


def test_sac_smoke_cell_on_both_protocols():
    spec = plugins.get_algorithm("sac")
    assert spec.interface == "direct" and plugins.suite().plugins["sac"].distribution == "benchsuite-sac"
    for protocol in ("noiseless", "noisy"):
        record = runner.run_cell(runner.Cell("noisy-cartpole-v0", protocol, "sac", "smoke", 0))
        assert record["status"] == "ok", record["error"]
        assert record["interface"] == "direct" and len(record["episodes"]) == 2
        assert record["curve"] and record["hyperparameters"]["policy_kwargs"] == {"net_arch": [64, 64]}
