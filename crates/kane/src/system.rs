//! [`System`]: a general model builder, after SymPy's `System`. It holds coordinates and speeds,
//! inputs and parameters (each with a doc and a unit), bodies (each carrying its own weight once
//! gravity is given), loads, force elements, constraints, named outputs and roles, and derives the
//! model with Kane's method.
//!
//! A model is built from components: a base (the Whipple bicycle) and extensions, each declaring its
//! own variables after [`System::begin_component`]. Names must be unique, with one exception: a
//! parameter name that two extensions both declare (the flywheel's and the upper body's `mg`) is
//! declared shared with [`System::qualify`] first, and then each extension's is named after its
//! component (`mg_gyro`, `mg_lean`), while keeping its component-local name for parameter sets. An
//! extension looks up the base's parameters with [`System::parameter`].

use crate::arena::Expr;
use crate::body::{Load, Particle, RigidBody};
use crate::description::{
    BodyDescription, Derivation, ModelDescription, Output, ParameterRule, Roles, Rule, Variable,
};
use crate::element::Element;
use crate::error::MechanicsError;
use crate::frame::ReferenceFrame;
use crate::kanes_method::KanesMethod;
use crate::point::Point;
use crate::vector::Vector;

/// What a declared symbol is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Coordinate,
    Speed,
    Input,
    Parameter,
}

#[derive(Clone, Debug)]
struct Declared {
    expr: Expr,
    kind: Kind,
    variable: Variable,
}

/// A model under construction. See the module documentation.
#[derive(Clone, Debug)]
pub struct System {
    frame: ReferenceFrame,
    origin: Point,
    components: Vec<String>,
    qualified: Vec<String>,
    declared: Vec<Declared>,
    dependent: Vec<Expr>,
    bodies: Vec<RigidBody>,
    body_components: Vec<String>,
    particles: Vec<Particle>,
    gravity: Option<Vector>,
    loads: Vec<Load>,
    elements: Vec<Element>,
    holonomic: Vec<Expr>,
    nonholonomic: Vec<Expr>,
    kinematics: Vec<(Expr, Expr)>,
    pairs: Vec<(Expr, Expr)>,
    outputs: Vec<Output>,
    roles: Roles,
    rules: Vec<ParameterRule>,
    derived: Vec<(Expr, Derivation)>,
}

/// The speed's name for a coordinate's: `q9` gives `u9`, any other `x` gives `u_x`.
fn speed_name(coordinate: &str) -> String {
    match coordinate.strip_prefix('q') {
        Some(rest) => format!("u{rest}"),
        None => format!("u_{coordinate}"),
    }
}

impl System {
    /// A system in the inertial `frame` with the fixed point `origin` (its velocity in `frame` is set
    /// to zero); what is declared next belongs to the base component `base`.
    pub fn new(base: &str, frame: ReferenceFrame, origin: Point) -> System {
        origin.set_vel(frame, Vector::zero());
        System {
            frame,
            origin,
            components: vec![base.to_string()],
            qualified: Vec::new(),
            declared: Vec::new(),
            dependent: Vec::new(),
            bodies: Vec::new(),
            body_components: Vec::new(),
            particles: Vec::new(),
            gravity: None,
            loads: Vec::new(),
            elements: Vec::new(),
            holonomic: Vec::new(),
            nonholonomic: Vec::new(),
            kinematics: Vec::new(),
            pairs: Vec::new(),
            outputs: Vec::new(),
            roles: Roles::default(),
            rules: Vec::new(),
            derived: Vec::new(),
        }
    }

    /// The inertial frame.
    pub fn frame(&self) -> ReferenceFrame {
        self.frame
    }

    /// The fixed origin.
    pub fn origin(&self) -> Point {
        self.origin
    }

    /// What is declared from now on belongs to the extension `name`.
    pub fn begin_component(&mut self, name: &str) {
        self.components.push(name.to_string());
    }

    /// The component being built.
    pub fn component(&self) -> &str {
        self.components.last().expect("a system always has its base component")
    }

    /// The components, base first.
    pub fn components(&self) -> &[String] {
        &self.components
    }

    fn find(&self, name: &str) -> Option<&Declared> {
        self.declared.iter().find(|d| d.variable.name == name)
    }

