"""The tool's CAN interface (src/can, `fogmwd can`, hil/bench.py --can): the checked-in DBC is the
generated one; cantools and the core read and write the same bits both ways; the bench over
python-can's virtual bus gives the direct path's counters and report; every bus fault counted."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO

cantools = pytest.importorskip("cantools")
pytest.importorskip("can")
sys.path.insert(0, str(REPO / "hil"))
import canbus  # noqa: E402

DBC = REPO / "hil" / "fogmwd.dbc"
BENCH = REPO / "hil" / "bench.py"
FMU = REPO / "target" / "fmu" / "FogMwd.fmu"
# Two static positions, 10 s each (2000 frames): every fault kind fits, a run takes seconds.
SHORT = ["--positions", "30,0,0;60,90,45", "--dwell-s", "10", "--seed", "3"]


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC))


@pytest.fixture(scope="module")
def describe(run_fogmwd):
    return json.loads(run_fogmwd("can", "--describe").stdout)


def lines_of(frames):
    return "".join(f"{cid:03X}{'##0' if len(d) > 8 else '#'}{d.hex().upper()}\n" for cid, d in frames)


def parse(text):
    out = []
    for line in text.split():
        cid, data = line.split("#", 1)
        out.append((int(cid, 16), bytes.fromhex(data[2:] if data.startswith("#") else data)))
    return out


def core_decode(run_fogmwd, tmp_path, frames):
    f = tmp_path / "frames.txt"
    f.write_text(lines_of(frames))
    return json.loads(run_fogmwd("can", "--decode", f).stdout)


def test_the_checked_in_dbc_is_the_generated_one(run_fogmwd):
    assert run_fogmwd("can", "--dbc", "-").stdout == DBC.read_text(), \
        "hil/fogmwd.dbc is stale: regenerate it with `fogmwd can --dbc hil/fogmwd.dbc`"


def test_cantools_reads_every_message_and_signal_as_the_core_defines_it(db, describe):
    assert len(db.messages) == len(describe["messages"]) == 9
    for m in describe["messages"]:
        c = db.get_message_by_frame_id(m["id"])
        assert (c.name, c.length, c.is_fd, c.senders, c.cycle_time) == (
            m["name"], m["length"], m["fd"], [m["sender"]], m["cycle_ms"] or None)
        assert [s.name for s in c.signals] == [s["name"] for s in m["signals"]]
        for s in m["signals"]:
            cs = c.get_signal_by_name(s["name"])
            assert (cs.start, cs.length, cs.is_signed, cs.byte_order) == (
                s["start_bit"], s["length"], s["signed"], "little_endian"), s["name"]
            # The scale survives the text exactly (shortest round-trip decimals); the range too,
            # but for the counters' maxima, written as exact integers beyond an f64's 53 bits.
            assert (cs.scale, cs.offset, cs.unit or "") == (s["scale"], s["offset"], s["unit"]), s["name"]
            assert cs.minimum == s["minimum"] and cs.maximum == pytest.approx(s["maximum"], rel=1e-15), s["name"]


def test_our_raw_frames_decode_with_cantools_field_for_field(db, run_fogmwd, tmp_path):
    log = tmp_path / "tt.bin"
    run_fogmwd("turntable", "--out", log, "--positions", "30,0,0", "--dwell-s", "0.2", "--seed", "4")
    raw = log.read_bytes()
    frames = [raw[i:i + 58] for i in range(0, len(raw), 58)]
    fd_msg, seg_msg = db.get_message_by_name("RAW_FD"), db.get_message_by_name("RAW_SEGMENT")
    for fd in (False, True):
        out = tmp_path / f"can{fd}.txt"
        run_fogmwd("can", "--encode-frames", log, "--out", out, *(["--fd"] if fd else []))
        can_frames = parse(out.read_text())
        assert len(can_frames) == len(frames) * (1 if fd else 9)
        if fd:
            for k, (cid, data) in enumerate(can_frames):
                assert cid == fd_msg.frame_id and len(data) == 64
                v = fd_msg.decode(data, scaling=False)
                f = frames[k]
                fog = np.frombuffer(f[12:24], "<i4")
                acc = np.frombuffer(f[24:36], "<i4")
                temps = np.frombuffer(f[42:54], "<i2")
                assert v["Sync"] == 0xA55A and v["Counter"] == int.from_bytes(f[2:4], "little")
                assert v["Timestamp"] == int.from_bytes(f[4:12], "little")
                assert [v[n] for n in ("FogX", "FogY", "FogZ")] == fog.tolist()
                assert [v[n] for n in ("AccelX", "AccelY", "AccelZ")] == acc.tolist()
                assert [v[f"Temperature{j}"] for j in range(1, 7)] == temps.tolist()
                assert v["Crc"] == int.from_bytes(f[56:58], "little") and v["FrameSequence"] == k % 256
                # Re-encoded by cantools: the same 64 bytes.
                assert fd_msg.encode(v, scaling=False) == data
        else:
            rebuilt = bytearray()
            for j, (cid, data) in enumerate(can_frames):
                v = seg_msg.decode(data, scaling=False)
                assert (v["SegmentIndex"], v["FrameSequence"]) == (j % 9, (j // 9) % 16)
                rebuilt += v["Payload"].to_bytes(7, "little")
                assert seg_msg.encode(v, scaling=False) == data
            assert b"".join(bytes(rebuilt[i * 63:i * 63 + 58]) for i in range(len(frames))) == raw


STATION = {"station": 261, "inclination_deg": 47.1234, "azimuth_deg": 359.99999, "toolface_deg": -12.3456,
           "misalignment_sigma_deg": [0.004, 0.005, 0.3], "method": 3,
           "temperatures_c": [25.0, 25.25, 26.5, -40.0, 175.0, 80.6], "frame_status": 10,
           "saturated_frames": 101, "samples_rejected": 0, "frames": [4000, 20, 6, 20], "bus": [3, 1, 2, 4]}


def test_the_station_messages_decode_with_cantools_to_the_values_sent(db, fogmwd_bin, run_fogmwd, tmp_path):
    proc = subprocess.run([fogmwd_bin, "can", "--encode-surveys"], input=json.dumps(STATION) + "\n",
                          capture_output=True, text=True, check=True)
    frames = parse(proc.stdout)
    assert [db.get_message_by_frame_id(c).name for c, _ in frames] == [
        "SURVEY", "SURVEY_SIGMA", "TEMPERATURES", "STATUS", "COUNTERS", "BUS_STATUS", "UPHOLE_SURVEY"]
    v = {db.get_message_by_frame_id(c).name: db.decode_message(c, d) for c, d in frames}
    s = v["SURVEY"]
    assert s["Inclination"] == pytest.approx(47.123, abs=1e-9) and s["Station"] == 261 % 256
    assert s["Azimuth"] == pytest.approx(0.0, abs=1e-9)  # 359.99999 rounds to 360.000: north
    assert s["Toolface"] == pytest.approx(-12.346, abs=1e-9)
    sig = v["SURVEY_SIGMA"]
    # The inclination's 1σ lies between the two horizontal misalignments; the azimuth's carries
    # the up one (0.3°) and the tilt over sin I.
    assert 0.004 <= sig["InclinationSigma"] <= 0.005 + 1e-4
    assert 0.3 <= sig["AzimuthSigma"] < 0.32
    assert [v["TEMPERATURES"][f"Temperature{k}"] for k in range(1, 7)] == [25.0, 25.25, 26.5, -40.0, 175.0, 80.5]
    assert (v["COUNTERS"]["Received"], v["COUNTERS"]["Missing"], v["BUS_STATUS"]["BusOffEvents"]) == (4000, 20, 1)
    up = v["UPHOLE_SURVEY"]
    lsb = [m.scale for m in db.get_message_by_name("UPHOLE_SURVEY").signals[:3]]
    assert abs(up["Inclination"] - 47.1234) <= lsb[0] / 2
    assert min(abs(up["Azimuth"] - 359.99999), abs(up["Azimuth"] + 0.00001)) <= lsb[1] / 2
    assert abs(up["Toolface"] + 12.3456) <= lsb[2] / 2
    # The core's own decoder reads the same raw values as cantools.
    core = core_decode(run_fogmwd, tmp_path, frames)["messages"]
    for (c, d), m in zip(frames, core):
        assert m["raw"] == db.get_message_by_frame_id(c).decode(d, scaling=False)


def test_cantools_encodings_decode_with_ours_bit_for_bit(db, run_fogmwd, tmp_path):
    rng = np.random.default_rng(22)
    frames, expected = [], []
    for m in db.messages:
        for _ in range(20):
            raw = {}
            for s in m.signals:
                # Any raw value the signal's bits hold within its physical range.
                lo, hi = (-(1 << (s.length - 1)), (1 << (s.length - 1)) - 1) if s.is_signed else (0, (1 << s.length) - 1)
                lo = max(lo, math.ceil((s.minimum - s.offset) / s.scale - 1e-6))
                hi = min(hi, math.floor((s.maximum - s.offset) / s.scale + 1e-6))
                raw[s.name] = int(rng.integers(lo, hi, endpoint=True, dtype=np.int64 if lo < 0 else np.uint64))
            frames.append((m.frame_id, m.encode(raw, scaling=False, strict=False)))
            expected.append(raw)
    core = core_decode(run_fogmwd, tmp_path, frames)
    assert len(core["messages"]) == len(frames)
    for m, raw in zip(core["messages"], expected):
        assert m["raw"] == raw, m["name"]
    # Physical values through cantools' scaling: ours give the same physical values.
    for m, (cid, data) in zip(core["messages"], frames):
        phys = db.decode_message(cid, data, decode_choices=False)
        for k, v in phys.items():
            assert m["physical"][k] == pytest.approx(v, rel=1e-12, abs=1e-12), (m["name"], k)


def test_a_malformed_can_frame_is_refused_by_name(fogmwd_bin, run_fogmwd, tmp_path):
    for line, named in [("7FF#0011223344556677", "0x7ff is not in the message set"),
                        ("300#00112233", "SURVEY: data length 4 bytes (accepted: exactly 8)"),
                        ("110#0C11223344556677", "RAW_SEGMENT.SegmentIndex 12 (accepted: 0 to 8)"),
                        ("300#00112Z", "not whole hex bytes"),
                        ("800#00", "beyond 11 bits")]:
        f = tmp_path / "bad.txt"
        f.write_text(line + "\n")
        proc = run_fogmwd("can", "--decode", f, check=False)
        assert proc.returncode == 2 and named in proc.stderr and "line 1" in proc.stderr, (line, proc.stderr)
    bad = dict(STATION, inclination_deg=181.0)
    proc = subprocess.run([fogmwd_bin, "can", "--encode-surveys"], input=json.dumps(bad) + "\n",
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "SURVEY.Inclination: value 181 (accepted: finite, 0 to 180)" in proc.stderr
    proc = run_fogmwd("can", "--budget", "8", check=False)
    assert proc.returncode == 2 and "--budget `8`: accepted: whole numbers of bits, 12 to 72" in proc.stderr


def test_the_bench_reassembler_follows_the_core_rule_for_rule(describe, run_fogmwd, tmp_path):
    d = canbus.Describe(describe)
    rng = np.random.default_rng(5)
    stream = []
    for k in range(40):
        stream += d.can_frames(bytes(rng.integers(0, 256, 58, dtype=np.uint8)), k, fd=False)
    for j in sorted(rng.choice(len(stream) - 1, 12, replace=False))[::-1]:
        stream[j], stream[j + 1] = stream[j + 1], stream[j]
    for j in sorted(rng.choice(len(stream), 6, replace=False))[::-1]:
        del stream[j]
    stream.insert(100, stream[99])  # a segment received twice
    r = canbus.Reassembler(d)
    ours = [f for cid, data in stream if (f := r.push(cid, data)) is not None]
    counts = r.finish()
    core = core_decode(run_fogmwd, tmp_path, stream)
    assert [bytes.fromhex(h) for h in core["frames"]] == ours
    assert core["reassembly"] == counts
    assert counts["out_of_order"] > 0 and counts["incomplete"] > 0 and counts["duplicate_segments"] == 1


# ---------------------------------------------------------------------------------------------
# The bench over the virtual bus


def same_report(a, b):
    """Everything but the latency and the bus's own section."""
    strip = lambda r: {k: v for k, v in r.items() if k not in ("latency", "can")}  # noqa: E731
    assert strip(a) == strip(b)


