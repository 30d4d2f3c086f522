# `make run`: set up .venv and run the main job on the embedded default store.
# `make test`: the same set-up, then the whole test suite, then the check that leaderboard/ is current.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PLUGINS := $(sort $(dir $(wildcard plugins/*/pyproject.toml)))
STAMP := $(VENV)/.installed
TASK ?= noisy-cartpole-v1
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
	@echo "Leaderboard (committed results plus this run): open $(RUN_OUT)/index.html, or read $(RUN_OUT)/README.md"

test: setup
	$(BIN)/python -m pytest -n 2 --dist loadgroup -q
	$(BIN)/benchsuite leaderboard --check

# Speed ratios for one task, compared with the reference run saved under benchmarks/reference/<task>/.
BENCH_ID := $(subst -,_,$(TASK))
BENCH := $(BIN)/python -m pytest benchmarks/test_$(BENCH_ID).py --benchmark-enable -p no:xdist -q \
	--benchmark-storage=file://benchmarks/reference/$(BENCH_ID) --benchmark-columns=min,median,mean,ops

bench: setup
	$(BENCH) $(if $(wildcard benchmarks/reference/$(BENCH_ID)/*/*.json),--benchmark-compare)

bench-save: setup
	$(BENCH) --benchmark-save=$(BENCH_ID)

# Regenerate the committed leaderboard from leaderboard/results/*.jsonl.
leaderboard: setup
	$(BIN)/benchsuite leaderboard

clean:
	rm -rf $(VENV) .benchsuite
