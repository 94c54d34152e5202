//! The parameter sets that ship with the library, each with where its numbers come from.

use super::benchmark::{benchmark_to_moore, Benchmark, CONVERSION};
use super::set::ParameterSet;

/// Names of the built-in sets, as `--params` takes them.
pub const BUILTIN_NAMES: [&str; 1] = ["benchmark"];

/// Where the `benchmark` set's numbers come from.
const BENCHMARK_SOURCE: &str = "Meijaard, Papadopoulos, Ruina, Schwab 2007, Proc. R. Soc. A 463:1955-1982, \
     doi:10.1098/rspa.2007.1857, benchmark bicycle (lam = pi/10), as in moorepants/BicycleParameters@e061bc9:\
     data/bicycles/Benchmark/Parameters/BenchmarkBenchmark.txt";

/// The built-in set called `name`, if there is one.
pub fn builtin(name: &str) -> Option<ParameterSet> {
    match name {
        "benchmark" => {
            let mut set = benchmark_to_moore(&Benchmark::meijaard2007());
            set.name = "benchmark".to_string();
            set.source = format!("{BENCHMARK_SOURCE}; {CONVERSION}");
            Some(set)
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_exists_and_says_where_it_comes_from() {
        for name in BUILTIN_NAMES {
            let set = builtin(name).unwrap();
            assert_eq!(set.name, name);
            assert!(set.source.contains("Meijaard") && set.source.contains("DynamicistToolKit@95e401d"));
            assert!(set.iter().all(|(_, v)| v.is_finite()));
        }
        assert_eq!(builtin("Benchmark"), None);
    }
}