    fn declare(&mut self, expr: Expr, kind: Kind, name: &str, local: &str, doc: &str, unit: &str) {
        let variable = Variable {
            name: name.to_string(),
            doc: doc.to_string(),
            unit: unit.to_string(),
            component: self.component().to_string(),
            local: local.to_string(),
        };
        self.declared.push(Declared { expr, kind, variable });
    }

    fn check_new(&self, name: &str) -> Result<(), MechanicsError> {
        match self.find(name) {
            Some(d) => Err(MechanicsError::Duplicate {
                name: name.to_string(),
                first: d.variable.component.clone(),
                second: self.component().to_string(),
            }),
            None => Ok(()),
        }
    }

    fn add_pair(&mut self, name: &str, doc: &str, unit: &str) -> Result<(Expr, Expr), MechanicsError> {
        let speed = speed_name(name);
        self.check_new(name)?;
        self.check_new(&speed)?;
        let (q, u) = (Expr::dynamic(name), Expr::dynamic(&speed));
        self.declare(q, Kind::Coordinate, name, name, doc, unit);
        let rate_unit = if unit.is_empty() { "1/s".to_string() } else { format!("{unit}/s") };
        self.declare(u, Kind::Speed, &speed, &speed, &format!("rate of {name}: {doc}"), &rate_unit);
        self.pairs.push((q, u));
        Ok((q, u))
    }

    /// A first-order state `name` without a speed (a tyre's relaxed force): a coordinate whose
    /// kinematic differential equation [`System::set_kinematics`] gives.
    pub fn add_state(&mut self, name: &str, doc: &str, unit: &str) -> Result<Expr, MechanicsError> {
        self.check_new(name)?;
        let x = Expr::dynamic(name);
        self.declare(x, Kind::Coordinate, name, name, doc, unit);
        Ok(x)
    }

    /// An independent coordinate `name` and its speed (`q9` and `u9 = q9'`).
    pub fn add_coordinate(
        &mut self,
        name: &str,
        doc: &str,
        unit: &str,
    ) -> Result<(Expr, Expr), MechanicsError> {
        self.add_pair(name, doc, unit)
    }

    /// A coordinate fixed by a holonomic constraint: it and its speed are dependent.
    pub fn add_dependent_coordinate(
        &mut self,
        name: &str,
        doc: &str,
        unit: &str,
    ) -> Result<(Expr, Expr), MechanicsError> {
        let (q, u) = self.add_pair(name, doc, unit)?;
        self.dependent.extend([q, u]);
        Ok((q, u))
    }

    /// Make the speed `u` of an independent coordinate dependent (eliminated by a velocity constraint).
    pub fn make_speed_dependent(&mut self, u: Expr) {
        if !self.dependent.contains(&u) {
            self.dependent.push(u);
        }
    }

    /// The number of coordinates declared so far.
    pub fn coordinate_count(&self) -> usize {
        self.declared.iter().filter(|d| d.kind == Kind::Coordinate).count()
    }

    /// A specified input (a force or a torque).
    pub fn add_input(&mut self, name: &str, doc: &str, unit: &str) -> Result<Expr, MechanicsError> {
        self.check_new(name)?;
        let r = Expr::dynamic(name);
        self.declare(r, Kind::Input, name, name, doc, unit);
        Ok(r)
    }

    /// Parameters of these names, which more than one extension declares, are named
    /// `name_component` in every extension (the base's names are never shared).
    pub fn qualify(&mut self, names: &[String]) {
        self.qualified.extend(names.iter().cloned());
    }

    /// A constant parameter. In an extension, a name given to [`System::qualify`] becomes
    /// `name_component`; a name another extension or the base already declared is an error.
    pub fn add_parameter(&mut self, name: &str, doc: &str, unit: &str) -> Result<Expr, MechanicsError> {
        let here = self.component().to_string();
        let base = self.components[0].clone();
        let in_extension = self.components.len() > 1;
        let model_name = if in_extension && self.qualified.iter().any(|q| q == name) {
            format!("{name}_{here}")
        } else {
            name.to_string()
        };
        if let Some(d) = self.declared.iter().find(|d| d.kind == Kind::Parameter && d.variable.local == name)
        {
            let other = d.variable.component.clone();
            if other == base && in_extension {
                return Err(MechanicsError::BaseParameter { component: here, name: name.to_string(), base });
            }
            if model_name == name {
                return Err(MechanicsError::Duplicate { name: name.to_string(), first: other, second: here });
            }
        }
        self.check_new(&model_name)?;
        let p = Expr::constant(&model_name);
        self.declare(p, Kind::Parameter, &model_name, name, doc, unit);
        Ok(p)
    }

