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

/// The `<ModelVariables>` … `<ModelStructure>` part: everything the GUID is a hash of.
pub fn variables_xml(table: &[Var]) -> String {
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
                elem.push_str("      <Integer");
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

/// The GUID: a hash of the variable table's XML, so it changes whenever the table does
/// (FMI 2.0 §2.2.1: the guid identifies the modelDescription the binary was built for).
pub fn guid(table: &[Var]) -> String {
    let [a, b] = fnv1a_128(&variables_xml(table));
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
        guid(d.variables),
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
    out.push_str("  </UnitDefinitions>\n  <LogCategories>\n");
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
    out.push_str(&variables_xml(d.variables));
    out.push_str("</fmiModelDescription>\n");
    out
}

/// Checks a table against its description: value references are positions, names unique,
/// every row described, every Real's unit defined, start values exactly on the non-outputs.
/// Each FMU's tests call it on its own table.
pub fn check_table(d: &Description) -> Result<(), String> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_changes_with_the_table() {
        const T: &[Var] = &[Var {
            name: "x",
            vr: 0,
            ty: Ty::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: "m",
            start: Start::None,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            description: "x",
        }];
        let g = guid(T);
        assert_eq!(g.len(), 38);
        let [a, _] = fnv1a_128(&variables_xml(T));
        let [b, _] = fnv1a_128(&(variables_xml(T) + " "));
        assert_ne!(a, b);
    }
}
