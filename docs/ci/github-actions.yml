# glparity's sweep split over 4 GitHub Actions jobs (a matrix), merged, and compared with
# the baseline kept in the repository. docs/ci-recipes.md explains it; the test
# CiRecipes.RunAsTheyAreWritten runs these steps with the values GitHub substitutes.
name: glparity
on: [push, pull_request]
jobs:
  sweep:
    runs-on: ubuntu-latest
    container: debian:12
    strategy:
      fail-fast: false
      matrix:
        shard: [0, 1, 2, 3]
    steps:
      - uses: actions/checkout@v4
      - run: bash .ci/install-deps && cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo && cmake --build build -j2 --target glparity glparity_oiio
      # --shard I/N, 0-based; every shard the same seed (the run's number).
      - run: ./build/glparity sweep --random 300 --seed ${{ github.run_id }} --jobs 2 --shard ${{ matrix.shard }}/4 --out shard-${{ matrix.shard }} --allow-known-deviations || test $? -eq 1
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: shard-${{ matrix.shard }}
          path: shard-${{ matrix.shard }}/
  merge:
    needs: sweep
    if: always()
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - run: bash .ci/install-deps && cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo && cmake --build build -j2 --target glparity glparity_oiio
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
      - run: ./build/glparity merge shard-*/ --out merged --junit merged/junit.xml --csv merged/sweep.csv --baseline ci/glparity-failures.csv
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: merged
          path: merged/
