"""The results store: a folder of Parquet parts, one row per run.

The client (never a worker) writes a part for each batch of results as they arrive, under a
temporary name renamed into place, so a part is either whole or absent: an interrupted campaign
keeps every batch it wrote, and a rerun skips their run keys. Reading deduplicates by run key,
keeping the row of the newest part (a rerun with --retry-errors supersedes an error row).
"""

import os
import uuid

import pyarrow as pa
import pyarrow.parquet as pq

from .worker import ERRORS, MAXIMA

PART_PREFIX = "part-"

_fields = [
    ("run_key", pa.string()),
    ("grade", pa.string()),
    ("profile", pa.string()),
    ("method", pa.int64()),
    ("method_name", pa.string()),
    ("seed", pa.int64()),
    ("step_s", pa.float64()),
    ("parameters", pa.string()),
]
_fields += [(f"max_{k}", pa.float64()) for k in MAXIMA]
_fields += [(f"max_after_{k}", pa.float64()) for k in MAXIMA]
_fields += [(f"final_{k}", pa.float64()) for k in ERRORS]
_fields += [("station_md_m", pa.list_(pa.float64())), ("station_time_s", pa.list_(pa.float64()))]
_fields += [(f"station_{k}", pa.list_(pa.float64())) for k in ERRORS]
_fields += [
    ("samples", pa.int64()),
    ("run_time_s", pa.float64()),
    ("status", pa.string()),
    ("error", pa.string()),
    ("worker", pa.string()),
]
SCHEMA = pa.schema(_fields)


class Store:
    def __init__(self, folder):
        self.folder = os.fspath(folder)
        os.makedirs(self.folder, exist_ok=True)

    def parts(self):
        return sorted(
            os.path.join(self.folder, n)
            for n in os.listdir(self.folder)
            if n.startswith(PART_PREFIX) and n.endswith(".parquet")
        )

    def _next_sequence(self):
        names = [os.path.basename(p) for p in self.parts()]
        seqs = [int(n[len(PART_PREFIX):].split("-")[0]) for n in names]
        return max(seqs, default=0) + 1

    def write(self, rows):
        """Writes one part holding `rows` (dicts with the SCHEMA's columns)."""
        if not rows:
            return None
        table = pa.Table.from_pylist(rows, schema=SCHEMA)
        # Sequence first so the names sort in writing order; a uuid so two clients never clash.
        name = f"{PART_PREFIX}{self._next_sequence():06d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = os.path.join(self.folder, f".{name}.tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, os.path.join(self.folder, name))
        return name

    def read_raw(self):
        """Every stored row, duplicates included, in writing order."""
        parts = self.parts()
        if not parts:
            return SCHEMA.empty_table()
        return pa.concat_tables([pq.read_table(p, schema=SCHEMA) for p in parts])

    def read(self):
        """One row per run key: the newest part's."""
        raw = self.read_raw()
        keys = raw.column("run_key").to_pylist()
        last = {k: i for i, k in enumerate(keys)}
        keep = sorted(last.values())
        return raw.take(pa.array(keep, type=pa.int64()))

    def status_by_key(self):
        table = self.read()
        return dict(zip(table.column("run_key").to_pylist(), table.column("status").to_pylist()))
