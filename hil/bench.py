#!/usr/bin/env python3
"""The hardware-in-the-loop turntable bench: FPGA frames streamed into FogMwd.fmu, timing checked.

The bench orchestrates; it owns no physics. The turntable program, the ideal signals, the noise,
the frame encoding, the levelling, gyrocompassing and calibration all come from the Rust core
through `fogmwd turntable --out/--analyse`; the frame layout and scales from
`fogmwd frames --describe`. Here: fault injection on the frame bytes, streaming one frame per
10 ms communication step into the FMU (as fast as possible or paced to real time on an absolute
monotonic schedule), reading the FMU's frame counters, checking them against what was injected
and against the core's own timing check of the stream as delivered, and the report.

Exit codes: 0 every limit met, 1 a limit exceeded (each named on stderr), 2 bad input.
See docs/hil.md for every flag.
"""

from __future__ import annotations

import argparse
import binascii
import ctypes
import gc
import json
import math
import os
import pathlib
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import canbus  # noqa: E402  (hil/canbus.py: the bench over a CAN bus, --can)


class BenchError(Exception):
    """Bad input or an environment problem: reported on stderr, exit code 2."""


# ---------------------------------------------------------------------------------------------
# Arguments


def _finite(lo: float, hi: float, name: str, lo_open: bool = False, hi_open: bool = False):
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} `{text}`: not a number") from None
        ok = math.isfinite(v) and (v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)
        if not ok:
            raise argparse.ArgumentTypeError(
                f"{name} {text}: accepted: {'(' if lo_open else '['}{lo}, {hi}{')' if hi_open else ']'}")
        return v
    return parse


def _count(name: str, hi: int = 10**9):
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} `{text}`: not an integer") from None
        if not 0 <= v <= hi:
            raise argparse.ArgumentTypeError(f"{name} {v}: accepted: 0 to {hi}")
        return v
    return parse


def _method_code(md, text: str) -> int:
    """The code of a method of the FMU's `method` enumeration, by name or code."""
    items = {i.name.upper(): int(i.value)
             for i in next(v for v in md.modelVariables if v.name == "method").declaredType.items}
    key = text.strip().upper()
    if key in items:
        return items[key]
    if key.isdigit() and int(key) in items.values():
        return int(key)
    raise BenchError(f"--method {text}: accepted: {', '.join(items)} or their codes "
                     f"{min(items.values())} to {max(items.values())}")


