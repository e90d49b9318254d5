//! `modelDescription.xml` (FMI 2.0 §2.2) generated from a variable table, and the GUID as a
//! hash of the table's XML, so the description and the binary can never drift apart.

use crate::table::{Causality, Start, Ty, Var, Variability};
use std::fmt::Write;

/// A unit with its SI base-unit exponents and factor (FMI 2.0 §2.2.2).
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub factor: f64,
}

/// One item of an enumeration type (FMI 2.0 §2.2.3 `SimpleType`/`Enumeration`/`Item`); its
/// value is its position in [`Enumeration::items`].
#[derive(Debug, Clone, Copy)]
pub struct EnumItem {
    pub name: &'static str,
    pub description: &'static str,
}

/// An enumeration type and the Integer variable declared with it: the variable is written as
/// `<Enumeration declaredType=…>` and read and set with fmi2GetInteger/fmi2SetInteger (§2.2.7);
/// its min and max must be the first and last item's values.
#[derive(Debug, Clone, Copy)]
pub struct Enumeration {
    pub type_name: &'static str,
    pub description: &'static str,
    pub variable: &'static str,
    pub items: &'static [EnumItem],
}

/// Units the FMUs share (FMI 2.0 §2.2.2), by name: an FMU lists the ones its table uses.
pub mod units {
    use super::Unit;
    const RAD_PER_DEG: f64 = std::f64::consts::PI / 180.0;
    const fn unit(name: &'static str, m: i32, s: i32, rad: i32, factor: f64) -> Unit {
        Unit {
            name,
            kg: 0,
            m,
            s,
            rad,
            factor,
        }
    }
    pub const ONE: Unit = unit("1", 0, 0, 0, 1.0);
    pub const HZ: Unit = unit("Hz", 0, -1, 0, 1.0);
    pub const S: Unit = unit("s", 0, 1, 0, 1.0);
    pub const M: Unit = unit("m", 1, 0, 0, 1.0);
    pub const M_PER_S: Unit = unit("m/s", 1, -1, 0, 1.0);
    pub const M_PER_MIN: Unit = unit("m/min", 1, -1, 0, 1.0 / 60.0);
    pub const M_PER_S2: Unit = unit("m/s2", 1, -2, 0, 1.0);
    /// A vibration's mean square acceleration.
    pub const M2_PER_S4: Unit = unit("m2/s4", 2, -4, 0, 1.0);
    pub const RAD_PER_S: Unit = unit("rad/s", 0, -1, 1, 1.0);
    pub const DEG: Unit = unit("deg", 0, 0, 1, RAD_PER_DEG);
    pub const DEG_PER_S: Unit = unit("deg/s", 0, -1, 1, RAD_PER_DEG);
    pub const DEG_PER_H: Unit = unit("deg/h", 0, -1, 1, RAD_PER_DEG / 3600.0);
    pub const DEG_PER_30M: Unit = unit("deg/30m", -1, 0, 1, RAD_PER_DEG / 30.0);
    // The field effects' parameters (fogmwd::scenario::field).
    const G0: f64 = 9.80665;
    pub const PER_M: Unit = unit("1/m", -1, 0, 0, 1.0);
    pub const RAD_PER_M: Unit = unit("rad/m", -1, 0, 1, 1.0);
    pub const PER_H: Unit = unit("1/h", 0, -1, 0, 1.0 / 3600.0);
    pub const G: Unit = unit("g", 1, -2, 0, G0);
    pub const RPM: Unit = unit("rpm", 0, -1, 1, 2.0 * std::f64::consts::PI / 60.0);
    pub const UG_PER_G2: Unit = unit("ug/g2", -1, 2, 0, 1e-6 / G0);
    pub const DEG_PER_H_PER_G: Unit = unit("deg/h/g", -1, 1, 1, RAD_PER_DEG / 3600.0 / G0);
}

/// The log categories (FMI 2.0 §2.2.4) of the reference FMUs, `logEvents` described by the FMU.
pub const fn log_categories(events: &'static str) -> [(&'static str, &'static str); 6] {
    [
        ("logEvents", events),
        ("logStatusWarning", "Calls that return fmi2Warning"),
        ("logStatusDiscard", "Calls that return fmi2Discard"),
        ("logStatusError", "Calls that return fmi2Error"),
        ("logStatusFatal", "Calls that return fmi2Fatal"),
        ("logAll", "Every message"),
    ]
}

/// The FMUs' `version` attribute: the workspace version, which `fogmwd --version` prints too.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// The FMUs' `generationTool` attribute.
pub const GENERATION_TOOL: &str = concat!("fogmwd ", env!("CARGO_PKG_VERSION"));

