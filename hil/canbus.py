"""The bench over a CAN bus (`hil/bench.py --can virtual|socketcan:IFACE`).

A tool-side sender (the FPGA's CAN controller) puts each delivered frame on the bus as the
message set says (`fogmwd can --describe`, src/can): 9 classic `RAW_SEGMENT` frames or one CAN FD
`RAW_FD` frame, with the bus faults applied (lost and swapped CAN frames, error frames, bus-off
and recovery). The bench side takes the CAN frames from the bus, reassembles the FPGA frames
(the same rules as the core's `can::Reassembler`), and hands them to the FMU one per step
exactly as the direct path does. At each station (the last frame of each program step) the
FMU's survey goes back on the bus as the station's messages, encoded by the core
(`fogmwd can --encode-surveys`); an MWD-side listener decodes them with cantools from the
generated DBC. Every CAN frame on the bus can be logged (`--can-log`, candump's `ID#HEX`).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import threading

# Linux can/error.h: the error class bits of an error frame's identifier.
CAN_ERR_PROT = 0x008
CAN_ERR_BUSOFF = 0x040
CAN_ERR_BUSERROR = 0x080
CAN_ERR_RESTARTED = 0x100


class BusError(Exception):
    pass


def can_spec(text: str):
    """`virtual` or `socketcan:IFACE` → (interface, channel)."""
    if text == "virtual":
        return "virtual", None
    kind, _, channel = text.partition(":")
    if kind == "socketcan" and channel:
        return "socketcan", channel
    raise argparse.ArgumentTypeError(f"--can `{text}`: accepted: virtual or socketcan:IFACE")


def _frames(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--can-bus-off-frames `{text}`: not an integer") from None
    if not 1 <= v <= 50:
        # A gap of more than 51 frames is one the timing checker does not bridge.
        raise argparse.ArgumentTypeError(f"--can-bus-off-frames {v}: accepted: 1 to 50")
    return v


def add_arguments(p: argparse.ArgumentParser, count):
    g = p.add_argument_group("CAN bus (--can; bus faults isolated like the frame faults, seeded by --fault-seed)")
    g.add_argument("--can", type=can_spec, help="take the frames over a python-can bus: virtual | socketcan:IFACE")
    g.add_argument("--can-fd", action="store_true", help="one CAN FD frame per FPGA frame instead of 9 classic segments")
    g.add_argument("--can-lose", type=count("--can-lose"), default=0, help="CAN frames lost on the bus")
    g.add_argument("--can-reorder", type=count("--can-reorder"), default=0, help="CAN frames swapped with the next")
    g.add_argument("--can-error-frames", type=count("--can-error-frames"), default=0, help="error frames (virtual bus)")
    g.add_argument("--can-bus-off", type=count("--can-bus-off"), default=0,
                   help="bus-off events of the sender, each losing --can-bus-off-frames frames before recovery (virtual bus)")
    g.add_argument("--can-bus-off-frames", type=_frames, default=5,
                   help="frames lost per bus-off (1 to 50; default 5, 50 ms)")
    g.add_argument("--can-log", help="write every CAN frame on the bus here (candump ID#HEX lines)")


def check_flags(args):
    """The bus flags go with --can."""
    given = [f"--{n.replace('_', '-')}" for n in ("can_fd", "can_lose", "can_reorder", "can_error_frames",
                                                 "can_bus_off", "can_log") if getattr(args, n)]
    if given and not args.can:
        raise BusError(f"{', '.join(given)}: accepted with --can virtual|socketcan:IFACE only")


class Describe:
    def __init__(self, d: dict):
        self.ids = {m["name"]: m["id"] for m in d["messages"]}
        self.segments = d["segments"]
        self.payload = d["segment_payload"]
        self.fd_len = d["fd_length"]
        self.frame_len = d["frame_len"]

    def can_frames(self, frame: bytes, seq: int, fd: bool):
        if fd:
            data = frame + bytes([seq % 256]) + b"\0" * (self.fd_len - self.frame_len - 1)
            return [(self.ids["RAW_FD"], data)]
        out = []
        for i in range(self.segments):
            chunk = frame[self.payload * i:self.payload * (i + 1)]
            out.append((self.ids["RAW_SEGMENT"], bytes([i | (seq % 16) << 4]) + chunk + b"\0" * (self.payload - len(chunk))))
        return out


class Reassembler:
    """The core's can::Reassembler, rule for rule (tests/python/test_can.py checks they agree)."""

    def __init__(self, d: Describe):
        self.d = d
        self.open: list[list] = []  # [sequence, received mask, bytearray]
        self.counts = {"can_frames": 0, "frames": 0, "incomplete": 0, "out_of_order": 0,
                       "duplicate_segments": 0, "malformed": 0}

    def push(self, can_id: int, data: bytes):
        d, c = self.d, self.counts
        if can_id == d.ids["RAW_FD"] and len(data) == d.fd_len:
            c["can_frames"] += 1
            c["frames"] += 1
            return bytes(data[:d.frame_len])
        if can_id != d.ids["RAW_SEGMENT"] or len(data) != 8 or (data[0] & 0x0F) >= d.segments:
            c["malformed"] += 1
            return None
        c["can_frames"] += 1
        index, seq = data[0] & 0x0F, data[0] >> 4
        slot = next((k for k, s in enumerate(self.open) if s[0] == seq), None)
        if slot is None:
            before = len(self.open)
            self.open = [s for s in self.open if (seq - s[0]) & 0x0F == 1]
            c["incomplete"] += before - len(self.open)
            self.open.append([seq, 0, bytearray(d.segments * d.payload)])
            slot = len(self.open) - 1
        s = self.open[slot]
        if s[1] >> index & 1:
            c["duplicate_segments"] += 1
            return None
        if s[1] >> index or slot + 1 < len(self.open):
            c["out_of_order"] += 1
        s[1] |= 1 << index
        s[2][d.payload * index:d.payload * (index + 1)] = data[1:]
        if s[1] == (1 << d.segments) - 1:
            self.open.pop(slot)
            c["frames"] += 1
            return bytes(s[2][:d.frame_len])
        return None

    def finish(self):
        self.counts["incomplete"] += len(self.open)
        self.open = []
        return self.counts


