# CI on a forge that runs GitHub Actions workflows (.ci/run is the same test command for
# other CI). On push and pull request: the README's test command on Linux, on the lowest and
# the highest supported Python. On a schedule and on demand: every figure regenerated at
# default settings and compared with the committed data/ (a drift fails the run); the
# regenerated data/ and figures/ (and compare's overlays) are kept as artifacts.
# tests/test_workflow.py checks that these commands are the README's.
name: ci

on:
  push:
  pull_request:
  schedule:
    - cron: "23 3 * * 1"  # Mondays, 03:23 UTC
  workflow_dispatch:

jobs:
  test:
    if: github.event_name == 'push' || github.event_name == 'pull_request'
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        python: ["3.10", "3.x"]  # pyproject.toml: requires-python >= 3.10; 3.x: the newest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python }}
      - name: test suite
        run: python -m pip install -e ".[test]" && python -m pytest -q

  regenerate:
    if: github.event_name == 'schedule' || github.event_name == 'workflow_dispatch'
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.x"
      - name: install
        run: python -m pip install -e .
      - name: regenerate every figure
        run: replicate all --out regenerated
      - name: compare with the committed data
        run: replicate compare data/ regenerated/data/ --out regenerated
      - name: keep the regenerated outputs
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: regenerated
          path: |
            regenerated/data/
            regenerated/figures/
          if-no-files-found: warn