    /// The local names of the parameters a component declared (`component` as given to
    /// [`System::begin_component`]).
    pub fn parameters_of(&self, component: &str) -> Vec<String> {
        let of = |d: &&Declared| d.kind == Kind::Parameter && d.variable.component == component;
        self.declared.iter().filter(of).map(|d| d.variable.local.clone()).collect()
    }

    /// A declared parameter by its model name, or by its local name in the base component.
    pub fn parameter(&self, name: &str) -> Result<Expr, MechanicsError> {
        let base = &self.components[0];
        self.declared
            .iter()
            .find(|d| {
                d.kind == Kind::Parameter
                    && (d.variable.name == name
                        || (d.variable.local == name && &d.variable.component == base))
            })
            .map(|d| d.expr)
            .ok_or_else(|| MechanicsError::UnknownParameter(name.to_string()))
    }

    /// Uniform gravity (acceleration vector) acting on every body and particle, added before or after.
    pub fn set_gravity(&mut self, gravity: Vector) {
        self.gravity = Some(gravity);
    }

    /// A rigid body (its weight comes from [`System::set_gravity`]).
    pub fn add_body(&mut self, body: RigidBody) {
        self.bodies.push(body);
        self.body_components.push(self.component().to_string());
    }

    /// A rule the value of parameter `p` must obey, with the sentence that says it (`rr` positive:
    /// "a wheel radius must be positive"); parameter sets are checked against it.
    pub fn add_rule(&mut self, p: Expr, rule: Rule, why: &str) {
        self.rules.push(ParameterRule { parameter: p, rule, why: why.to_string() });
    }

    /// Parameter `p` may be left out of a parameter set and is then computed by `derivation` (a
    /// rider's hinge tilt is the bicycle's nominal pitch).
    pub fn add_derived(&mut self, p: Expr, derivation: Derivation) {
        self.derived.push((p, derivation));
    }

    /// A particle (its weight comes from [`System::set_gravity`]).
    pub fn add_particle(&mut self, particle: Particle) {
        self.particles.push(particle);
    }

    /// A load with no reaction in the model (prefer an [`Element`], which applies its own).
    pub fn add_load(&mut self, load: Load) {
        self.loads.push(load);
    }

    /// An actuator or spring-damper: its loads and its potential energy.
    pub fn add_element(&mut self, element: Element) {
        self.elements.push(element);
    }

    /// A holonomic constraint `f(q) = 0` (one dependent coordinate each).
    pub fn add_holonomic_constraint(&mut self, f: Expr) {
        self.holonomic.push(f);
    }

    /// A velocity constraint, linear in the speeds (one dependent speed each).
    pub fn add_nonholonomic_constraint(&mut self, c: Expr) {
        self.nonholonomic.push(c);
    }

    /// Take back the velocity constraint `c` (an extension that replaces it: a tyre's lateral slip
    /// instead of a knife edge's); an error if it is not one of the system's.
    pub fn remove_nonholonomic_constraint(&mut self, c: Expr) -> Result<(), MechanicsError> {
        let at = self.nonholonomic.iter().position(|&k| k == c);
        let at =
            at.ok_or_else(|| MechanicsError::NotDeclared { what: format!("the velocity constraint {c}") })?;
        self.nonholonomic.remove(at);
        Ok(())
    }

    /// Make a dependent speed independent again (its constraint taken back).
    pub fn make_speed_independent(&mut self, u: Expr) {
        self.dependent.retain(|&x| x != u);
    }

    /// The kinematic differential equation of coordinate `q`: `q' = rhs(q, u)` instead of its own
    /// speed (speeds that are not the coordinates' rates: a contact's velocity in a turning frame).
    /// An error if `q` is not a coordinate; `rhs` is checked with the equations.
    pub fn set_kinematics(&mut self, q: Expr, rhs: Expr) -> Result<(), MechanicsError> {
        if !self.of_kind(Kind::Coordinate).contains(&q) {
            return Err(MechanicsError::NotDeclared { what: format!("the coordinate {q}") });
        }
        self.kinematics.retain(|k| k.0 != q);
        self.kinematics.push((q, rhs));
        Ok(())
    }