def _saturation(text: str):
    parts = text.split(":")
    if len(parts) != 3 or parts[0] not in ("x", "y", "z"):
        raise argparse.ArgumentTypeError(
            f"--saturate `{text}`: accepted: AXIS:FROM_S:TO_S with AXIS x, y or z")
    try:
        a, b = float(parts[1]), float(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(f"--saturate `{text}`: FROM_S and TO_S must be numbers") from None
    if not (math.isfinite(a) and math.isfinite(b) and 0 <= a < b):
        raise argparse.ArgumentTypeError(f"--saturate `{text}`: accepted: 0 <= FROM_S < TO_S, finite")
    return "xyz".index(parts[0]), a, b


# Flags forwarded to `fogmwd turntable --out` (the program and its errors) and to `--analyse`
# (the lab and the limits): (flag, argparse options, destination).
PROGRAM_FLAGS = ["positions", "dwell_s", "rates", "noise", "noise_format", "record_from_s",
                 "record_to_s", "seed", "accel_bias_m_s2", "accel_scale_factor_ppm",
                 "gyro_bias_deg_h", "gyro_scale_factor_ppm"]
LAB_FLAGS = ["latitude_deg", "longitude_deg", "height_m"]
LIMIT_FLAGS = ["max_inclination_error_deg", "max_toolface_error_deg", "max_azimuth_error_deg",
               "max_rejected_frames", "max_repaired_frames", "max_saturated_frames",
               "max_jitter_us", "max_accel_bias_error_ug", "max_accel_scale_factor_error_ppm",
               "max_gyro_bias_error_deg_h", "max_gyro_scale_factor_error_ppm"]


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="hil/bench.py",
        description="HIL turntable bench: frames from `fogmwd turntable` (or a recorded log), "
                    "faults injected, streamed into FogMwd.fmu, analysed by the core.")
    g = p.add_argument_group("tools")
    g.add_argument("--fogmwd", default=os.environ.get("FOGMWD_BIN", str(REPO / "target" / "release" / "fogmwd")),
                   help="the fogmwd binary (default: $FOGMWD_BIN or target/release/fogmwd)")
    g.add_argument("--fmu", default=str(REPO / "target" / "fmu" / "FogMwd.fmu"),
                   help="the FMU (default target/fmu/FogMwd.fmu, built by `fogmwd fmu`)")
    g.add_argument("--method", default="M3",
                   help="the FMU's estimator: a method of its `method` enumeration (INS, M1, …, M4) "
                        "or its code (default M3)")
    g.add_argument("--workdir", help="keep the generated and delivered frames here (default: a temporary folder, removed)")

    g = p.add_argument_group("program (passed to `fogmwd turntable --out`)")
    g.add_argument("--positions", help='"I,A,T;…" degrees, "six-position" or "none" (core default six-position)')
    g.add_argument("--dwell-s", type=_finite(0, 1e6, "--dwell-s", lo_open=True), help="dwell per static position (s; core default 60)")
    g.add_argument("--rates", help='constant-rate steps "AXIS,RATE_DEG_S,DURATION_S[,I,A,T];…"')
    g.add_argument("--noise", help="none | bias | synthetic | recorded:FILE (core default synthetic)")
    g.add_argument("--noise-format", choices=["recorded", "psins"], help="format of the recorded-noise file")
    g.add_argument("--record-from-s", type=_finite(0, 1e9, "--record-from-s"), help="replay window start (s)")
    g.add_argument("--record-to-s", type=_finite(0, 1e9, "--record-to-s", lo_open=True), help="replay window end (s)")
    g.add_argument("--seed", type=_count("--seed", 2**63), help="noise seed (core default 1)")
    for name in ("accel-bias-m-s2", "accel-scale-factor-ppm", "gyro-bias-deg-h", "gyro-scale-factor-ppm"):
        g.add_argument(f"--{name}", help="injected x,y,z (see `fogmwd turntable --help`)")
    g.add_argument("--log", help="stream this recorded frame log instead (a real turntable's), with --inputs")
    g.add_argument("--inputs", help="CSV of the log's commanded angles per frame (default LOG.csv)")
    g.add_argument("--description", help="program description with the injected values (default LOG.json if present)")

    g = p.add_argument_group("lab")
    g.add_argument("--latitude-deg", type=_finite(-89, 89, "--latitude-deg"), default=34.246)
    g.add_argument("--longitude-deg", type=_finite(-180, 360, "--longitude-deg"), default=108.910)
    g.add_argument("--height-m", type=_finite(-1e4, 1e5, "--height-m"), default=380.0)

    g = p.add_argument_group("faults (seeded by --fault-seed; each fault frame is at least 3 frames from any other)")
    g.add_argument("--fault-seed", type=_count("--fault-seed", 2**63), default=1)
    g.add_argument("--drop-fraction", type=_finite(0, 0.25, "--drop-fraction"), default=0.0,
                   help="fraction of frames dropped (0 to 0.25)")
    g.add_argument("--duplicate", type=_count("--duplicate"), default=0, help="frames sent twice")
    g.add_argument("--reorder", type=_count("--reorder"), default=0, help="adjacent pairs swapped")
    g.add_argument("--corrupt-crc", type=_count("--corrupt-crc"), default=0, help="frames with a corrupted CRC")
    g.add_argument("--jitter-us", type=_count("--jitter-us", 4999), default=0,
                   help="timestamp jitter, uniform integer in ±J µs on every frame (0 to 4999)")
    g.add_argument("--saturate", type=_saturation, action="append", default=[],
                   help="AXIS:FROM_S:TO_S: accelerometer word at full scale, saturation bit set, over "
                        "that window of frame time (repeatable)")

    canbus.add_arguments(p, _count)

    g = p.add_argument_group("streaming")
    g.add_argument("--realtime", action="store_true", help="pace one step per 10 ms on an absolute monotonic clock")
    g.add_argument("--rt-priority", type=_count("--rt-priority", 99),
                   help="run the streaming loop under SCHED_FIFO at this priority (1-99; needs the "
                        "privilege, as on a real bench) so other work on the machine cannot delay a step")
    g.add_argument("--max-frames", type=_count("--max-frames"), help="stream only the first N frames")
    g.add_argument("--max-deadline-misses", type=_count("--max-deadline-misses"), default=0,
                   help="steps finishing later than the 10 ms budget accepted (default 0)")

    g = p.add_argument_group("limits (passed to `fogmwd turntable --analyse`; core defaults in brackets)")
    g.add_argument("--max-inclination-error-deg", type=_finite(0, 180, "--max-inclination-error-deg"), help="[0.05]")
    g.add_argument("--max-toolface-error-deg", type=_finite(0, 360, "--max-toolface-error-deg"), help="[0.1]")
    g.add_argument("--max-azimuth-error-deg", type=_finite(0, 360, "--max-azimuth-error-deg"), help="[not checked]")
    g.add_argument("--max-rejected-frames", type=_count("--max-rejected-frames"), help="[0]")
    g.add_argument("--max-repaired-frames", type=_count("--max-repaired-frames"), help="[0]")
    g.add_argument("--max-saturated-frames", type=_count("--max-saturated-frames"), help="[0]")
    g.add_argument("--max-jitter-us", type=_finite(0, 1e6, "--max-jitter-us"), help="[100]")
    g.add_argument("--max-accel-bias-error-ug", type=_finite(0, 1e6, "--max-accel-bias-error-ug"), help="[not checked]")
    g.add_argument("--max-accel-scale-factor-error-ppm", type=_finite(0, 1e6, "--max-accel-scale-factor-error-ppm"), help="[not checked]")
    g.add_argument("--max-gyro-bias-error-deg-h", type=_finite(0, 1e6, "--max-gyro-bias-error-deg-h"), help="[not checked]")
    g.add_argument("--max-gyro-scale-factor-error-ppm", type=_finite(0, 1e6, "--max-gyro-scale-factor-error-ppm"), help="[not checked]")

    g = p.add_argument_group("output")
    g.add_argument("--json", help="write the report as JSON to this file")
    g.add_argument("--quiet", action="store_true", help="no table on stdout")
    return p


