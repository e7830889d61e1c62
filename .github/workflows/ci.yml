# CI on a forge that runs GitHub Actions workflows (.ci/run is the same test command for
# other CI). On push and pull request: the README's test command on Linux, on the lowest and
# the highest supported Python. On a schedule and on demand: every committed output
# regenerated at default settings (the studies, then `replicate all`) and compared with the
# committed data/ (a drift fails the run); the regenerated data/ and figures/ (and compare's
# overlays) are kept as artifacts.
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
      - name: install (AUTO-07p and gfortran for the cross-check)
        run: |
          sudo apt-get update -qq && sudo apt-get install -y -qq auto-07p gfortran
          python -m pip install -e .
      - name: regenerate the studies replicate all does not run (the ledger reads them)
        run: |
          replicate accuracy --out regenerated
          replicate stress --out regenerated
          replicate crosscheck --out regenerated
          replicate folds --kappa 168 --out regenerated
      - name: regenerate every figure and the ledger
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