/// Everything of a `modelDescription.xml` that is not the variable table.
#[derive(Debug, Clone, Copy)]
pub struct Description {
    /// `modelName` and `modelIdentifier` (the library's name in `binaries/linux64/`).
    pub model_identifier: &'static str,
    pub description: &'static str,
    /// The source file named in the "generated from" comment.
    pub generated_from: &'static str,
    pub units: &'static [Unit],
    /// Units with a half-integer power of time (random-walk densities): FMI 2.0 base units take
    /// integer exponents only (§2.2.2), so these are declared by name without a `BaseUnit`.
    pub units_without_base: &'static [&'static str],
    pub log_categories: &'static [(&'static str, &'static str)],
    /// `DefaultExperiment`: start, stop and step (s).
    pub default_experiment: (f64, f64, f64),
    pub variables: &'static [Var],
    /// Integer variables declared with an enumeration type.
    pub enumerations: &'static [Enumeration],
    /// The checked-in copy of the description, relative to the crate's manifest directory.
    pub checked_in: &'static str,
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A Real in the shortest form that parses back to the same `f64` (Rust's `{}` does that).
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn fmt_bound(ty: Ty, x: f64) -> String {
    match ty {
        Ty::Integer => format!("{}", x as i64),
        _ => real(x),
    }
}

/// The `<TypeDefinitions>` of the enumerations (empty without any).
fn type_definitions_xml(enums: &[Enumeration]) -> String {
    if enums.is_empty() {
        return String::new();
    }
    let mut out = String::from("  <TypeDefinitions>\n");
    for e in enums {
        let _ = writeln!(
            out,
            "    <SimpleType name=\"{}\" description=\"{}\">\n      <Enumeration>",
            xml_escape(e.type_name),
            xml_escape(e.description)
        );
        for (value, item) in e.items.iter().enumerate() {
            let _ = writeln!(
                out,
                "        <Item name=\"{}\" value=\"{value}\" description=\"{}\"/>",
                xml_escape(item.name),
                xml_escape(item.description)
            );
        }
        out.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    out.push_str("  </TypeDefinitions>\n");
    out
}

/// The `<TypeDefinitions>`, `<ModelVariables>` and `<ModelStructure>` parts: everything the
/// GUID is a hash of.
pub fn variables_xml(table: &[Var], enums: &[Enumeration]) -> String {
    let mut out = String::from("  <ModelVariables>\n");
    for (i, v) in table.iter().enumerate() {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        };
        let initial = if v.causality == Causality::Parameter {
            " initial=\"exact\""
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "    <!-- {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{causality}\" variability=\"{variability}\"{initial} description=\"{}\">",
            i + 1,
            xml_escape(v.name),
            v.vr,
            xml_escape(v.description)
        );
        let bounds = |out: &mut String| {
            if v.causality != Causality::Output {
                if v.min.is_finite() {
                    let _ = write!(out, " min=\"{}\"", fmt_bound(v.ty, v.min));
                }
                if v.max.is_finite() {
                    let _ = write!(out, " max=\"{}\"", fmt_bound(v.ty, v.max));
                }
            }
        };
        let mut elem = String::new();
        match (v.ty, v.start) {
            (Ty::Real, start) => {
                let _ = write!(elem, "      <Real unit=\"{}\"", v.unit);
                bounds(&mut elem);
                if let Start::Real(s) = start {
                    let _ = write!(elem, " start=\"{}\"", real(s));
                }
            }
            (Ty::Integer, start) => {
                match enums.iter().find(|e| e.variable == v.name) {
                    Some(e) => {
                        let _ = write!(
                            elem,
                            "      <Enumeration declaredType=\"{}\"",
                            xml_escape(e.type_name)
                        );
                    }
                    None => elem.push_str("      <Integer"),
                }
                bounds(&mut elem);
                if let Start::Integer(s) = start {
                    let _ = write!(elem, " start=\"{s}\"");
                }
            }
            (Ty::Boolean, start) => {
                elem.push_str("      <Boolean");
                if let Start::Boolean(s) = start {
                    let _ = write!(elem, " start=\"{s}\"");
                }
            }
            (Ty::String, start) => {
                elem.push_str("      <String");
                if let Start::String(s) = start {
                    let _ = write!(elem, " start=\"{}\"", xml_escape(s));
                }
            }
        }
        elem.push_str("/>\n");
        out.push_str(&elem);
        out.push_str("    </ScalarVariable>\n");
    }
    out.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs: Vec<usize> = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    for i in &outputs {
        let _ = writeln!(out, "      <Unknown index=\"{i}\"/>");
    }
    out.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(out, "      <Unknown index=\"{i}\"/>");
    }
    out.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
    out
}

fn hashed_xml(d: &Description) -> String {
    type_definitions_xml(d.enumerations) + &variables_xml(d.variables, d.enumerations)
}