def forwarded(args, names) -> list[str]:
    out = []
    for n in names:
        v = getattr(args, n)
        if v is not None:
            out += ["--" + n.replace("_", "-"), str(v)]
    return out


# ---------------------------------------------------------------------------------------------
# The core, through its CLI


def fogmwd(args, *cli, ok=(0,)):
    try:
        proc = subprocess.run([args.fogmwd, *map(str, cli)], capture_output=True, text=True)
    except OSError as e:
        raise BenchError(f"--fogmwd {args.fogmwd}: cannot run it ({e}); build it with `cargo build --release`") from None
    if proc.returncode not in ok:
        msg = proc.stderr.strip().replace("fogmwd: error: ", "")
        raise BenchError(f"fogmwd {cli[0]}: {msg}")
    return proc


class Layout:
    """The frame layout, from `fogmwd frames --describe` (src/frame/mod.rs owns it)."""

    def __init__(self, d: dict):
        self.len = d["frame_len"]
        self.fields = {f["name"]: f for f in d["fields"]}
        self.status_bits = d["status_bits"]
        self.crc_offset = d["crc_offset"]
        if (d["crc_poly"], d["crc_init"]) != (0x1021, 0xFFFF):
            raise BenchError(f"the core's CRC is {d['crc']} with poly {d['crc_poly']:#x}, init {d['crc_init']:#x}: "
                             "binascii.crc_hqx computes poly 0x1021 only")
        self.adc_max = d["scales"]["adc_max_word"]
        self.period_us = d["timing"]["nominal_period_us"]
        self.ts_scale = self.fields["timestamp"]["scale"]

    def _off(self, name, k=0):
        f = self.fields[name]
        size = {"u16": 2, "i16": 2, "i32": 4, "u64": 8}[f["type"]]
        return f["offset"] + k * size

    def crc_ok(self, frame: bytes) -> bool:
        stored = struct.unpack_from("<H", frame, self.crc_offset)[0]
        return stored == binascii.crc_hqx(frame[:self.crc_offset], 0xFFFF)

    def reseal(self, frame: bytearray):
        """Recomputes the CRC (CRC-16/CCITT-FALSE = binascii.crc_hqx with initial 0xFFFF)."""
        struct.pack_into("<H", frame, self.crc_offset, binascii.crc_hqx(bytes(frame[:self.crc_offset]), 0xFFFF))

    def timestamp_us(self, frame) -> int:
        return struct.unpack_from("<Q", frame, self._off("timestamp"))[0]

    def set_timestamp_us(self, frame: bytearray, us: int):
        struct.pack_into("<Q", frame, self._off("timestamp"), us)

    def saturate(self, frame: bytearray, axis: int):
        struct.pack_into("<i", frame, self._off("accel", axis), self.adc_max)
        bit = self.status_bits["accel_saturated_" + "xyz"[axis]]
        status = struct.unpack_from("<H", frame, self._off("status"))[0]
        struct.pack_into("<H", frame, self._off("status"), status | bit)

    def corrupt_crc(self, frame: bytearray):
        stored = struct.unpack_from("<H", frame, self.crc_offset)[0]
        struct.pack_into("<H", frame, self.crc_offset, stored ^ 0x5A5A)


# ---------------------------------------------------------------------------------------------
# Fault injection


def plan_faults(args, n: int, times_s: list[float]):
    """Chooses isolated fault frames (seeded): each at least 3 frames from any other, never the
    first frame (it starts the checker) nor the last two (a gap is bridged by the frame after)."""
    import numpy as np

    rng = np.random.default_rng(args.fault_seed)
    drops = int(round(args.drop_fraction * n))
    wanted = {"drop": drops, "duplicate": args.duplicate, "reorder": args.reorder, "crc": args.corrupt_crc}
    total = sum(wanted.values())
    saturated = set()
    for axis, a, b in args.saturate:
        saturated |= {k for k, t in enumerate(times_s) if a <= t <= b}
    candidates = [k for k in range(1, n - 3) if k not in saturated and k - 1 not in saturated and k + 2 not in saturated]
    if total and 4 * total > len(candidates):
        raise BenchError(f"{total} isolated faults asked for {n} frames: accepted at most {len(candidates) // 4} "
                         "(--drop-fraction, --duplicate, --reorder, --corrupt-crc)")
    taken: set[int] = set()
    chosen = {k: [] for k in wanted}
    order = rng.permutation(candidates)
    i = 0
    for kind in ("reorder", "crc", "duplicate", "drop"):
        while len(chosen[kind]) < wanted[kind]:
            if i >= len(order):
                raise BenchError(f"could not place {wanted[kind]} isolated '{kind}' faults in {n} frames")
            k = int(order[i])
            i += 1
            if any(abs(k - t) < 3 for t in range(k - 3, k + 4) if t in taken):
                continue
            chosen[kind].append(k)
            taken.add(k)
            if kind == "reorder":
                taken.add(k + 1)
    return {k: sorted(v) for k, v in chosen.items()}, rng


