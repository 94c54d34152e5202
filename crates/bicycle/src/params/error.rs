//! Errors of parameter handling: each one a single sentence naming the culprit (file, line, parameter).

use thiserror::Error;

/// Anything that can go wrong reading, converting or using a parameter set.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ParamError {
    /// A problem on one line of a parameter file.
    #[error("{file} line {line}: {problem}")]
    AtLine {
        /// The file as the user named it.
        file: String,
        /// One-based line number.
        line: usize,
        /// What is wrong there.
        problem: Problem,
    },
    /// A problem with a parameter file as a whole (something missing from it).
    #[error("{file}: {problem}")]
    InFile {
        /// The file as the user named it.
        file: String,
        /// What is wrong with it.
        problem: Problem,
    },
    /// The file could not be read.
    #[error("cannot read {file}: {reason}")]
    Read {
        /// The file as the user named it.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// Neither a built-in set nor an existing file.
    #[error("no built-in parameter set, tyre or file named `{name}` (the built-in sets are: {builtins})")]
    NotFound {
        /// What the user asked for.
        name: String,
        /// The built-in set names, comma separated.
        builtins: String,
    },
    /// A tyre file that is not one (the reason names the file and the culprit).
    #[error("{reason}")]
    Tyre {
        /// What is wrong, naming the file.
        reason: String,
    },
    /// Neither a built-in bicycle nor an existing file.
    #[error("there is no built-in bicycle or bicycle file `{name}` (the built-in bicycles are: {known})")]
    UnknownBicycle {
        /// What the user asked for.
        name: String,
        /// The built-in bicycle names, comma separated.
        known: String,
    },
    /// A chain of `base` files that comes back to a file already in it.
    #[error("parameter files that start from each other in a circle cannot be read: {chain}")]
    BaseCycle {
        /// The files, outermost first, the repeated one last (`a.toml -> b.toml -> a.toml`).
        chain: String,
    },
    /// A chain of `base` files longer than the limit.
    #[error("a parameter file's chain of `base` sets may be at most {limit} files long: {chain}")]
    BaseTooDeep {
        /// The files, outermost first.
        chain: String,
        /// The limit.
        limit: usize,
    },
    /// A model needs a parameter the set does not have.
    #[error("parameter set `{set}` has no value for `{name}`, which the model needs")]
    Missing {
        /// Name of the parameter set.
        set: String,
        /// The missing parameter.
        name: String,
    },
    /// An override names a parameter that neither the model nor the set has.
    #[error(
        "cannot set `{name}`: it is neither a parameter of the model nor in parameter set `{set}`{hint}"
    )]
    UnknownOverride {
        /// The unknown name.
        name: String,
        /// Name of the parameter set.
        set: String,
        /// Empty, or ` (did you mean `x`?)`.
        hint: String,
    },
    /// A `NAME=VALUE` override that cannot be understood.
    #[error("override `{input}` is not valid: {reason}")]
    BadOverride {
        /// The override as written.
        input: String,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A model parameter that is NaN or infinite (after overrides and derivations).
    #[error("parameter `{name}` is not a finite number")]
    NotFiniteValue {
        /// Parameter name, as the model calls it.
        name: String,
    },
    /// A model parameter that cannot describe a real bicycle.
    #[error("parameter `{name} = {}` is not physical: {rule}", crate::number::number(*.value))]
    Unphysical {
        /// Parameter name, as the model calls it.
        name: String,
        /// The value.
        value: f64,
        /// The rule it breaks.
        rule: String,
    },
    /// An inertia tensor that no rigid body has.
    #[error(
        "the inertia of {body} ({names}) is not physical: its principal moments are {moments}, and {why}"
    )]
    Inertia {
        /// What the tensor belongs to (`the rear frame`).
        body: String,
        /// The parameters that make it up, comma separated.
        names: String,
        /// Its principal moments, comma separated.
        moments: String,
        /// The rule broken.
        why: String,
    },
    /// The bicycle's geometry, from its parameters, is impossible.
    #[error("the bicycle is not physical: {why}")]
    Geometry {
        /// What is wrong, with the numbers.
        why: String,
    },
}

