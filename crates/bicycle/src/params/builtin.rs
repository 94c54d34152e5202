//! The parameter sets that ship with the library, each with where its numbers come from.

use super::benchmark::{benchmark_to_moore, Benchmark, CONVERSION};
use super::set::ParameterSet;

/// Names of the built-in sets, as `--params` takes them.
pub const BUILTIN_NAMES: [&str; 2] = ["benchmark", "rigid-jason"];

/// Where the `benchmark` set's numbers come from.
const BENCHMARK_SOURCE: &str = "Meijaard, Papadopoulos, Ruina, Schwab 2007, Proc. R. Soc. A 463:1955-1982, \
     doi:10.1098/rspa.2007.1857, benchmark bicycle (lam = pi/10), as in moorepants/BicycleParameters@e061bc9:\
     data/bicycles/Benchmark/Parameters/BenchmarkBenchmark.txt";

/// Where the `rigid-jason` set's numbers come from.
const RIGID_JASON_SOURCE: &str = "Davis instrumented bicycle with rider Jason rigidly attached, and the \
     lateral-force point xcl, zcl, moorepants/HumanControl@37107d2:parameters/RigidJasonPar.txt (Moore 2012)";

/// The Davis "Rigid" bicycle with rider Jason lumped into the rear frame, in benchmark form.
fn rigid_jason() -> Benchmark {
    let mut b = Benchmark::from_values([
        1.06378677685,
        0.0599399125715,
        0.317489078499,
        9.81,
        0.332528026978,
        4.9,
        0.0700963804567,
        0.12934189355,
        0.348677983105,
        -1.02687467288,
        106.4,
        14.6897962407,
        16.4719778305,
        4.11198028556,
        -0.2587197992,
        0.818396445062,
        -0.98585673135,
        5.4,
        0.343873849682,
        0.339925043172,
        0.10310836332,
        -0.0918999164196,
        0.335572561302,
        1.55,
        0.0524475128396,
        0.0983720589324,
    ]);
    b.xcl = Some(0.1984375);
    b.zcl = Some(-0.942975);
    b
}

/// The built-in set called `name`, if there is one.
pub fn builtin(name: &str) -> Option<ParameterSet> {
    match name {
        "benchmark" => {
            let mut set = benchmark_to_moore(&Benchmark::meijaard2007());
            set.name = "benchmark".to_string();
            set.source = format!("{BENCHMARK_SOURCE}; {CONVERSION}");
            Some(set)
        }
        "rigid-jason" => {
            let mut set = benchmark_to_moore(&rigid_jason());
            set.name = "rigid-jason".to_string();
            set.source = format!("{RIGID_JASON_SOURCE}; {CONVERSION}");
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
            assert!(set.source.contains("@") && set.source.contains("DynamicistToolKit@95e401d"));
            assert!(set.iter().all(|(_, v)| v.is_finite()));
        }
        assert_eq!(builtin("Benchmark"), None);
    }

    #[test]
    fn rigid_jason_has_the_lateral_force_point() {
        // moore2012_parameter_sets.json, lateral_force_points.recomputed_RigidJason_moore.
        let set = builtin("rigid-jason").unwrap();
        assert!((set.get("d4").unwrap() - 0.37909067323015344).abs() < 1e-14);
        assert!((set.get("d5").unwrap() + 0.5179895845940161).abs() < 1e-14);
    }
}
