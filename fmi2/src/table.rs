//! The variable table of an FMU: the one source of truth for value references, names,
//! causality, units, start values and accepted ranges. Each FMU writes its list with
//! [`variables!`](crate::variables); `modelDescription.xml` is generated from it
//! ([`crate::description`]), and the values an instance holds are [`Values`].

/// FMI 2.0 base types (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

/// FMI 2.0 causality (§2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI 2.0 variability (§2.2.7): parameters are `fixed` (frozen at ExitInitializationMode),
/// inputs and outputs `continuous` (Real) or `discrete` (Integer, Boolean).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

/// A start value; outputs have none (`initial = "calculated"`, §2.2.7 Table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// One row of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Var {
    pub name: &'static str,
    pub vr: u32,
    pub ty: Ty,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit of a Real (empty for other types, which carry no unit in FMI 2.0).
    pub unit: &'static str,
    pub start: Start,
    /// Accepted range of a settable Real or Integer (inclusive); ±∞ = unbounded.
    pub min: f64,
    pub max: f64,
    pub description: &'static str,
}

/// Declares an FMU's variable table: an `Id` enum (value reference = position), a `vr` module of
/// `u32` constants, and `pub const VARIABLES: &[Var]` with `VARIABLES[vr].vr == vr`. Each row:
///
/// ```text
/// ID = "structured.name", Real|Integer|Boolean|String, Parameter|Input|Output,
///     Fixed|Discrete|Continuous, "unit", start, [min, max], "description";
/// ID = spec PATH, Parameter|Input, Fixed|Continuous;
/// ```
///
/// The second form is a Real declared from a parameter spec (any constant with the fields
/// `name`, `unit`, `min`, `max`, `default` and `description`, e.g. the core's
/// `fogmwd::scenario::spec`), so the FMUs and the core share one name, unit, range and default.
/// The rows are normalised one at a time: a long table needs a `recursion_limit` above its rows.
#[macro_export]
macro_rules! variables {
    (@rows [$($done:tt)*] $id:ident = spec $s:path, $caus:ident, $var:ident; $($rest:tt)*) => {
        $crate::variables!(@rows [$($done)*
            $id = ($s.name), Real, $caus, $var, ($s.unit), $crate::Start::Real($s.default),
                [$s.min, $s.max], ($s.description);
        ] $($rest)*);
    };
    // A field-effect parameter (`fogmwd::scenario::field::FieldSpec`): its spec, started at
    // its field preset's value.
    (@rows [$($done:tt)*] $id:ident = field $s:path, $caus:ident, $var:ident; $($rest:tt)*) => {
        $crate::variables!(@rows [$($done)*
            $id = ($s.spec.name), Real, $caus, $var, ($s.spec.unit),
                $crate::Start::Real($s.field_value), [$s.spec.min, $s.spec.max],
                ($s.spec.description);
        ] $($rest)*);
    };
    (@rows [$($done:tt)*] $id:ident = $name:expr, $ty:ident, $caus:ident, $var:ident,
        $unit:expr, $start:expr, [$min:expr, $max:expr], $desc:expr; $($rest:tt)*) => {
        $crate::variables!(@rows [$($done)*
            $id = $name, $ty, $caus, $var, $unit, $start, [$min, $max], $desc;
        ] $($rest)*);
    };
    (@rows [$( $id:ident = $name:expr, $ty:ident, $caus:ident, $var:ident, $unit:expr,
        $start:expr, [$min:expr, $max:expr], $desc:expr; )*]) => {
        /// Value references by name (the position in [`VARIABLES`]).
        #[allow(non_camel_case_types, clippy::upper_case_acronyms)]
        #[derive(Clone, Copy)]
        #[repr(u32)]
        enum Id { $($id),* }

        /// Value references as constants, for the code that reads and writes them.
        pub mod vr {
            $(pub const $id: u32 = super::Id::$id as u32;)*
        }

        /// Every variable; `VARIABLES[vr].vr == vr`.
        pub const VARIABLES: &[$crate::Var] = &[
            $($crate::Var {
                name: $name,
                vr: Id::$id as u32,
                ty: $crate::Ty::$ty,
                causality: $crate::Causality::$caus,
                variability: $crate::Variability::$var,
                unit: $unit,
                start: $start,
                min: $min,
                max: $max,
                description: $desc,
            }),*
        ];
    };
    ($($rows:tt)*) => {
        $crate::variables!(@rows [] $($rows)*);
    };
}

/// The row of a value reference of the given type, if there is one.
pub fn lookup(table: &'static [Var], vr: u32, ty: Ty) -> Option<&'static Var> {
    table.get(vr as usize).filter(|v| v.ty == ty)
}

/// Every variable's current value, indexed by value reference (one vector per base type; the
/// entries of other types are unused).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<String>,
}

impl Values {
    /// The start values of the table (outputs start at 0).
    pub fn start(table: &[Var]) -> Self {
        let n = table.len();
        let mut v = Values {
            real: vec![0.0; n],
            integer: vec![0; n],
            boolean: vec![false; n],
            string: vec![String::new(); n],
        };
        for (i, var) in table.iter().enumerate() {
            match var.start {
                Start::Real(x) => v.real[i] = x,
                Start::Integer(x) => v.integer[i] = x,
                Start::Boolean(x) => v.boolean[i] = x,
                Start::String(x) => v.string[i] = x.to_string(),
                Start::None => {}
            }
        }
        v
    }

    pub fn r(&self, vr: u32) -> f64 {
        self.real[vr as usize]
    }
    pub fn i(&self, vr: u32) -> i32 {
        self.integer[vr as usize]
    }
    pub fn b(&self, vr: u32) -> bool {
        self.boolean[vr as usize]
    }
    pub fn set(&mut self, vr: u32, x: f64) {
        self.real[vr as usize] = x;
    }
}

/// Checks a Real against its variable's range (FMI 2.0 §2.2.7 `min`/`max`); the message names
/// the variable and the accepted range.
pub fn check_real(var: &Var, x: f64) -> Result<(), String> {
    if x.is_finite() && x >= var.min && x <= var.max {
        Ok(())
    } else {
        Err(format!(
            "invalid {}: {x} (accepted: finite, {} to {} {})",
            var.name, var.min, var.max, var.unit
        ))
    }
}

pub fn check_integer(var: &Var, x: i32) -> Result<(), String> {
    let xf = f64::from(x);
    if xf >= var.min && xf <= var.max {
        Ok(())
    } else {
        Err(format!(
            "invalid {}: {x} (accepted: integer {} to {})",
            var.name, var.min, var.max
        ))
    }
}