FRAME_FAULTS = ["--drop-fraction", "0.003", "--duplicate", 2, "--reorder", 2, "--corrupt-crc", 2]


@pytest.mark.parametrize("flags", [[], ["--can-fd"], FRAME_FAULTS], ids=["clean", "fd", "frame-faults"])
def test_the_bench_over_the_virtual_bus_gives_the_direct_paths_counters_and_report(bench, flags):
    frame_flags = [f for f in flags if f != "--can-fd"]
    direct_proc, direct = bench(*SHORT, *frame_flags)
    bus_proc, over_bus = bench(*SHORT, *flags, "--can", "virtual")
    assert direct_proc.returncode == bus_proc.returncode == (1 if frame_flags else 0), bus_proc.stderr
    same_report(direct, over_bus)
    assert over_bus["fmu"]["counts"] == direct["fmu"]["counts"]
    assert len(over_bus["stations"]) == 2
    c = over_bus["can"]["counts"]
    assert c["frames"] == direct["frames_streamed"] and c["can_frames"] == c["frames"] * (1 if flags[:1] == ["--can-fd"] else 9)
    assert c["incomplete"] == c["out_of_order"] == c["error_frames"] == c["malformed"] == 0
    # The table printed is the same too, but for the latency line.
    strip = lambda t: [l for l in t.splitlines() if "step time" not in l and "latency" not in l]  # noqa: E731
    assert strip(direct_proc.stdout) == strip(bus_proc.stdout)