    /// A named output of the state (besides the energies, which every model has), linearised: its
    /// Jacobians are generated, so a linear model has it as a row of `C`.
    pub fn add_output(&mut self, name: &str, doc: &str, unit: &str, expr: Expr) {
        let (name, doc, unit) = (name.to_string(), doc.to_string(), unit.to_string());
        self.outputs.push(Output { name, doc, unit, expr, linear: true });
    }

    /// Give the output named `name` the role `role` (`front_lateral`).
    pub fn set_output_role(&mut self, role: &str, name: &str) {
        self.roles.outputs.push((role.to_string(), name.to_string()));
    }

    /// Give the coordinate `q` the role `role` (`roll`, `steer`).
    pub fn set_coordinate_role(&mut self, role: &str, q: Expr) {
        self.roles.coordinates.push((role.to_string(), q));
    }

    /// Gives parameter `p` a role analyses look it up by (`gravity`, the magnitude the canonical
    /// form's stiffness is divided by).
    pub fn set_parameter_role(&mut self, role: &str, p: Expr) {
        self.roles.parameters.push((role.to_string(), p));
    }

    /// The forward speed is `coefficient * parameter * speed` (the bicycle: `-1 * rr * u6`).
    pub fn set_forward_speed(&mut self, speed: Expr, parameter: Expr, coefficient: f64) {
        self.roles.forward_speed = Some((speed, parameter, coefficient));
    }

    /// The coordinate `q` turns the whole system about the ground's vertical `n3` (positive from `n1`
    /// to `n2`), and `ux`, `uy` are velocity components along `n1`, `n2`. Generation then evaluates
    /// the accelerations at zero heading where that is a symmetry (see [`crate::heading`]).
    pub fn set_heading(&mut self, q: Expr, ux: Expr, uy: Expr) {
        self.roles.heading = Some((q, ux, uy));
    }

    /// Take back the heading symmetry (a model whose ground-plane speeds are in the turning frame:
    /// its equations do not depend on the heading at all).
    pub fn clear_heading(&mut self) {
        self.roles.heading = None;
    }

    /// The speed `u` may be nonzero at a steady operating point (a flywheel's spin rate).
    pub fn add_nominal_rate(&mut self, u: Expr) {
        self.roles.nominal_rates.push(u);
    }

    /// The reduced linear model about the steady operating point keeps the coordinate `q` and its
    /// speed (the bicycle's roll and steer, a rider's lean).
    pub fn add_reduced_coordinate(&mut self, q: Expr) {
        self.roles.reduced_coordinates.push(q);
        if let Some(&(_, u)) = self.pairs.iter().find(|p| p.0 == q) {
            self.roles.reduced_speeds.push(u);
        }
    }

    /// The reduced linear model keeps the speed `u` without its coordinate (one that is ignorable:
    /// a contact's slip speed, a heading's rate).
    pub fn add_reduced_speed(&mut self, u: Expr) {
        self.roles.reduced_speeds.push(u);
    }

    /// The reduced linear model keeps the input `r`.
    pub fn add_reduced_input(&mut self, r: Expr) {
        self.roles.reduced_inputs.push(r);
    }

    /// Start Newton's method for the nominal configuration from `value` for the dependent coordinate
    /// `q` (zero otherwise).
    pub fn set_guess(&mut self, q: Expr, value: f64) {
        self.roles.guesses.push((q, value));
    }

    fn of_kind(&self, kind: Kind) -> Vec<Expr> {
        self.declared.iter().filter(|d| d.kind == kind).map(|d| d.expr).collect()
    }

    /// Every mass as declared so far, bodies then particles: (mass centre, mass). A contact's
    /// static normal load sums them.
    pub fn masses(&self) -> Vec<(Point, Expr)> {
        let bodies = self.bodies.iter().map(|b| (b.mass_center, b.mass));
        bodies.chain(self.particles.iter().map(|p| (p.point, p.mass))).collect()
    }

    /// Potential energy: gravity (`-m g . r` for each mass centre `r` from the origin) and the
    /// elements' springs.
    pub fn potential_energy(&self) -> Result<Expr, MechanicsError> {
        let mut terms = Vec::new();
        if let Some(g) = &self.gravity {
            for (point, mass) in self.masses() {
                terms.push(-(mass * point.pos_from(self.origin)?.dot(g)?));
            }
        }
        for e in &self.elements {
            terms.push(e.potential_energy()?);
        }
        Ok(Expr::sum(terms))
    }

