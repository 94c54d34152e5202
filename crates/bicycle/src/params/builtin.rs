//! The parameter sets that ship with the library, each with where its numbers come from.

use super::benchmark::{benchmark_to_moore, Benchmark, CONVERSION};
use super::set::ParameterSet;

/// Names of the built-in sets, as `--params` takes them.
pub const BUILTIN_NAMES: [&str; 5] =
    ["benchmark", "rigid-jason", "gyrobike", "gyrobike-child", "browser-jason-lean"];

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

/// Where the GyroBike sets come from, and what to know about the flywheel mass.
const GYROBIKE_SOURCE: &str =
    "Moore 2012 GyroBike, moorepants/gyrobike@c2e56a9:src/matlab/gyrobike_constants_\
     {}.txt (Moore form; parameters measured from a production GyroBike). Note: the flywheel mass mg = \
     3.0390688 equals the frame mass to 7 digits and is probably a copy error there (BicycleParameters' \
     measurements imply 2.4494 kg); it only enters through gravity and translation, since the flywheel's \
     mass centre is the front wheel centre";

/// The GyroBike without a rider, in Moore form.
const GYROBIKE: [(&str, f64); 29] = [
    ("rf", 0.147240789156),
    ("rr", 0.150067927608),
    ("d1", 0.5219340589994724),
    ("d2", 0.1605255016731452),
    ("d3", 5.247787974440636e-15),
    ("l1", 0.2533881201842794),
    ("l2", -0.048068070507565064),
    ("l3", 0.01927316993475353),
    ("l4", -0.30743612278494253),
    ("mc", 3.03906888),
    ("md", 1.54221406),
    ("me", 1.36077711),
    ("mf", 1.40613635),
    ("ic11", 0.0352727999191259),
    ("ic22", 0.0661150239028),
    ("ic33", 0.0444047756103741),
    ("ic31", 0.004411906401253999),
    ("id11", 0.0072443572173),
    ("id22", 0.0102105250726),
    ("ie11", 0.05122608269864498),
    ("ie22", 0.0439003453284),
    ("ie33", 0.011895922717455017),
    ("ie31", 0.0008959108856684667),
    ("if11", 0.00852488210998),
    ("if22", 0.013452246536),
    ("g", 9.81),
    ("mg", 3.0390688),
    ("ig11", 0.00534374597494),
    ("ig22", 0.00859468021442),
];

/// The GyroBike with the rigid child rider (Charlie's Yeadon model scaled to 1.016 m) in the rear frame.
const GYROBIKE_CHILD: [(&str, f64); 29] = [
    ("rf", 0.147240789156),
    ("rr", 0.150067927608),
    ("d1", 0.521934058999),
    ("d2", 0.160525501673),
    ("d3", 5.24778797444e-15),
    ("l1", 0.31752109098),
    ("l2", -0.299684967462),
    ("l3", 0.0192731699348),
    ("l4", -0.307436122785),
    ("mc", 21.99906888),
    ("md", 1.54221406),
    ("me", 1.36077711),
    ("mf", 1.40613635),
    ("ic11", 0.844047309673),
    ("ic22", 0.919659350575),
    ("ic33", 0.19978486096),
    ("ic31", 0.120262519773),
    ("id11", 0.0072443572173),
    ("id22", 0.0102105250726),
    ("ie11", 0.0512260826986),
    ("ie22", 0.0439003453284),
    ("ie33", 0.0118959227175),
    ("ie31", 0.000895910885668),
    ("if11", 0.00852488210998),
    ("if22", 0.013452246536),
    ("g", 9.81),
    ("mg", 3.0390688),
    ("ig11", 0.00534374597494),
    ("ig22", 0.00859468021442),
];

/// Where the leaning-rider set comes from.
const BROWSER_JASON_LEAN_SOURCE: &str =
    "Moore 2012 leaning rider: Batavus Browser with rider Jason's legs in \
     the rear frame and his upper body as the leaning body, moorepants/BicycleParameters@e061bc9:\
     bicycleparameters/parameter_dicts.py mooreriderlean2012_browser_jason (from moorepants/dissertation \
     src/extensions/lean/riderlean.py); lam is the nominal pitch; k9 = c9 = 0 as in the chapter's \
     Figure 4.15 (de Lorenzo's estimates k9 = 128, c9 = 50 give Figure 4.16)";

/// The Browser bicycle with rider Jason for the leaning-rider model, in Moore form.
const BROWSER_JASON_LEAN: [(&str, f64); 37] = [
    ("rf", 0.34352982332),
    ("rr", 0.340958858855),
    ("d1", 0.9631492634872098),
    ("d2", 0.4338396131640938),
    ("d3", 0.0705000000001252),
    ("l1", 0.47759794513190806),
    ("l2", -0.1680324796714025),
    ("l3", -0.07654646159268344),
    ("l4", -0.47166687226492093),
    ("mc", 33.044),
    ("md", 3.11),
    ("me", 3.22),
    ("mf", 2.02),
    ("ic11", 2.296859222953584),
    ("ic22", 2.9922715238),
    ("ic33", 1.5101858377464155),
    ("ic31", 0.01594448114273473),
    ("id11", 0.0904106601579),
    ("id22", 0.152467620286),
    ("ie11", 0.2811355367159554),
    ("ie22", 0.246138810935),
    ("ie33", 0.06782113764394461),
    ("ie31", 0.0063377219110826045),
    ("if11", 0.0883819364527),
    ("if22", 0.149389340425),
    ("g", 9.81),
    ("d4", -0.6704626684911591),
    ("l5", 0.231223496809401),
    ("l6", -0.271613547251923),
    ("mg", 48.816),
    ("ig11", 2.038073562525466),
    ("ig22", 1.692108544034995),
    ("ig33", 1.100753962972129),
    ("ig31", 0.002113501449812),
    ("lam", 0.399680398707),
    ("k9", 0.0),
    ("c9", 0.0),
];

fn moore_set(name: &str, source: String, values: &[(&str, f64)]) -> ParameterSet {
    let mut set = ParameterSet::new(name, source);
    for &(k, v) in values {
        set.set(k, v);
    }
    set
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
        "gyrobike" => Some(moore_set(name, GYROBIKE_SOURCE.replace("{}", "without_rider"), &GYROBIKE)),
        "browser-jason-lean" => {
            Some(moore_set(name, BROWSER_JASON_LEAN_SOURCE.to_string(), &BROWSER_JASON_LEAN))
        }
        "gyrobike-child" => {
            Some(moore_set(name, GYROBIKE_SOURCE.replace("{}", "with_rider"), &GYROBIKE_CHILD))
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
            assert!(set.source.contains("@"), "{name} names a repository and commit");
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