BUS_FAULTS = [
    # flags, the bus counters that must show them, the FMU counters, words named (exit code 1) or None
    (["--can-lose", 3], {"incomplete": 3}, {"repaired": 3, "missing": 3}, "repaired 3 frames"),
    (["--can-reorder", 4], {"out_of_order": 4}, {"repaired": 0}, None),
    (["--can-error-frames", 5], {"error_frames": 5}, {"repaired": 0}, None),
    (["--can-bus-off", 2, "--can-bus-off-frames", 7], {"bus_off": 2, "restarted": 2, "error_frames": 4},
     {"repaired": 2, "missing": 14}, "repaired 2 frames (gaps: 14 frames missing)"),
    (["--can-fd", "--can-reorder", 2], {"out_of_order": 0}, {"reordered": 2, "repaired": 2}, "reordered 2"),
]


@pytest.mark.parametrize("flags,bus_counts,fmu_counts,named", BUS_FAULTS,
                         ids=["lose", "reorder", "error-frames", "bus-off", "fd-reorder"])
def test_each_bus_fault_is_counted_and_what_reaches_the_fmu_is_checked(bench, flags, bus_counts, fmu_counts, named):
    proc, r = bench(*SHORT, "--can", "virtual", *flags, expect=1 if named else 0)
    c = r["can"]["counts"]
    for k, v in bus_counts.items():
        assert c[k] == v, (k, c)
    assert all(c[k] == r["can"]["expected_counts"][k] for k in r["can"]["expected_counts"])
    f = r["fmu"]["counts"]
    for k, v in fmu_counts.items():
        assert f[k] == v, (k, f)
    assert all(f[k] == r["expected_counts"][k] for k in f), (f, r["expected_counts"])
    if named:
        assert named in proc.stderr, proc.stderr
    assert not [v for v in r["violations"] if v.startswith(("can:", "fmu:"))], r["violations"]