def plan_bus_faults(args, delivered, plan, times_s, rng):
    """Isolated bus faults on the delivered stream: each at least 3 frames from any other fault
    (frame or bus), outside the saturation windows, never on the first frame or the last few."""
    n = len(delivered)
    span = args.can_bus_off_frames
    wanted = {"bus_off": args.can_bus_off, "lose": args.can_lose, "reorder": args.can_reorder,
              "error_frame": args.can_error_frames}
    total = sum(wanted.values())
    if not total:
        return {k: [] for k in wanted}
    frame_faults = set()
    for k in ("drop", "duplicate", "reorder", "crc"):
        frame_faults |= set(plan[k])
    saturated = {k for axis, a, b in args.saturate for k, t in enumerate(times_s) if a <= t <= b}

    def clean(p, width):
        if p < 4 or p + width + 4 > n:
            return False
        idx = [delivered[q][0] for q in range(p - 3, p + width + 3)]
        return all(b - a == 1 for a, b in zip(idx, idx[1:])) and not (set(idx) & (frame_faults | saturated))

    taken: list[tuple[int, int]] = []
    chosen = {k: [] for k in wanted}
    order = rng.permutation(n)
    i = 0
    for kind in ("bus_off", "lose", "reorder", "error_frame"):
        width = span if kind == "bus_off" else 2 if kind == "reorder" else 1
        while len(chosen[kind]) < wanted[kind]:
            if i >= len(order):
                raise BusError(f"could not place {wanted[kind]} isolated bus faults '{kind}' in {n} frames "
                               "(--can-lose, --can-reorder, --can-error-frames, --can-bus-off)")
            p = int(order[i])
            i += 1
            if not clean(p, width) or any(p < b + 3 and a < p + width + 3 for a, b in taken):
                continue
            taken.append((p, p + width))
            chosen[kind].append(p)
    return {k: sorted(v) for k, v in chosen.items()}