def inject(args, layout: Layout, frames: list[bytes], times_s: list[float]):
    """Applies the faults; returns the delivered frames with the original index of each, the
    plan, and the counts the timing checker must report for them."""
    plan, rng = plan_faults(args, len(frames), times_s)
    drop, dup, reorder, crc = (set(plan[k]) for k in ("drop", "duplicate", "reorder", "crc"))
    jitter = (rng.integers(-args.jitter_us, args.jitter_us + 1, size=len(frames))
              if args.jitter_us else None)
    saturated_frames = 0

    def prepared(k: int) -> bytes:
        nonlocal saturated_frames
        f = bytearray(frames[k])
        changed = False
        if jitter is not None:
            layout.set_timestamp_us(f, layout.timestamp_us(f) + int(jitter[k]))
            changed = True
        hit = False
        for axis, a, b in args.saturate:
            if a <= times_s[k] <= b:
                layout.saturate(f, axis)
                changed = hit = True
        saturated_frames += hit
        if changed:
            layout.reseal(f)
        if k in crc:
            layout.corrupt_crc(f)
        return bytes(f)

    out: list[tuple[int, bytes]] = []
    k = 0
    while k < len(frames):
        if k in drop:
            k += 1
            continue
        if k in reorder:
            out += [(k + 1, prepared(k + 1)), (k, prepared(k))]
            k += 2
            continue
        f = prepared(k)
        out.append((k, f))
        if k in dup:
            out.append((k, f))
        k += 1
    received = len(out)
    bridged = len(drop) + len(crc) + len(reorder)
    expected = {
        "received": received,
        "rejected": len(crc) + len(dup) + len(reorder),
        "repaired": bridged,
        "missing": bridged,
        "crcFailures": len(crc),
        "duplicates": len(dup),
        "reordered": len(reorder),
        "timestampFaults": 0, "muxSkew": 0, "malformed": 0, "gapsTooLong": 0,
        "saturated": saturated_frames,
    }
    expected["accepted"] = received - expected["rejected"] - expected["repaired"]
    summary = {"drop": sorted(drop), "duplicate": sorted(dup), "reorder": sorted(reorder),
               "crc": sorted(crc), "jitter_us": args.jitter_us,
               "saturate": [{"axis": "xyz"[a], "from_s": x, "to_s": y} for a, x, y in args.saturate],
               "saturated_frames": saturated_frames, "fault_seed": args.fault_seed}
    return out, summary, expected


# ---------------------------------------------------------------------------------------------
# The FMU


COUNTERS = ["received", "accepted", "repaired", "rejected", "missing", "crcFailures", "duplicates",
            "reordered", "timestampFaults", "muxSkew", "malformed", "gapsTooLong"]
BREAKDOWN = ["crcFailures", "duplicates", "reordered", "timestampFaults", "muxSkew", "malformed", "gapsTooLong"]
# The core's TimingCounts names for the FMU's frames.* counters.
CORE_NAMES = {"received": "received", "accepted": "accepted", "repaired": "repaired",
              "rejected": "rejected", "missing": "missing_frames", "crcFailures": "crc_failures",
              "duplicates": "duplicates", "reordered": "reordered", "timestampFaults": "timestamp_faults",
              "muxSkew": "mux_skew", "malformed": "malformed", "gapsTooLong": "gaps_too_long"}


