# Re-proves every certificate under proofs/ on each push and pull request: the job fails the
# moment a claim no longer holds. `.ci/run` is the one definition of what CI does.
name: proofs
on:
  push:
  pull_request:
jobs:
  proofs:
    runs-on: ubuntu-latest
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: Swatinem/rust-cache@v2
      - name: tests and proofs
        run: bash .ci/run
