# Sharded planfig run on GitHub Actions: a matrix job per shard uploads its folder as an
# artifact; the merge job downloads them all, merges and uploads the report.
# Copy to .github/workflows/planfig-sharded.yml.
name: planfig sharded benchmark
on: workflow_dispatch

env:
  SHARDS: 4
  RUNS: 100

jobs:
  shard:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: true
      matrix:
        shard: [0, 1, 2, 3]   # keep in step with SHARDS
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - run: cargo build --release --locked
      - run: >
          ./target/release/planfig run scenes --runs "$RUNS"
          --shard "${{ matrix.shard }}/$SHARDS" --out "shard-${{ matrix.shard }}"
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.shard }}
          path: shard-${{ matrix.shard }}

  merge:
    needs: shard
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - run: cargo build --release --locked
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
          path: shards
      - run: ./target/release/planfig merge shards/* --out out
      - run: ./target/release/planfig report --results out/results.json --renderer plotters
      - uses: actions/upload-artifact@v4
        with:
          name: planfig-report
          path: out