def test_the_surveys_come_back_over_the_bus_as_sent_and_the_log_decodes_with_the_dbc(bench, db, tmp_path):
    log = tmp_path / "bus.log"
    _, r = bench(*SHORT, "--can", "virtual", "--can-error-frames", 1, "--can-log", log, expect=0)
    surveys = [m for m in r["can"]["surveys_received"] if m["name"] == "SURVEY"]
    uphole = [m for m in r["can"]["surveys_received"] if m["name"] == "UPHOLE_SURVEY"]
    sigmas = [m for m in r["can"]["surveys_received"] if m["name"] == "SURVEY_SIGMA"]
    assert len(surveys) == len(uphole) == len(r["stations"]) == 2
    lsb = [s.scale for s in db.get_message_by_name("UPHOLE_SURVEY").signals[:3]]
    for st, sv, up, sg in zip(r["stations"], surveys, uphole, sigmas):
        assert sv["Station"] == st["station"]
        assert abs(sv["Inclination"] - st["inclination_deg"]) <= 0.0005 + 1e-9
        assert abs(sv["Toolface"] - st["toolface_deg"]) <= 0.0005 + 1e-9
        assert abs(up["Inclination"] - st["inclination_deg"]) <= lsb[0] / 2 + 1e-9
        assert min(abs(up["Azimuth"] - st["azimuth_deg"]) % 360, 360 - abs(up["Azimuth"] - st["azimuth_deg"]) % 360) \
            <= lsb[1] / 2 + 1e-9
        assert 0 < sg["InclinationSigma"] < 1 and sg["Method"] == 3
    # The bus log: every CAN frame, decodable with the DBC (error frames flagged with bit 29).
    lines = log.read_text().split()
    errors = [l for l in lines if len(l.split("#")[0]) == 8]
    assert len(errors) == 1
    names = [db.get_message_by_frame_id(int(l.split("#")[0], 16)).name for l in lines if l not in errors]
    assert names.count("RAW_SEGMENT") == 9 * 2000 and names.count("UPHOLE_SURVEY") == 2