def bus_expectation(args, bus_plan, expected):
    """What the bus faults add to the FMU's expected counters, and the bus counts."""
    e = dict(expected)
    lost = len(bus_plan["lose"]) + args.can_bus_off_frames * len(bus_plan["bus_off"])
    e["received"] -= lost
    e["repaired"] += len(bus_plan["lose"]) + len(bus_plan["bus_off"])
    e["missing"] += lost
    if args.can_fd:
        # Two whole FPGA frames swapped: the frame-level reorder.
        e["rejected"] += len(bus_plan["reorder"])
        e["reordered"] += len(bus_plan["reorder"])
        e["repaired"] += len(bus_plan["reorder"])
        e["missing"] += len(bus_plan["reorder"])
    e["accepted"] = e["received"] - e["rejected"] - e["repaired"]
    bus = {"error_frames": len(bus_plan["error_frame"]) + 2 * len(bus_plan["bus_off"]),
           "bus_off": len(bus_plan["bus_off"]), "restarted": len(bus_plan["bus_off"]),
           "incomplete": 0 if args.can_fd else len(bus_plan["lose"]),
           "out_of_order": 0 if args.can_fd else len(bus_plan["reorder"])}
    return e, bus


class Bus:
    """The tool side, the bench side and the MWD side on one python-can channel."""

    def __init__(self, args, describe: Describe, delivered, bus_plan):
        try:
            import can
        except ImportError as e:
            raise BusError(f"python-can is needed for --can ({e}): use the project's .venv") from None
        self.can = can
        self.args, self.d = args, describe
        interface, channel = args.can
        if interface == "socketcan" and (args.can_error_frames or args.can_bus_off):
            raise BusError("--can-error-frames and --can-bus-off need --can virtual: a socketcan interface cannot "
                           "send error frames (its own are counted)")
        channel = channel or f"fogmwd-bench-{id(self)}"
        kw = {"fd": True} if args.can_fd and interface == "socketcan" else {}
        try:
            self.tool = can.Bus(interface=interface, channel=channel, **kw)
            self.nav = can.Bus(interface=interface, channel=channel, receive_own_messages=False, **kw)
            self.mwd = can.Bus(interface=interface, channel=channel, **kw)
        except (can.CanError, OSError, ValueError) as e:
            raise BusError(f"--can {interface}:{channel}: cannot open the bus ({e})") from None
        self.delivered, self.bus_plan = delivered, bus_plan
        self.reassembler = Reassembler(describe)
        self.counts = {"error_frames": 0, "bus_off": 0, "restarted": 0}
        self.done = threading.Event()
        self.sender_error = None
        self.log = [] if args.can_log else None
        self.survey_encoder = None  # set by the bench once the bus is open
        self.surveys_sent = 0

    def _message(self, can_id, data):
        return self.can.Message(arbitration_id=can_id, data=data, is_extended_id=False,
                                is_fd=len(data) > 8, bitrate_switch=len(data) > 8)

    def _error(self, klass):
        return self.can.Message(arbitration_id=klass, is_error_frame=True, data=bytes(8), is_extended_id=False)

    def start(self, period_s=None):
        self.thread = threading.Thread(target=self._send, args=(period_s,), daemon=True)
        self.thread.start()

    def _send(self, period_s):
        import time
        try:
            p = self.bus_plan
            lose, reorder, errors = set(p["lose"]), set(p["reorder"]), set(p["error_frame"])
            off = {q: start for start in p["bus_off"] for q in range(start, start + self.args.can_bus_off_frames)}
            t0 = time.monotonic()
            pending = None  # a CAN frame held back to go after the next one (a swap)
            for pos, (_, frame) in enumerate(self.delivered):
                if period_s is not None:
                    wait = t0 + pos * period_s - time.monotonic()
                    if wait > 0:
                        time.sleep(wait)
                if pos in off:
                    # Bus-off: the controller drops what it is handed; the error frame at the
                    # start, the restart after 128 x 11 recessive bits at the end.
                    if pos == off[pos]:
                        self.tool.send(self._error(CAN_ERR_BUSOFF))
                    if pos == off[pos] + self.args.can_bus_off_frames - 1:
                        self.tool.send(self._error(CAN_ERR_RESTARTED))
                    continue
                msgs = self.d.can_frames(frame, pos, self.args.can_fd)
                if pos in lose:
                    # The middle segment of the frame (the frame itself on CAN FD) is lost.
                    msgs.pop(len(msgs) // 2)
                for j, (cid, data) in enumerate(msgs):
                    m = self._message(cid, data)
                    if pending is not None:
                        self.tool.send(m)
                        self.tool.send(pending)
                        pending = None
                        continue
                    if pos in reorder and j == len(msgs) - 1:
                        pending = m  # the frame's last CAN frame goes after the next frame's first
                        continue
                    self.tool.send(m)
                if pos in errors:
                    self.tool.send(self._error(CAN_ERR_PROT | CAN_ERR_BUSERROR))
            if pending is not None:
                self.tool.send(pending)
        except Exception as e:  # reported by the receiver
            self.sender_error = e
        finally:
            self.done.set()

    def next_frame(self):
        """The next reassembled FPGA frame from the bus, or None at the end of the stream."""
        while True:
            m = self.nav.recv(timeout=0.05)
            if m is None:
                if self.done.is_set():
                    m = self.nav.recv(timeout=0.2 if self.args.can[0] == "socketcan" else 0)
                    if m is None:
                        if self.sender_error is not None:
                            raise BusError(f"the tool-side sender failed: {self.sender_error}")
                        return None
                else:
                    continue
            if self.log is not None:
                self.log.append(m)
            if m.is_error_frame:
                self.counts["error_frames"] += 1
                self.counts["bus_off"] += bool(m.arbitration_id & CAN_ERR_BUSOFF)
                self.counts["restarted"] += bool(m.arbitration_id & CAN_ERR_RESTARTED)
                continue
            if m.arbitration_id not in (self.d.ids["RAW_SEGMENT"], self.d.ids["RAW_FD"]):
                continue
            f = self.reassembler.push(m.arbitration_id, bytes(m.data))
            if f is not None:
                return f

    def bus_counters(self):
        c = self.reassembler.counts
        return [self.counts["error_frames"], self.counts["bus_off"], c["incomplete"], c["out_of_order"]]

    def send_survey(self, report: dict):
        """The station's messages, encoded by the core, on the bus (NAV → MWD)."""
        for cid, data in self.survey_encoder(report):
            m = self._message(cid, data)
            self.nav.send(m)
            if self.log is not None:
                self.log.append(m)
            self.surveys_sent += 1

    def close(self, dbc_path):
        """Ends the run: the MWD side decodes what the navigation computer sent (cantools, the
        DBC), the buses are shut down; returns the bus report."""
        self.thread.join(timeout=10)
        counts = dict(self.reassembler.finish())
        counts.update(self.counts)
        surveys = []
        try:
            import cantools
            db = cantools.database.load_file(str(dbc_path))
            while True:
                m = self.mwd.recv(timeout=0)
                if m is None:
                    break
                if m.is_error_frame or m.arbitration_id < 0x300:
                    continue
                msg = db.get_message_by_frame_id(m.arbitration_id)
                surveys.append({"name": msg.name, **msg.decode(bytes(m.data), decode_choices=False)})
        finally:
            for b in (self.tool, self.nav, self.mwd):
                b.shutdown()
        if self.args.can_log:
            with open(self.args.can_log, "w") as f:
                for m in self.log:
                    if m.is_error_frame:
                        f.write(f"{m.arbitration_id | 0x20000000:08X}#{bytes(m.data).hex().upper()}\n")
                    elif m.is_fd:
                        f.write(f"{m.arbitration_id:03X}##0{bytes(m.data).hex().upper()}\n")
                    else:
                        f.write(f"{m.arbitration_id:03X}#{bytes(m.data).hex().upper()}\n")
        return {"interface": self.args.can[0], "fd": self.args.can_fd, "counts": counts,
                "survey_frames_sent": self.surveys_sent, "surveys_received": surveys}


class SurveyEncoder:
    """`fogmwd can --encode-surveys` as a pipe: one station report in, its CAN frames out."""

    def __init__(self, fogmwd_bin):
        try:
            self.proc = subprocess.Popen([fogmwd_bin, "can", "--encode-surveys"], stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
        except OSError as e:
            raise BusError(f"cannot run {fogmwd_bin} can --encode-surveys ({e})") from None

    def __call__(self, report: dict):
        self.proc.stdin.write(json.dumps(report) + "\n")
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise BusError("fogmwd can --encode-surveys: " + self.proc.stderr.read().strip().replace("fogmwd: error: ", ""))
        out = []
        for item in line.split():
            cid, data = item.split("#", 1)
            out.append((int(cid, 16), bytes.fromhex(data)))
        return out

    def close(self):
        self.proc.stdin.close()
        self.proc.wait(timeout=10)
