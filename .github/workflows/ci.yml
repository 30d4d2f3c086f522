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
