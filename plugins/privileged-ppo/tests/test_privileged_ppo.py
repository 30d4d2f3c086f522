"""privileged-ppo trains and is evaluated on the privileged regime; it cannot run where none is offered."""

from benchsuite import plugins
from benchsuite.testing import run_smoke


def test_privileged_ppo_smoke_cell_on_cheetah_train_to_test():
    (record,) = run_smoke("privileged-ppo", task="cheetah-v0", protocols=["train-to-test"])
    assert record["regime"] == "privileged" and record["hyperparameters"]["normalize"] is True


def test_privileged_ppo_is_incompatible_with_the_cartpole():
    reason = plugins.get_algorithm("privileged-ppo").compatible(plugins.get_task("noisy-cartpole-v0"))
    assert "'privileged' regime" in reason
