"""The FMU's frames mode: FPGA frames from `fogmwd frames` streamed one per step, with faults
injected; every frame is accounted for and the solution follows the truth."""

import numpy as np
import pytest

from test_fmu import initialize, model, slave  # noqa: F401 (fixtures and helpers)

FRAME = 58


def words(frame: bytes):
    padded = frame + b"\0\0"
    return list(np.frombuffer(padded, dtype="<i4").astype(int))


@pytest.fixture(scope="module")
def frames(run_fogmwd, tmp_path_factory):
    out = tmp_path_factory.mktemp("frames") / "frames.bin"
    run_fogmwd("frames", "--out", out, "--duration-s", 400, "--seed", 2)
    raw = out.read_bytes()
    inputs = np.genfromtxt(f"{out}.csv", delimiter=",", names=True)
    return [raw[i:i + FRAME] for i in range(0, len(raw), FRAME)], inputs


def stream(model, frames, inputs, mutate=lambda k, f: [f]):
    md, _, vrs = model
    fmu, log = slave(model)
    initialize(fmu, vrs, integers={"source": 2, "method": 3})
    w = [vrs[f"frame.word[{k}]"] for k in range(1, 16)]
    t = 0.0
    for k, f in enumerate(frames):
        for g in mutate(k, f):
            fmu.setInteger(w, words(g))
            fmu.setReal([vrs["tally.md"]], [inputs["tally_md_m"][k]])
            fmu.setBoolean([vrs["drilling.active"]], [bool(inputs["drilling"][k])])
            fmu.doStep(t, 0.01)
            t += 0.01
    names = ["frames.received", "frames.accepted", "frames.repaired", "frames.rejected",
             "frames.missing", "frames.crcFailures", "frames.duplicates", "frames.reordered",
             "frames.timestampFaults", "frames.muxSkew", "frames.malformed", "frames.gapsTooLong"]
    counts = dict(zip(names, fmu.getInteger([vrs[n] for n in names])))
    inc = fmu.getReal([vrs["inclination"]])[0]
    fmu.terminate()
    fmu.freeInstance()
    return counts, inc


def adds_up(c):
    assert c["frames.received"] == c["frames.accepted"] + c["frames.repaired"] + c["frames.rejected"]
    assert c["frames.rejected"] == sum(c[k] for k in ("frames.crcFailures", "frames.duplicates",
        "frames.reordered", "frames.timestampFaults", "frames.muxSkew", "frames.malformed",
        "frames.gapsTooLong"))


def test_a_clean_frame_stream_is_all_accepted_and_tracks_the_truth(model, frames):
    f, inputs = frames
    c, inc = stream(model, f, inputs)
    adds_up(c)
    assert c["frames.accepted"] == len(f) == 40000
    assert inc == pytest.approx(inputs["truth_inclination_deg"][-1], abs=0.05)


def test_dropped_duplicated_and_corrupted_frames_are_counted_by_kind(model, frames):
    f, inputs = frames

    def faults(k, frame):
        if k % 1000 == 500:
            return []  # dropped
        if k == 2222:
            return [frame, frame]  # duplicated
        if k == 3333:
            bad = bytearray(frame)
            bad[20] ^= 0xFF
            return [bytes(bad)]  # CRC
        return [frame]

    c, inc = stream(model, f, inputs, faults)
    adds_up(c)
    # 40 dropped frames, and the CRC-rejected one, are bridged by the frame after each.
    assert c["frames.repaired"] == c["frames.missing"] == 41
    assert c["frames.duplicates"] == 1
    assert c["frames.crcFailures"] == 1
    assert c["frames.received"] == 40000 - 40 + 1
    assert inc == pytest.approx(inputs["truth_inclination_deg"][-1], abs=0.05)
