//! Shared set-up for lumbar's criterion benchmarks. The benchmark targets are declared in this
//! package's `Cargo.toml`; run them with `cargo bench -p lumbar-benches`.
