#!/usr/bin/env python3
"""The coupled drilling system as an SSP file (System Structure and Parameterization 1.0): the
two FMUs, master.py's wiring (`CONNECTIONS`) and a parameter set, for any SSP tool.

`SystemStructure.ssd` and `parameters.ssv` beside this file are generated from master.py by
`write_sources()` (a test keeps them current); `pack()` zips them with the two FMUs into a
`.ssp`:

    DrillingSystem.ssp
      SystemStructure.ssd          components drill (DrillModel) and fogmwd (FogMwd), connections
      resources/DrillModel.fmu
      resources/FogMwd.fmu
      resources/parameters.ssv     the system's parameter set, names prefixed by the component

An SSP simulator steps the components from the connector values at t (Jacobi order). fmpy's
`fmpy.ssp.simulation.simulate_ssp` (0.3.32) starts every connector at 0 rather than at the
outputs after initialization, so FogMwd's first step gets zero specific force: master.py's
`run(order="jacobi", start_inputs="zeros")` is that run (docs/coupled.md gives the figures).

    python examples/coupled/ssp.py --out out/DrillingSystem.ssp
"""

import argparse
import pathlib
import sys
import zipfile
from xml.sax.saxutils import quoteattr

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import master  # noqa: E402

SSD = HERE / "SystemStructure.ssd"
SSV = HERE / "parameters.ssv"
SSV_RESOURCE = "resources/parameters.ssv"
NS = ('xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
      'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
      'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"')
# FogMwd's outputs the system exposes as connectors (recorded by an SSP simulator).
FOGMWD_OUTPUTS = master.ESTIMATE
DRILL_OUTPUTS = master.TRUTH[:-1]  # tally.md is wired already
# The parameter set: DrillModel's plan (a short one: three 2 m stands at 2 m/min with 20 s
# connections), FogMwd in external mode with the method and seed, both on the same tie-in (their
# start values); FogMwd's initial velocity is DrillModel's initial truth (`initial_velocity`).
PLAN = {"plan.standLength": 2.0, "plan.connectionDuration": 20.0, "plan.duration": 300.0}
FOGMWD = {"source": 0, "method": 3, "sensor.seed": 1}


def _connector(name, kind, ty):
    return f'          <ssd:Connector name={quoteattr(name)} kind="{kind}"><ssc:{ty}/></ssd:Connector>'


def ssd_text():
    """SystemStructure.ssd from master.py's wiring."""
    types = {"drilling.active": "Boolean"}
    drill = [_connector(d, "output", types.get(d, "Real")) for d, _ in master.CONNECTIONS]
    drill += [_connector(d, "output", "Real") for d in DRILL_OUTPUTS]
    fog = [_connector(f, "input", types.get(f, "Real")) for _, f in master.CONNECTIONS]
    fog += [_connector(f, "output", "Real") for f in FOGMWD_OUTPUTS]
    conns = [f'      <ssd:Connection startElement="drill" startConnector={quoteattr(d)} '
             f'endElement="fogmwd" endConnector={quoteattr(f)}/>' for d, f in master.CONNECTIONS]
    return "\n".join([
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<!-- Generated from examples/coupled/master.py by examples/coupled/ssp.py; do not edit. -->",
        f'<ssd:SystemStructureDescription {NS} version="1.0" name="CoupledDrilling">',
        '  <ssd:System name="DrillingSystem" description="DrillModel drives FogMwd (examples/coupled/master.py)">',
        "    <ssd:ParameterBindings>",
        f'      <ssd:ParameterBinding source="{SSV_RESOURCE}"/>',
        "    </ssd:ParameterBindings>",
        "    <ssd:Elements>",
        '      <ssd:Component name="drill" type="application/x-fmu-sharedlibrary" source="resources/DrillModel.fmu">',
        "        <ssd:Connectors>", *drill, "        </ssd:Connectors>",
        "      </ssd:Component>",
        '      <ssd:Component name="fogmwd" type="application/x-fmu-sharedlibrary" source="resources/FogMwd.fmu">',
        "        <ssd:Connectors>", *fog, "        </ssd:Connectors>",
        "      </ssd:Component>",
        "    </ssd:Elements>",
        "    <ssd:Connections>", *conns, "    </ssd:Connections>",
        "  </ssd:System>",
        "</ssd:SystemStructureDescription>",
        "",
    ])


def initial_velocity(drill_fmu):
    """DrillModel's true velocity after initialization on PLAN (master.INITIAL's rows)."""
    import tempfile

    with tempfile.TemporaryDirectory(prefix="ssp-") as tmp:
        drill = master.Slave(drill_fmu, "drill", tmp)
        drill.set(PLAN)
        drill.fmu.exitInitializationMode()
        v = drill.get([d for d, f in master.INITIAL if f.startswith("initial.velocity")])
        drill.free()
    return {f: v[d] for d, f in master.INITIAL if f.startswith("initial.velocity")}


def ssv_text(velocity):
    """parameters.ssv: the plan on `drill`, the method, seed and initial velocity on `fogmwd`."""
    rows = [(f"drill.{k}", "Real", v) for k, v in PLAN.items()]
    rows += [(f"fogmwd.{k}", "Integer", v) for k, v in FOGMWD.items()]
    rows += [(f"fogmwd.{k}", "Real", v) for k, v in velocity.items()]
    params = [f'    <ssv:Parameter name={quoteattr(n)}><ssv:{t} value="{v!r}"/></ssv:Parameter>'
              for n, t, v in rows]
    return "\n".join([
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<!-- Generated from examples/coupled/master.py by examples/coupled/ssp.py; do not edit. -->",
        f'<ssv:ParameterSet {NS} version="1.0" name="shortPlan">',
        "  <ssv:Parameters>", *params, "  </ssv:Parameters>",
        "</ssv:ParameterSet>",
        "",
    ])


def write_sources(drill_fmu):
    SSD.write_text(ssd_text())
    SSV.write_text(ssv_text(initial_velocity(drill_fmu)))


def pack(out, drill_fmu, fogmwd_fmu):
    """The .ssp: the checked-in SSD and SSV with the two FMUs."""
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(SSD, "SystemStructure.ssd")
        z.write(SSV, SSV_RESOURCE)
        z.write(drill_fmu, "resources/DrillModel.fmu")
        z.write(fogmwd_fmu, "resources/FogMwd.fmu")
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--drill-fmu", default=str(master.REPO / "target/fmu/DrillModel.fmu"))
    p.add_argument("--fogmwd-fmu", default=str(master.REPO / "target/fmu/FogMwd.fmu"))
    p.add_argument("--out", default=str(master.REPO / "out" / "DrillingSystem.ssp"))
    p.add_argument("--write-sources", action="store_true",
                   help="regenerate SystemStructure.ssd and parameters.ssv from master.py")
    a = p.parse_args(argv)
    if a.write_sources:
        write_sources(a.drill_fmu)
    print(pack(a.out, a.drill_fmu, a.fogmwd_fmu))


if __name__ == "__main__":
    main()
