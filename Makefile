# `make run`: set up .venv and run the main job on the embedded default store.
# `make test`: the same set-up, then the whole test suite.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PLUGINS := $(sort $(dir $(wildcard plugins/*/pyproject.toml)))
STAMP := $(VENV)/.installed
TASK ?= noisy-cartpole-v0
RUN_STORE := .benchsuite/results.sqlite
RUN_OUT := .benchsuite/leaderboard

.PHONY: setup run test bench bench-save leaderboard clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt $(addsuffix pyproject.toml,$(PLUGINS))
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e '.[sb3,test]' $(addprefix -e ,$(PLUGINS))
	touch $@

# A real evaluation on the CPU-scale budget: both protocols, the references and both SAC variants.
run: setup
	$(BIN)/benchsuite evaluate --task $(TASK) --plugin random,lqr,lqg,sac,pd-sac --budget default \
		--workers 2 --store $(RUN_STORE)
	$(BIN)/benchsuite leaderboard --store $(RUN_STORE) --out $(RUN_OUT)
	@echo "Leaderboard: $(RUN_OUT)/README.md (committed results plus this run)"

test: setup
	$(BIN)/python -m pytest -n 2 --dist loadgroup -q

# Speed ratios for one task; compared against the reference run saved under benchmarks/.
bench: setup
	$(BIN)/python -m pytest benchmarks/test_$(subst -,_,$(TASK)).py --benchmark-enable -p no:xdist \
		--benchmark-storage=file://benchmarks/reference --benchmark-compare --benchmark-columns=min,median,mean,ops -q

bench-save: setup
	$(BIN)/python -m pytest benchmarks/test_$(subst -,_,$(TASK)).py --benchmark-enable -p no:xdist \
		--benchmark-storage=file://benchmarks/reference --benchmark-save=$(subst -,_,$(TASK)) -q

# Regenerate the committed leaderboard from leaderboard/results/*.jsonl.
leaderboard: setup
	$(BIN)/benchsuite leaderboard

clean:
	rm -rf $(VENV) .benchsuite