/// 128-bit FNV-1a (two 64-bit lanes with distinct offset bases) of the text.
fn fnv1a_128(text: &str) -> [u64; 2] {
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let mut lanes = [0xcbf2_9ce4_8422_2325u64, 0x6c62_272e_07bb_0142u64];
    for (n, lane) in lanes.iter_mut().enumerate() {
        for b in text.bytes().chain(std::iter::once(n as u8)) {
            *lane ^= u64::from(b);
            *lane = lane.wrapping_mul(PRIME);
        }
    }
    lanes
}

/// The GUID: a hash of the variable table's and type definitions' XML, so it changes whenever
/// they do (FMI 2.0 §2.2.1: the guid identifies the modelDescription the binary was built for).
pub fn guid(d: &Description) -> String {
    let [a, b] = fnv1a_128(&hashed_xml(d));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The complete `modelDescription.xml` (FMI 2.0 §2.2).
pub fn model_description(d: &Description) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<!-- Generated from {} by `fogmwd fmu`; do not edit by hand. -->",
        d.generated_from
    );
    let _ = writeln!(
        out,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" \
         description=\"{}\" version=\"{}\" \
         generationTool=\"{}\" variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">",
        d.model_identifier,
        guid(d),
        xml_escape(d.description),
        VERSION,
        GENERATION_TOOL
    );
    // The capabilities every FMU of this crate has: synchronous doStep, variable steps, saved
    // and serialized states, no memory callbacks, inputs held over a step.
    let _ = writeln!(
        out,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" needsExecutionTool=\"false\" \
         canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         providesDirectionalDerivative=\"false\"/>",
        d.model_identifier
    );
    out.push_str("  <UnitDefinitions>\n");
    for u in d.units {
        let mut base = String::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(base, " {k}=\"{e}\"");
            }
        }
        if u.factor != 1.0 {
            let _ = write!(base, " factor=\"{}\"", real(u.factor));
        }
        let _ = writeln!(
            out,
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>",
            u.name
        );
    }
    for name in d.units_without_base {
        let _ = writeln!(out, "    <Unit name=\"{name}\"/>");
    }
    out.push_str("  </UnitDefinitions>\n");
    out.push_str(&type_definitions_xml(d.enumerations));
    out.push_str("  <LogCategories>\n");
    for (name, desc) in d.log_categories {
        let _ = writeln!(
            out,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            xml_escape(desc)
        );
    }
    out.push_str("  </LogCategories>\n");
    let (start, stop, step) = d.default_experiment;
    let _ = writeln!(
        out,
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        real(start),
        real(stop),
        real(step)
    );
    out.push_str(&variables_xml(d.variables, d.enumerations));
    out.push_str("</fmiModelDescription>\n");
    out
}

/// Checks a table against its description: value references are positions, names unique and
/// never both a leaf and the parent of another name in the structured naming (`a` and `a.b`),
/// every row described, every Real's unit defined, start values exactly on the non-outputs,
/// every enumeration on an Integer whose range is its items'. Each FMU's tests call it.
pub fn check_table(d: &Description) -> Result<(), String> {
    for e in d.enumerations {
        let v = d
            .variables
            .iter()
            .find(|v| v.name == e.variable)
            .ok_or_else(|| format!("enumeration {} on no variable {}", e.type_name, e.variable))?;
        let last = e.items.len() as f64 - 1.0;
        if v.ty != Ty::Integer || v.min != 0.0 || v.max != last || e.items.is_empty() {
            return Err(format!(
                "{}: an enumeration variable is an Integer with range 0 to {last} (its items)",
                v.name
            ));
        }
    }
    for v in d.variables {
        let parent = format!("{}.", v.name);
        if let Some(child) = d.variables.iter().find(|w| w.name.starts_with(&parent)) {
            return Err(format!(
                "{} is a variable and the parent of {} (structured naming, FMI 2.0 §2.2.9)",
                v.name, child.name
            ));
        }
    }
    let mut names = std::collections::HashSet::new();
    for (i, v) in d.variables.iter().enumerate() {
        if v.vr as usize != i {
            return Err(format!(
                "{}: value reference {} at position {i}",
                v.name, v.vr
            ));
        }
        if !names.insert(v.name) {
            return Err(format!("duplicate {}", v.name));
        }
        if v.description.is_empty() {
            return Err(format!("{} has no description", v.name));
        }
        if v.ty == Ty::Real
            && !(d.units.iter().any(|u| u.name == v.unit) || d.units_without_base.contains(&v.unit))
        {
            return Err(format!(
                "{} has unit {:?} with no definition",
                v.name, v.unit
            ));
        }
        if (v.causality == Causality::Output) != (v.start == Start::None) {
            return Err(format!(
                "{}: outputs and only outputs have no start",
                v.name
            ));
        }
    }
    Ok(())
}