def test_bad_can_flags_are_refused_by_name_with_exit_code_2(bench):
    for flags, named in [(["--can", "serial"], "--can `serial`: accepted: virtual or socketcan:IFACE"),
                         (["--can", "virtual", "--can-bus-off-frames", "60"], "--can-bus-off-frames 60: accepted: 1 to 50"),
                         (["--can", "socketcan:nonexistent0"], "cannot open the bus"),
                         (["--can", "socketcan:nonexistent0", "--can-bus-off", "1"], "need --can virtual"),
                         (["--can", "virtual", "--can-lose", "3000"], "could not place"),
                         (["--can-lose", "2"], "--can-lose: accepted with --can virtual|socketcan:IFACE only")]:
        proc, _ = bench(*SHORT, *flags, expect=2)
        assert named in proc.stderr, (flags, proc.stderr)


def test_the_budget_table_in_docs_is_the_commands_output_and_the_dbc_budget_is_its_48_bit_row(run_fogmwd, tmp_path,
                                                                                            describe):
    out = tmp_path / "budget.json"
    table = run_fogmwd("can", "--budget", "--json", out).stdout.strip()
    doc = (REPO / "docs" / "can.md").read_text()
    start, end = "<!-- fogmwd can --budget -->\n", "<!-- end -->"
    assert doc[doc.index(start) + len(start):doc.index(end)].strip() == table, \
        "docs/can.md: paste the output of `fogmwd can --budget` between its markers"
    rows = json.loads(out.read_text())["budgets"]
    bits48 = [r["row"]["bits"] for r in rows if r["angle_bits"] == 48]
    b = describe["uphole_budget"]
    assert bits48 == [b["inclination_bits"], b["azimuth_bits"], b["toolface_bits"]]
    for r in rows:
        assert r["row"]["max_error_deg"] <= r["row"]["lsb_deg"] / 2 + 1e-12
    assert max(r["row"]["ratio"] for r in rows if r["angle_bits"] == 48) < 0.2
