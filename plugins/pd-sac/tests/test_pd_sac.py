"""The pd-sac plugin trains and is evaluated end to end on the smoke budget."""

from benchsuite import plugins, runner


def test_pd_sac_smoke_cell_on_both_protocols():
    spec = plugins.get_algorithm("pd-sac")
    assert spec.interface == "pd" and plugins.suite().plugins["pd-sac"].distribution == "benchsuite-pd-sac"
    for protocol in ("noiseless", "noisy"):
        record = runner.run_cell(runner.Cell("noisy-cartpole-v0", protocol, "pd-sac", "smoke", 0))
        assert record["status"] == "ok", record["error"]
        assert record["interface"] == "pd" and len(record["episodes"]) == 2
        assert record["curve"] and record["hyperparameters"]["policy_kwargs"] == {"net_arch": [64, 64]}