def stream_into_fmu(args, layout: Layout, delivered: list[tuple[int, bytes]], steps: list[str], bus=None):
    """Streams the frames into the FMU (from `delivered`, or from the CAN bus); at the end of each
    program step a station: the FMU's survey, and with a bus its messages sent back."""
    try:
        import fmpy
        from fmpy import read_model_description
        from fmpy.fmi2 import FMU2Slave, fmi2Integer, fmi2ValueReference
    except ImportError as e:
        raise BenchError(f"fmpy is needed ({e}): use the project's .venv (tests/requirements.txt)") from None
    import numpy as np

    if not pathlib.Path(args.fmu).exists():
        raise BenchError(f"--fmu {args.fmu}: no such file (build it with `fogmwd fmu`)")
    md = read_model_description(args.fmu)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    method = _method_code(md, args.method)
    unzip = tempfile.mkdtemp(prefix="fogmwd_bench_fmu_")
    try:
        fmpy.extract(args.fmu, unzip)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setInteger([vrs["source"], vrs["method"]], [2, method])
        fmu.exitInitializationMode()
        nwords = (layout.len + 3) // 4
        pad = b"\0" * (4 * nwords - layout.len)
        word_vr = (fmi2ValueReference * nwords)(*[vrs[f"frame.word[{k}]"] for k in range(1, nwords + 1)])
        word_val = (fmi2Integer * nwords)()
        out_vr = (fmi2ValueReference * 2)(vrs["frames.lastVerdict"], vrs["frames.lastStatus"])
        out_val = (fmi2Integer * 2)()
        sat_mask = sum(layout.status_bits[f"accel_saturated_{a}"] for a in "xyz")
        # All frames as rows of little-endian signed 32-bit words, prepared before the clock
        # starts; each step copies its row into the ctypes array (no Python objects per step).
        words = np.frombuffer(b"".join(f + pad for _, f in delivered), dtype="<i4").reshape(-1, nwords)
        words = np.ascontiguousarray(words, dtype=np.int32)
        if bus is not None:
            words = words.copy()  # writable: each row is filled from the bus as its frame arrives
        base, row_bytes = words.ctypes.data, 4 * nwords
        period_ns = layout.period_us * 1000
        latency_ns = np.zeros(len(words), dtype=np.int64)
        compute_ns = np.zeros(len(words), dtype=np.int64)
        saturated_seen = 0
        verdicts = [0, 0, 0]
        h = layout.period_us * 1e-6
        t = 0.0
        stations, station_status, last_frame = [], 0, None
        out_names = ["inclination", "azimuth", "toolface"] + [f"sigma.attitude[{k}]" for k in (1, 2, 3)]
        fed, match = [], 0

        def station(step):
            survey = fmu.getReal([vrs[n] for n in out_names])
            c = fmu.getInteger([vrs[f"frames.{n}"] for n in ("received", "repaired", "rejected", "missing")])
            (rejected_samples,) = fmu.getInteger([vrs["events.samplesRejected"]])
            temps = [struct.unpack_from("<h", last_frame, layout._off("temperature", k))[0]
                     * layout.fields["temperature"]["scale"] for k in range(6)]
            report = {"station": len(stations), "inclination_deg": survey[0], "azimuth_deg": survey[1],
                      "toolface_deg": survey[2], "misalignment_sigma_deg": survey[3:6], "method": method,
                      "temperatures_c": temps, "frame_status": station_status,
                      "saturated_frames": saturated_seen, "samples_rejected": rejected_samples, "frames": c,
                      "bus": bus.bus_counters() if bus else [0, 0, 0, 0]}
            stations.append({"step": step, **{k: v for k, v in report.items() if k != "bus"}})
            if bus is not None:
                bus.send_survey(report)

        steps_done = 0
        if bus is not None:
            bus.start(period_ns * 1e-9 if args.realtime else None)
        policy = set_priority(args.rt_priority)
        # No collector pauses inside the loop (it allocates little; collected after).
        gc.disable()
        try:
            start = time.monotonic_ns() + 20_000_000  # 20 ms to settle before the first release
            for k in range(len(words)):
                if bus is None:
                    idx = delivered[k][0]
                else:
                    frame = bus.next_frame()
                    if frame is None:
                        break
                    # The frame's place in the program (its commanded angles): the frames received
                    # are the delivered ones less those the bus lost, in order but for a frame
                    # overtaken on the bus (CAN FD), which is found just behind.
                    j = next((q for q in range(match, len(delivered)) if delivered[q][1] == frame), None)
                    if j is None:
                        j = next((q for q in range(max(0, match - 4), match) if delivered[q][1] == frame), None)
                        if j is None:
                            raise BenchError("can: a frame reassembled from the bus is none of the frames sent")
                    else:
                        match = j + 1
                    idx = delivered[j][0]
                    fed.append((idx, frame))
                    words[k] = np.frombuffer(frame + pad, dtype="<i4")
                if k and steps[idx] != steps[last_idx]:
                    station(steps[last_idx])
                    station_status = 0
                last_idx = idx
                last_frame = delivered[k][1] if bus is None else frame
                release = start + k * period_ns
                if args.realtime:
                    now = time.monotonic_ns()
                    if now < release:
                        time.sleep((release - now) * 1e-9)
                begin = time.monotonic_ns()
                if not args.realtime:
                    release = begin
                ctypes.memmove(word_val, base + k * row_bytes, row_bytes)
                fmu.fmi2SetInteger(fmu.component, word_vr, nwords, word_val)
                fmu.fmi2DoStep(fmu.component, t, h, 1)
                fmu.fmi2GetInteger(fmu.component, out_vr, 2, out_val)
                end = time.monotonic_ns()
                latency_ns[k] = end - release
                compute_ns[k] = end - begin
                t += h
                v = out_val[0]
                verdicts[v] += 1
                if v != 2 and out_val[1] & sat_mask:
                    saturated_seen += 1
                if v != 2:
                    station_status |= out_val[1]
                steps_done = k + 1
            if steps_done:
                station(steps[last_idx])
        finally:
            gc.enable()
            restore_priority(policy)
        names = [f"frames.{c}" for c in COUNTERS]
        counts = dict(zip(COUNTERS, fmu.getInteger([vrs[n] for n in names])))
        jitter_max_s, jitter_std_s = fmu.getReal([vrs["frames.jitterMax"], vrs["frames.jitterStd"]])
        samples, samples_rejected = fmu.getInteger([vrs["samples"], vrs["events.samplesRejected"]])
        # Frames whose accelerometer reading the FMU replaced by the last good one.
        (flagged,) = fmu.getInteger([vrs["frames.flagged"]])
        fmu.terminate()
        fmu.freeInstance()
        latency_ns, compute_ns = latency_ns[:steps_done], compute_ns[:steps_done]
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    lat_ms, cmp_ms = latency_ns / 1e6, compute_ns / 1e6
    budget_ms = layout.period_us / 1000
    pct = lambda x: float(np.percentile(x, 99.9)) if len(x) else 0.0  # noqa: E731
    latency = {
        "mode": "realtime" if args.realtime else "as fast as possible",
        "rt_priority": args.rt_priority,
        "steps": int(steps_done),
        "budget_ms": budget_ms,
        # From the step's release on the absolute schedule to the end of its doStep and read-back.
        "max_ms": float(lat_ms.max()) if len(lat_ms) else 0.0,
        "p99_9_ms": pct(lat_ms),
        "mean_ms": float(lat_ms.mean()) if len(lat_ms) else 0.0,
        "deadline_misses": int((lat_ms > budget_ms).sum()),
        # The FMU's share: from the start of the step's calls to their end.
        "compute_max_ms": float(cmp_ms.max()) if len(cmp_ms) else 0.0,
        "compute_p99_9_ms": pct(cmp_ms),
        "compute_mean_ms": float(cmp_ms.mean()) if len(cmp_ms) else 0.0,
    }
    fmu_report = {"counts": counts, "jitter_max_us": jitter_max_s * 1e6, "jitter_std_us": jitter_std_s * 1e6,
                  "saturated_frames_seen": saturated_seen,
                  "flagged_frames_held": flagged,
                  "verdicts": {"accepted": verdicts[0], "repaired": verdicts[1], "rejected": verdicts[2]},
                  "samples": samples, "samples_rejected_by_engine": samples_rejected}
    return fmu_report, latency, stations, (fed if bus is not None else delivered)


