//! The error type of the domain library: one sentence naming the culprit.

use crate::params::ParamError;
use kane_runtime::RuntimeError;

/// Everything that can go wrong in an analysis: bad input or an unsolvable state.
#[derive(Debug, thiserror::Error)]
pub enum BicycleError {
    /// A parameter set or file problem.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// A numerical problem (configuration, constraints, dynamics).
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
    /// A parameter set lacks parameters the model needs.
    #[error("parameter set `{set}`{origin} has no value for {names}, which model `{model}` needs {advice}")]
    MissingParameter {
        /// The set.
        set: String,
        /// Empty, or ` (file `x.toml`)` when the set was read from a file.
        origin: String,
        /// The missing parameters, quoted and joined (`` `d4` and `d5` ``).
        names: String,
        /// The model.
        model: String,
        /// What the first missing parameter is, which sets have them all (or that none has), and
        /// the `--set` arguments that would add them.
        advice: String,
    },
    /// A parameter that others determine disagrees with them.
    #[error("parameter `{name}` = {} should be {}: {why}", crate::number::number(*.value), crate::number::number(*.expected))]
    Inconsistent {
        /// The parameter.
        name: String,
        /// Its value.
        value: f64,
        /// The value the others give it.
        expected: f64,
        /// Why.
        why: &'static str,
    },
    /// A rider named in `--params` without a bicycle to seat it on.
    #[error("rider `{rider}` needs a bicycle to sit on: write BICYCLE+RIDER (the bicycles are: {bicycles})")]
    RiderWithoutBicycle {
        /// The rider.
        rider: String,
        /// The built-in bicycles.
        bicycles: String,
    },
    /// A set without the Whipple bicycle's parameters, asked for in the benchmark form.
    #[error("parameter set `{set}` has no whole Whipple bicycle to show in the benchmark form")]
    NoBicycle {
        /// The set.
        set: String,
    },
    /// A rider's configuration file named in `--params` without a rider before it.
    #[error(
        "`{file}` is a rider's Yeadon configuration: it follows the rider it poses, as \
         BICYCLE+RIDER+CONFIGURATION"
    )]
    ConfigurationWithoutRider {
        /// The file.
        file: String,
    },
    /// Seating a rider failed.
    #[error(transparent)]
    Rider(#[from] crate::rider::RiderError),
    /// No such model in the catalogue.
    #[error("there is no model `{name}` (the models are: {known})")]
    UnknownModel {
        /// The name asked for.
        name: String,
        /// The catalogue's names.
        known: String,
    },
    /// Known components in a combination the catalogue does not have.
    #[error(
        "model `{name}` combines known components, but the catalogue has no such model (its models \
         are: {known}); to add it, put its name in `CATALOGUE` in models/src/lib.rs and run \
         `cargo xtask generate`"
    )]
    UncataloguedModel {
        /// The name asked for.
        name: String,
        /// The catalogue's names.
        known: String,
    },
    /// A value was given for a variable the model does not have.
    #[error("model `{model}` has no {kind} `{name}` (its {kind}s are: {known})")]
    UnknownVariable {
        /// The model.
        model: String,
        /// `coordinate`, `speed` or `input`.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The names it has.
        known: String,
    },
    /// A list of `name=value` pairs could not be read.
    #[error("`{input}` is not a list of name=value pairs: {reason}")]
    BadAssignment {
        /// The text given.
        input: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The model declares no variable with a role the analysis needs.
    #[error("the model has no {role} variable, so it is not a bicycle this analysis understands")]
    NoRole {
        /// The role (`forward speed`, `roll`).
        role: &'static str,
    },
    /// A model without the generated `body_poses` (one not written by `cargo xtask generate`).
    #[error("model `{model}` does not say where its bodies are (it has no generated `body_poses`)")]
    NoBodyPoses {
        /// The model.
        model: String,
    },
    /// A parameter that scales a role is zero.
    #[error("parameter `{name}` must not be zero: it scales the {role}")]
    ZeroParameter {
        /// The parameter.
        name: String,
        /// The role it scales.
        role: &'static str,
    },
    /// A nominal speed the operating point cannot have.
    #[error("cannot set the nominal speed `{name}` of model `{model}`: {why}")]
    BadNominal {
        /// The speed named.
        name: String,
        /// The model.
        model: String,
        /// Why not.
        why: String,
    },
    /// A configuration outside the model's branch (a roll past pi/2, a flipped bicycle).
    #[error("{name} = {} is not a configuration of the model: {why}", crate::number::number(*.value))]
    Branch {
        /// The coordinate.
        name: String,
        /// Its value.
        value: f64,
        /// Why.
        why: String,
    },
    /// A size or a range beyond what the analyses accept (see `crate::limits`).
    #[error("{what} {limit}")]
    Limit {
        /// The value, e.g. "the speed 1e200 m/s".
        what: String,
        /// The rule, e.g. "must be at most 1000 m/s in magnitude".
        limit: String,
    },
    /// A value that must be finite (a speed, a sweep value) is not.
    #[error("{name} must be a finite number")]
    NotFinite {
        /// What the value is.
        name: &'static str,
    },
    /// An analysis failed at one value of a sweep.
    #[error("at {variable} = {}: {source}", crate::number::number(*value))]
    AtSweepValue {
        /// The swept variable.
        variable: String,
        /// The value at which it failed.
        value: f64,
        /// What went wrong there.
        source: Box<BicycleError>,
    },
    /// A file could not be written.
    #[error("cannot write `{path}`: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What the system said.
        reason: String,
    },
    /// A range `START:STOP:COUNT` could not be read.
    #[error("`{input}` is not a range START:STOP:COUNT: {reason}")]
    BadRange {
        /// The text given.
        input: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A chart could not be drawn as an image.
    #[error("cannot draw the image: {reason}")]
    Render {
        /// What went wrong.
        reason: String,
    },
    /// A plot file whose extension names no image format we write.
    #[error("cannot plot to `{path}`: give a file name ending in .svg or .png")]
    PlotFormat {
        /// The file.
        path: String,
    },
    /// Samples were asked of a set whose values are all exact.
    #[error(
        "parameter set `{set}` carries no uncertainties, so --samples has nothing to sample (give a \
         BicycleParameters file with `+/-` values or a raw measurement file)"
    )]
    NothingToSample {
        /// The set's name.
        set: String,
    },
    /// Derivatives with respect to the parameters are not available where asked.
    #[error("no derivatives with respect to the parameters for model `{model}` at {speed} m/s: {why}")]
    NoDerivatives {
        /// The model.
        model: String,
        /// The speed, as written.
        speed: String,
        /// Why not.
        why: String,
    },
    /// A `--pulse` that is not one.
    #[error("pulse `{text}`: {why}")]
    BadPulse {
        /// The text given.
        text: String,
        /// What is wrong.
        why: String,
    },
    /// A set names a tyre for one wheel of a model with tyres and none for the other.
    #[error("the {wheel} wheel has no tyre: name one for it (`{wheel}:schwalbe-400kpa`, or a tyre file `{wheel}:my-tyre.toml`) or one for both wheels (`schwalbe-400kpa`)")]
    NoTyre {
        /// `rear` or `front`.
        wheel: &'static str,
    },
    /// A wheel of a model with tyres carries no weight, so its tyre's slopes cannot be taken.
    #[error("the static normal loads are {rear} N (rear) and {front} N (front): a tyre needs a wheel that carries weight (check the masses and the mass centres' positions along the wheelbase)")]
    NoTyreLoad {
        /// Rear load [N], as printed.
        rear: String,
        /// Front load [N], as printed.
        front: String,
    },
    /// A report holds a number that is not finite: it is an error, never printed.
    #[error("{command}: {quantity} is not finite")]
    NotFiniteResult {
        /// The command that made the report.
        command: &'static str,
        /// Which number, and where.
        quantity: String,
    },
    /// A file exists that the command did not write and will not replace.
    #[error("will not write `{path}`: {reason}")]
    Refused {
        /// The file or directory.
        path: String,
        /// Why, and what to do instead.
        reason: String,
    },
    /// An option that this command does not take.
    #[error("{command} does not take {option}: {why}")]
    Unsupported {
        /// The command.
        command: &'static str,
        /// The option.
        option: &'static str,
        /// Why, and what to give instead.
        why: &'static str,
    },
    /// A gain the manual control model does not have.
    #[error("the manual control model has no gain `{name}` (its gains: kDelta, kPhiDot, kPhi, kPsi, kY)")]
    UnknownGain {
        /// The name given.
        name: String,
    },
    /// The manual control model's rules give no stable controller at a speed.
    #[error("no rider controls the bicycle at {speed} m/s: {why}")]
    NoController {
        /// The speed (m/s).
        speed: f64,
        /// Why (the rule that failed, or the unstable eigenvalue).
        why: String,
    },
    /// A figure could not be drawn.
    #[error("figure {number}: {source}")]
    Figure {
        /// The chapter's figure number.
        number: &'static str,
        /// What went wrong.
        source: Box<BicycleError>,
    },
}