/// The checked-in `modelDescription.xml` is the generated one: with the environment variable
/// `FOGMWD_WRITE_MODEL_DESCRIPTION` set, a stale copy is rewritten instead. `manifest_dir` is the
/// FMU crate's `CARGO_MANIFEST_DIR`; the error says how to regenerate.
pub fn check_checked_in(d: &Description, manifest_dir: &str) -> Result<(), String> {
    let path = std::path::Path::new(manifest_dir).join(d.checked_in);
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    let generated = model_description(d);
    if on_disk == generated {
        return Ok(());
    }
    if std::env::var_os("FOGMWD_WRITE_MODEL_DESCRIPTION").is_some() {
        return std::fs::write(&path, &generated).map_err(|e| format!("{}: {e}", path.display()));
    }
    Err(format!(
        "{} is out of date with {}: regenerate it with \
         FOGMWD_WRITE_MODEL_DESCRIPTION=1 cargo test --release -p <the FMU crate> checked_in",
        path.display(),
        d.generated_from
    ))
}

/// The two tests every FMU's description gets: its table passes [`check_table`], and the
/// checked-in `modelDescription.xml` is the generated one ([`check_checked_in`]). Invoke in the
/// module that defines the `Description` constant, with its name.
#[macro_export]
macro_rules! description_tests {
    ($d:ident) => {
        #[cfg(test)]
        mod description_tests {
            #[test]
            fn value_references_are_positions_and_names_are_unique() {
                $crate::description::check_table(&super::$d).unwrap();
            }

            #[test]
            fn checked_in_model_description_is_the_generated_one() {
                $crate::description::check_checked_in(&super::$d, env!("CARGO_MANIFEST_DIR"))
                    .unwrap();
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    const fn var(name: &'static str, vr: u32, ty: Ty, caus: Causality, start: Start) -> Var {
        Var {
            name,
            vr,
            ty,
            causality: caus,
            variability: Variability::Fixed,
            unit: "m",
            start,
            min: 0.0,
            max: 1.0,
            description: "x",
        }
    }

    const ITEMS: &[EnumItem] = &[
        EnumItem {
            name: "A",
            description: "first",
        },
        EnumItem {
            name: "B",
            description: "second",
        },
    ];

    const fn description(
        variables: &'static [Var],
        enumerations: &'static [Enumeration],
    ) -> Description {
        Description {
            model_identifier: "T",
            description: "test",
            generated_from: "here",
            units: &[units::M],
            units_without_base: &[],
            log_categories: &[],
            default_experiment: (0.0, 1.0, 1.0),
            variables,
            enumerations,
            checked_in: "none.xml",
        }
    }

    #[test]
    fn guid_changes_with_the_table_and_the_types() {
        const T: &[Var] = &[var(
            "x",
            0,
            Ty::Integer,
            Causality::Parameter,
            Start::Integer(1),
        )];
        const E: &[Enumeration] = &[Enumeration {
            type_name: "Choice",
            description: "which",
            variable: "x",
            items: ITEMS,
        }];
        let plain = guid(&description(T, &[]));
        assert_eq!(plain.len(), 38);
        let with_enum = description(T, E);
        assert_ne!(guid(&with_enum), plain);
        check_table(&with_enum).unwrap();
        let xml = model_description(&with_enum);
        assert!(
            xml.contains("<Enumeration declaredType=\"Choice\" min=\"0\" max=\"1\" start=\"1\"/>"),
            "{xml}"
        );
        assert!(
            xml.contains("<Item name=\"B\" value=\"1\" description=\"second\"/>"),
            "{xml}"
        );
        let [a, _] = fnv1a_128(&hashed_xml(&with_enum));
        let [b, _] = fnv1a_128(&(hashed_xml(&with_enum) + " "));
        assert_ne!(a, b);
    }

    #[test]
    fn a_name_is_never_a_leaf_and_a_parent() {
        const T: &[Var] = &[
            var("a", 0, Ty::Real, Causality::Parameter, Start::Real(0.0)),
            var("a.b", 1, Ty::Real, Causality::Parameter, Start::Real(0.0)),
        ];
        let e = check_table(&description(T, &[])).unwrap_err();
        assert!(e.contains("a is a variable and the parent of a.b"), "{e}");
    }

    #[test]
    fn an_enumeration_range_is_its_items() {
        const T: &[Var] = &[Var {
            max: 5.0,
            ..var("x", 0, Ty::Integer, Causality::Parameter, Start::Integer(1))
        }];
        const E: &[Enumeration] = &[Enumeration {
            type_name: "Choice",
            description: "which",
            variable: "x",
            items: ITEMS,
        }];
        assert!(check_table(&description(T, E)).is_err());
    }
}