def open_bus(args, work, delivered, faults, times, expected):
    """The CAN side of a run: the bus faults planned, the bus opened, the survey encoder started."""
    import numpy as np

    describe = canbus.Describe(json.loads(fogmwd(args, "can", "--describe").stdout))
    fogmwd(args, "can", "--dbc", work / "fogmwd.dbc")
    try:
        bus_plan = canbus.plan_bus_faults(args, delivered, faults, times, np.random.default_rng([args.fault_seed, 22]))
        expected, bus_expected = canbus.bus_expectation(args, bus_plan, expected)
        bus = canbus.Bus(args, describe, delivered, bus_plan)
        bus.survey_encoder = canbus.SurveyEncoder(args.fogmwd)
        return bus, expected, bus_expected
    except canbus.BusError as e:
        raise BenchError(str(e)) from None


def set_priority(priority):
    """SCHED_FIFO for the streaming loop; returns what to restore."""
    if priority is None:
        return None
    if not hasattr(os, "sched_setscheduler"):
        raise BenchError("--rt-priority: this platform has no sched_setscheduler")
    old = (os.sched_getscheduler(0), os.sched_getparam(0))
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError) as e:
        raise BenchError(f"--rt-priority {priority}: SCHED_FIFO refused ({e}); run without it or with the privilege "
                         "(CAP_SYS_NICE)") from None
    return old


def restore_priority(old):
    if old is not None:
        os.sched_setscheduler(0, old[0], old[1])


# ---------------------------------------------------------------------------------------------
# The run


def read_log(layout: Layout, log: pathlib.Path, csv: pathlib.Path):
    if not log.is_file():
        raise BenchError(f"--log {log}: no such file")
    if not csv.is_file():
        raise BenchError(f"--inputs {csv}: no such file (the CSV of commanded angles per frame)")
    raw = log.read_bytes()
    lines = csv.read_text().splitlines()
    header, rows = lines[0], [l for l in lines[1:] if l.strip()]
    if len(raw) % layout.len:
        raise BenchError(f"--log {log}: {len(raw)} bytes is not a whole number of {layout.len}-byte frames (truncated?)")
    frames = [raw[i:i + layout.len] for i in range(0, len(raw), layout.len)]
    if len(frames) != len(rows):
        raise BenchError(f"--log {log} holds {len(frames)} frames but --inputs {csv} {len(rows)} rows: accepted: one row per frame")
    times = []
    for n, r in enumerate(rows):
        try:
            t = float(r.split(",")[0])
        except ValueError:
            raise BenchError(f"--inputs {csv} line {n + 2}: time_s `{r.split(',')[0]}` is not a number") from None
        if not math.isfinite(t):
            raise BenchError(f"--inputs {csv} line {n + 2}: time_s {t}: accepted: finite")
        times.append(t)
    return frames, header, rows, times