/// What is wrong in a parameter file, without saying where (see [`ParamError::AtLine`]).
#[derive(Clone, Debug, PartialEq, Error)]
pub enum Problem {
    /// A line that is not `Name = value`.
    #[error("`{text}` is not of the form `Name = value`")]
    NotAnAssignment {
        /// The line, trimmed.
        text: String,
    },
    /// The value does not parse as a number.
    #[error("`{name} = {text}` is not a number")]
    NotANumber {
        /// Parameter name.
        name: String,
        /// The value as written.
        text: String,
    },
    /// The uncertainty after `+/-` is not a number the value can carry.
    #[error("the uncertainty of `{name}` (`+/-{text}`) is not valid: {reason}")]
    BadUncertainty {
        /// Parameter name.
        name: String,
        /// The uncertainty as written.
        text: String,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The value is NaN or infinite.
    #[error("`{name} = {text}` is not a finite number")]
    NotFinite {
        /// Parameter name.
        name: String,
        /// The value as written.
        text: String,
    },
    /// A name the file format does not know.
    #[error("unknown parameter `{name}`{hint}")]
    UnknownName {
        /// The unknown name.
        name: String,
        /// Empty, or ` (did you mean `x`?)`.
        hint: String,
    },
    /// The same name twice.
    #[error("`{name}` is given a second time (first on line {first})")]
    Duplicate {
        /// Parameter name.
        name: String,
        /// Line of the first occurrence.
        first: usize,
    },
    /// A required parameter is absent.
    #[error("required parameter `{name}` is missing")]
    MissingRequired {
        /// The first missing name, in the format's canonical order.
        name: String,
    },
    /// A benchmark file with only the rear body's values: a BicycleParameters rider file.
    #[error(
        "it holds only a rider's body (`mB`, `xB`, `zB`, `IB..`, as BicycleParameters' \
         <Rider><Bike>Benchmark.txt files), not a bicycle: give the bicycle's benchmark file, or a \
         built-in bicycle and rider as BICYCLE+RIDER"
    )]
    RiderOnly,
    /// A name of BicycleParameters' raw measurement form in a benchmark file.
    #[error(
        "`{name}` is a raw measurement (BicycleParameters' RawData/<Bike>Measured.txt form) in a file \
         of benchmark parameters: a raw measurement file also gives the pendulum periods (`TcB1`, \
         `TtB1`, ...), and a TOML bicycle keeps its seating measurements in `[measured]`"
    )]
    RawMeasurements {
        /// The first raw name.
        name: String,
    },
    /// A value computed from raw measurements that is not finite, or whose uncertainty is not.
    #[error(
        "`{name}` computed from the measurements is not a finite number, or its uncertainty is not: a \
         measurement is far out of its range"
    )]
    NotFiniteResult {
        /// The computed value's name.
        name: String,
    },
    /// A value computed from raw measurements that breaks a benchmark rule.
    #[error("`{name}` computed from `{from}` and the measurements with it is {}, which is not physical: {rule}", crate::number::number(*.value))]
    ComputedUnphysical {
        /// The computed value's name.
        name: String,
        /// The value.
        value: f64,
        /// The measurement it chiefly comes from (whose line is named).
        from: String,
        /// The rule broken.
        rule: std::borrow::Cow<'static, str>,
    },
    /// A part's inertia tensor from its pendulum periods that is not positive definite.
    #[error(
        "part `{part}`'s inertia tensor from its pendulum periods (`Tc{part}1`, `Tt{part}1`, `Tt{part}2`, \
         ...) and hanging angles is not positive definite (Ixx = {}, Iyy = {}, Izz = {}, Ixz = {}): a period or \
         an angle is wrong", crate::number::number(*.xx), crate::number::number(*.yy), crate::number::number(*.zz), crate::number::number(*.xz)
    )]
    NotPositiveDefinite {
        /// The part (`B`, `H`, `S`, `G`).
        part: String,
        /// `Ixx`.
        xx: f64,
        /// `Iyy`.
        yy: f64,
        /// `Izz`.
        zz: f64,
        /// `Ixz`.
        xz: f64,
    },
    /// A raw measurement file with the seating measurements and nothing else.
    #[error(
        "it holds only seating measurements (`lst`, `lsp`, ...): the bicycle's benchmark parameters \
         need its raw measurements too (wheels, masses, pendulum periods), or a `[benchmark]` table \
         in a TOML bicycle"
    )]
    OnlySeating,
    /// Some of the seating measurements without the others.
    #[error(
        "it gives the seating measurement `{given}` but not `{missing}`: a rider is seated by all of \
         lst, lsp, lamst, hbb, lcs, whb, LhbR and LhbF"
    )]
    SeatIncomplete {
        /// The first one given.
        given: String,
        /// The first one missing.
        missing: String,
    },
    /// A TOML file with raw measurements and a `[benchmark]` table.
    #[error(
        "it gives the bicycle twice, as raw measurements in `[measured]` and as `[benchmark]`: keep one"
    )]
    BenchmarkTwice,
    /// A TOML bicycle that is not one, in one clause.
    #[error("{0}")]
    Bicycle(String),
    /// A body of a raw measurement file hung as a pendulum in too few orientations.
    #[error(
        "part `{part}` hung in {found} orientation(s) (`alpha{part}1`, `alpha{part}2`, ...), and its mass \
         centre and in-plane inertia need at least 3"
    )]
    TooFewOrientations {
        /// The part's letter (`B`, `H`, `S`, `G`).
        part: String,
        /// How many orientations the file gives.
        found: usize,
    },
    /// One of a pair of parameters that only make sense together is absent.
    #[error("`{given}` is given without `{missing}`, and the one needs the other")]
    Unpaired {
        /// The name that is present.
        given: String,
        /// The name that is absent.
        missing: String,
    },
    /// A value that cannot describe a real bicycle.
    #[error("`{name} = {}` is not physical: {rule}", crate::number::number(*.value))]
    Unphysical {
        /// Parameter name.
        name: String,
        /// The value.
        value: f64,
        /// The rule it breaks, e.g. "a mass must be positive".
        rule: std::borrow::Cow<'static, str>,
    },
    /// A value that the file's other values determine, given otherwise.
    #[error("`{name} = {}` disagrees with the file's other values: {why}", crate::number::number(*.value))]
    Disagrees {
        /// Parameter name.
        name: String,
        /// The value.
        value: f64,
        /// What the other values give.
        why: String,
    },
    /// A front frame value that its parts in the same file (fork and handlebar) contradict.
    #[error(
        "`{name} = {}` is not the front frame that the file's fork (S) and handlebar (G) make, which \
         have {}",
        crate::number::number(*.value),
        crate::number::number(*.expected)
    )]
    PartsDisagree {
        /// The front frame's parameter.
        name: String,
        /// Its value in the file.
        value: f64,
        /// The value its parts give.
        expected: f64,
    },
    /// A TOML value of the wrong type.
    #[error("`{key}` is {} {found}, but {expected}", article(.found))]
    WrongType {
        /// The key.
        key: String,
        /// TOML type found (`string`, `table`, ...).
        found: &'static str,
        /// What it should have been.
        expected: &'static str,
    },
    /// A TOML table that is neither `benchmark` nor a component.
    #[error(
        "`[{name}]` is not a component (the components are: {known}; and `[benchmark]`, `[measured]`){hint}"
    )]
    UnknownTable {
        /// The table name.
        name: String,
        /// The component names, comma separated.
        known: String,
        /// Empty, or ` (did you mean `x`?)`.
        hint: String,
    },
    /// `base = "..."` names a set that cannot be loaded.
    #[error("base set `{base}` cannot be used: {reason}")]
    BadBase {
        /// The base named.
        base: String,
        /// Why not.
        reason: String,
    },
    /// A TOML syntax error, as the `toml` crate words it.
    #[error("not valid TOML ({message})")]
    Toml {
        /// The parser's message, on one line.
        message: String,
    },
}

/// `a` or `an`, whichever goes before `word`.
fn article(word: &str) -> &'static str {
    if word.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}

/// ` (did you mean `x`?)` for the candidate closest to `name`, or an empty string if none is close.
///
/// Close means equal ignoring ASCII case, or one single-character edit away (two for names of six
/// characters or more), so short names do not get far-fetched suggestions.
pub(crate) fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let limit = if name.chars().count() >= 6 { 2 } else { 1 };
    let distance = |c: &str| if c.eq_ignore_ascii_case(name) { 0 } else { strsim::levenshtein(name, c) };
    candidates
        .into_iter()
        .map(|c| (distance(c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        let names = ["mB", "mR", "IBxx", "k9"];
        assert_eq!(did_you_mean("mb", names), " (did you mean `mB`?)");
        assert_eq!(did_you_mean("kk9", names), " (did you mean `k9`?)");
        assert_eq!(did_you_mean("IBxy", names), " (did you mean `IBxx`?)");
        assert_eq!(did_you_mean("stiffness", names), "");
        assert_eq!(did_you_mean("d1", ["w", "c", "g"]), "");
        assert_eq!(did_you_mean("IBxxxx", names), " (did you mean `IBxx`?)");
    }
}