    /// Kane's method set up for the system as declared.
    pub fn kanes_method(&self) -> Result<KanesMethod, MechanicsError> {
        let (q, u) = (self.of_kind(Kind::Coordinate), self.of_kind(Kind::Speed));
        let dependent = |list: &[Expr]| -> Vec<Expr> {
            list.iter().copied().filter(|x| self.dependent.contains(x)).collect()
        };
        let mut km = KanesMethod::new(self.frame);
        km.coordinates(&q, &dependent(&q)).speeds(&u, &dependent(&u));
        // Each coordinate's own kinematics, else its speed; a state given none is refused by
        // `KanesMethod` (`MissingKinematics`).
        for &qi in &q {
            let own =
                self.kinematics.iter().find(|k| k.0 == qi).or_else(|| self.pairs.iter().find(|p| p.0 == qi));
            if let Some(&(_, rhs)) = own {
                km.kinematic(qi, rhs);
            }
        }
        for &f in &self.holonomic {
            km.holonomic(f);
        }
        for &c in &self.nonholonomic {
            km.nonholonomic(c);
        }
        for body in &self.bodies {
            km.body(body.clone());
        }
        for particle in &self.particles {
            km.particle(particle.clone());
        }
        if let Some(g) = &self.gravity {
            for (point, mass) in self.masses() {
                km.load(Load::Force(point, g.clone() * mass));
            }
        }
        for load in &self.loads {
            km.load(load.clone());
        }
        for element in &self.elements {
            for load in element.loads()? {
                km.load(load);
            }
        }
        km.inputs(&self.of_kind(Kind::Input)).parameters(&self.of_kind(Kind::Parameter));
        Ok(km)
    }

    /// Derive the equations and describe the model for code generation, with the kinetic and
    /// potential energies as outputs.
    pub fn describe(&self, name: &str, doc: &str, source: &str) -> Result<ModelDescription, MechanicsError> {
        let equations = self.kanes_method()?.equations()?;
        let mut outputs = vec![
            Output {
                name: "kinetic_energy".into(),
                doc: "kinetic energy of all bodies".into(),
                unit: "J".into(),
                expr: equations.kinetic_energy(),
                linear: false,
            },
            Output {
                name: "potential_energy".into(),
                doc: "potential energy: gravity, and springs".into(),
                unit: "J".into(),
                expr: self.potential_energy()?,
                linear: false,
            },
        ];
        // An output may be written with coordinates' rates (a wheel's angular velocity): they are
        // replaced by the kinematics, as in the equations.
        let rates: Vec<(Expr, Expr)> =
            equations.coordinates.iter().map(|q| q.dt()).zip(equations.kinematics.iter().copied()).collect();
        outputs.extend(self.outputs.iter().map(|o| Output { expr: o.expr.subs(&rates), ..o.clone() }));
        let description = ModelDescription {
            name: name.to_string(),
            doc: doc.to_string(),
            source: source.to_string(),
            components: self.components.clone(),
            equations,
            variables: self.declared.iter().map(|d| d.variable.clone()).collect(),
            outputs,
            roles: self.roles.clone(),
            rules: self.rules.clone(),
            bodies: self
                .bodies
                .iter()
                .zip(&self.body_components)
                .map(|(b, c)| self.describe_body(b, c))
                .collect::<Result<_, _>>()?,
            derived: self.derived.clone(),
        };
        description.validate()?;
        Ok(description)
    }

    /// A body's mass, central inertia `[xx, yy, zz, xy, yz, zx]` in its inertia's frame, and its
    /// pose: the mass centre from the origin along the inertial axes, and that frame's direction
    /// cosines in the inertial frame.
    fn describe_body(&self, body: &RigidBody, component: &str) -> Result<BodyDescription, MechanicsError> {
        let m = &body.inertia.matrix;
        let r = body.mass_center.pos_from(self.origin)?;
        let n = self.frame;
        Ok(BodyDescription {
            name: body.name.clone(),
            component: component.to_string(),
            mass: body.mass,
            inertia: [m[0][0], m[1][1], m[2][2], m[0][1], m[1][2], m[2][0]],
            position: [r.dot(&n.x())?, r.dot(&n.y())?, r.dot(&n.z())?],
            dcm: n.dcm(body.inertia.frame)?,
        })
    }
}