def run(args) -> dict:
    if args.record_from_s is not None and args.record_to_s is not None and args.record_to_s <= args.record_from_s:
        raise BenchError(f"--record-to-s {args.record_to_s}: accepted: greater than --record-from-s {args.record_from_s}")
    try:
        canbus.check_flags(args)
    except canbus.BusError as e:
        raise BenchError(str(e)) from None
    layout = Layout(json.loads(fogmwd(args, "frames", "--describe").stdout))
    work = pathlib.Path(args.workdir) if args.workdir else pathlib.Path(tempfile.mkdtemp(prefix="fogmwd_bench_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        if args.log:
            given = [n for n in PROGRAM_FLAGS if getattr(args, n) is not None]
            if given:
                raise BenchError("--log streams a recorded log: drop the program flags "
                                 + ", ".join("--" + n.replace("_", "-") for n in given))
            log = pathlib.Path(args.log)
            csv = pathlib.Path(args.inputs) if args.inputs else pathlib.Path(f"{log}.csv")
            desc = pathlib.Path(args.description) if args.description else pathlib.Path(f"{log}.json")
            if args.description and not desc.is_file():
                raise BenchError(f"--description {desc}: no such file")
            desc = desc if desc.is_file() else None
        else:
            if args.inputs or args.description:
                raise BenchError("--inputs/--description go with --log")
            log = work / "program.bin"
            fogmwd(args, "turntable", "--out", log, *forwarded(args, PROGRAM_FLAGS), *forwarded(args, LAB_FLAGS))
            csv, desc = pathlib.Path(f"{log}.csv"), pathlib.Path(f"{log}.json")
        frames, header, rows, times = read_log(layout, log, csv)
        bad = sum(not layout.crc_ok(f) for f in frames)
        if args.max_frames is not None:
            frames, rows, times = frames[:args.max_frames], rows[:args.max_frames], times[:args.max_frames]
        if len(frames) < 2:
            raise BenchError(f"{len(frames)} frames to stream: accepted: at least 2")
        delivered, faults, expected = inject(args, layout, frames, times)
        faults["crc_bad_in_log"] = bad
        steps = [r.split(",")[1] if "," in r else "" for r in rows]
        bus = None
        if args.can:
            bus, expected, bus_expected = open_bus(args, work, delivered, faults, times, expected)
        try:
            fmu_report, latency, stations, delivered = stream_into_fmu(args, layout, delivered, steps, bus)
        finally:
            can_report = bus.close(work / "fogmwd.dbc") if bus is not None else None
            if bus is not None:
                bus.survey_encoder.close()

        # The core's analysis of the stream exactly as delivered (frames and their CSV rows).
        out_bin, out_csv = work / "delivered.bin", work / "delivered.bin.csv"
        out_bin.write_bytes(b"".join(f for _, f in delivered))
        out_csv.write_text("\n".join([header] + [rows[k] for k, _ in delivered]) + "\n")
        cli = ["turntable", "--analyse", out_bin, "--inputs", out_csv, "--json",
               *forwarded(args, LAB_FLAGS), *forwarded(args, LIMIT_FLAGS)]
        if desc is not None:
            cli += ["--description", desc]
        analysis = json.loads(fogmwd(args, *cli, ok=(0, 1)).stdout)
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)

    violations = list(analysis["violations"])
    c = fmu_report["counts"]
    if c["received"] != len(delivered):
        violations.append(f"fmu: frames.received {c['received']} != {len(delivered)} frames streamed")
    if c["received"] != c["accepted"] + c["repaired"] + c["rejected"]:
        violations.append(f"fmu: counters do not add up: received {c['received']} != accepted {c['accepted']} "
                          f"+ repaired {c['repaired']} + rejected {c['rejected']}")
    if c["rejected"] != sum(c[k] for k in BREAKDOWN):
        violations.append(f"fmu: frames.rejected {c['rejected']} != the sum of its breakdown")
    core = analysis["timing"]
    differ = [k for k in COUNTERS if c[k] != core[CORE_NAMES[k]]]
    if differ:
        violations.append("fmu: counters differ from the core's check of the delivered stream: "
                          + ", ".join(f"{k} {c[k]} != {core[CORE_NAMES[k]]}" for k in differ))
    if can_report is not None:
        can_report["expected_counts"] = bus_expected
        can_report["faults"] = bus.bus_plan
        differ = [k for k in bus_expected if can_report["counts"][k] != bus_expected[k]]
        if differ:
            violations.append("can: bus counters differ from the injected bus faults: "
                              + ", ".join(f"{k} {can_report['counts'][k]} != {bus_expected[k]} expected" for k in differ))
        if can_report["counts"]["malformed"]:
            violations.append(f"can: {can_report['counts']['malformed']} malformed CAN frames")
    if not args.log:
        # What was injected must be what the FMU counted (the faults are isolated by design, and
        # a generated program is clean). A recorded log may hold faults of its own: there only
        # the comparison with the core's check above applies.
        differ = [k for k in COUNTERS if c[k] != expected[k]]
        if differ:
            violations.append("fmu: counters differ from the injected faults: "
                              + ", ".join(f"{k} {c[k]} != {expected[k]} expected" for k in differ))
        if fmu_report["saturated_frames_seen"] != expected["saturated"]:
            violations.append(f"fmu: {fmu_report['saturated_frames_seen']} saturated frames seen, "
                              f"{expected['saturated']} injected")
    if fmu_report["saturated_frames_seen"] != analysis["saturated_frames"]["excluded"]:
        violations.append(f"fmu: {fmu_report['saturated_frames_seen']} saturated frames seen by the FMU, "
                          f"{analysis['saturated_frames']['excluded']} by the core")
    if args.realtime and latency["deadline_misses"] > args.max_deadline_misses:
        violations.append(f"realtime: {latency['deadline_misses']} steps missed the {latency['budget_ms']} ms deadline "
                          f"(max latency {latency['max_ms']:.3f} ms) beyond --max-deadline-misses {args.max_deadline_misses}")
    return {
        "source": str(args.log) if args.log else "fogmwd turntable --out",
        "frames_in_log": len(frames),
        "frames_streamed": len(delivered),
        "faults": faults,
        "expected_counts": expected,
        "fmu": fmu_report,
        "latency": latency,
        "analysis": analysis,
        "stations": stations,
        **({"can": can_report} if can_report is not None else {}),
        "violations": violations,
        "pass": not violations,
    }


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def print_report(r: dict):
    a = r["analysis"]
    print("step   I cmd   A cmd   T cmd |   I est   T est   A est |  dI deg  dT deg  dA deg | "
          "A limit  A noise | pass")
    for p in a["positions"]:
        c, e = p["commanded_deg"], p["estimated_deg"]
        print(f"{p['step']:>4} {c[0]:7.2f} {c[1]:7.2f} {c[2]:7.2f} | {e[0]:7.3f} {e[2]:7.3f} {e[1]:7.2f} | "
              f"{p['inclination_error_deg']:7.4f} {p['toolface_error_deg']:7.4f} {p['azimuth_error_deg']:7.3f} | "
              f"{fmt(p['azimuth_limit_deg'], '7.3f')} {fmt(p['azimuth_noise_deg'], '8.3f')} | "
              f"{p['pass'] if p['checked'] else '-'}")
    for q in a["rates"]:
        print(f"rate step {q['step']} about {q['axis']}: commanded {q['commanded_axis_rate_deg_s']:.6f} deg/s, "
              f"measured {q['measured_axis_rate_deg_s']:.6f} deg/s, scale factor {q['scale_factor_ppm']:.1f} ppm"
              + (f" (injected {q['injected_scale_factor_ppm']}, error {q['scale_factor_error_ppm']:.1f} ppm)"
                 if q["injected_scale_factor_ppm"] is not None else ""))
    cal = a["calibration"]
    if cal:
        print("calibration  " + "  ".join(
            f"{ax}: ba {cal['accel_bias_ug'][k]:8.2f} ug  sf {cal['accel_scale_factor_ppm'][k]:8.2f} ppm  "
            f"bg {cal['gyro_bias_deg_h'][k]:7.4f} deg/h" for k, ax in enumerate("xyz")))
        if "errors" in cal:
            e = cal["errors"]
            print("  vs injected " + "  ".join(
                f"{ax}: {e['accel_bias_ug'][k]:+.2f} ug  {e['accel_scale_factor_ppm'][k]:+.2f} ppm  "
                f"{e['gyro_bias_deg_h'][k]:+.4f} deg/h" for k, ax in enumerate("xyz")))
    c, x = r["fmu"]["counts"], r["expected_counts"]
    print(f"frames: {r['frames_in_log']} in the log, {r['frames_streamed']} streamed; FMU " +
          ", ".join(f"{k} {c[k]}" for k in COUNTERS if c[k] or k in ("received", "accepted")) +
          f"; jitter max {r['fmu']['jitter_max_us']:.0f} us; saturated frames seen {r['fmu']['saturated_frames_seen']}")
    f = r["faults"]
    print(f"faults injected: drop {len(f['drop'])}, duplicate {len(f['duplicate'])}, reorder {len(f['reorder'])}, "
          f"crc {len(f['crc'])}, jitter ±{f['jitter_us']} us, saturated {f['saturated_frames']} frames")
    lat = r["latency"]
    if lat["mode"] == "realtime":
        print(f"latency (realtime{', SCHED_FIFO ' + str(lat['rt_priority']) if lat['rt_priority'] else ''}, "
              f"{lat['steps']} steps, budget {lat['budget_ms']} ms): max {lat['max_ms']:.3f} ms, "
              f"p99.9 {lat['p99_9_ms']:.3f} ms, mean {lat['mean_ms']:.3f} ms, deadline misses {lat['deadline_misses']}; "
              f"FMU step max {lat['compute_max_ms']:.3f} ms, p99.9 {lat['compute_p99_9_ms']:.3f} ms, "
              f"mean {lat['compute_mean_ms']:.3f} ms")
    else:
        print(f"FMU step time (not paced, {lat['steps']} steps): max {lat['compute_max_ms']:.3f} ms, "
              f"p99.9 {lat['compute_p99_9_ms']:.3f} ms, mean {lat['compute_mean_ms']:.3f} ms")
    print("PASS" if r["pass"] else "FAIL")


def main(argv=None) -> int:
    # A closed pipe (`bench.py | head`) ends the output quietly.
    if hasattr(signal, "SIGPIPE"):
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    args = parser().parse_args(argv)
    try:
        report = run(args)
    except BenchError as e:
        print(f"bench: error: {e}", file=sys.stderr)
        return 2
    if args.json:
        try:
            pathlib.Path(args.json).write_text(json.dumps(report, indent=1))
        except OSError as e:
            print(f"bench: error: --json {args.json}: {e}", file=sys.stderr)
            return 2
    if not args.quiet:
        print_report(report)
    for v in report["violations"]:
        print(f"bench: limit exceeded: {v}", file=sys.stderr)
    return 0 if report["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
