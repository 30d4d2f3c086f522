# For forks on GitHub: the same `make test` as .ci/run, then the regenerated leaderboard page as an artifact.
# A thin call of the Makefile; the CPU wheel index keeps torch from pulling a CUDA build.
name: ci
on: [push, pull_request]
jobs:
  test:
    runs-on: ubuntu-latest
    env:
      PIP_EXTRA_INDEX_URL: https://download.pytorch.org/whl/cpu
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with: {python-version: "3.11"}
      - run: sudo bash scripts/system-packages.sh
      - run: make test
      - run: make leaderboard
      - uses: actions/upload-artifact@v4
        with: {name: leaderboard, path: leaderboard/}
      # An official round on the private evaluation split (docs/security.md): the secret comes from the
      # repository's secrets, only into this step's environment; records name the split by its hash.
      # - run: .venv/bin/benchsuite evaluate --plugin ppo --task cheetah-v0 --budget paper --store private.sqlite
      #   env:
      #     BENCHSUITE_EVAL_SECRET: ${{ secrets.BENCHSUITE_EVAL_SECRET }}
