#!/usr/bin/python3
"""Twin of bench_safetensors.cpp: the same files, the same algorithm (map the file, parse and check
the JSON header, copy every tensor out into its own array, optionally converting F16 -> F32).
Run with /usr/bin/python3 (Debian's numpy). Prints milliseconds per load, median of N runs."""
import json
import mmap
import os
import statistics
import struct
import sys
import time

import numpy as np

DTYPES = {"F32": np.float32, "F16": np.float16, "F64": np.float64, "BF16": None, "I64": np.int64,
          "I32": np.int32, "I8": np.int8, "U8": np.uint8, "BOOL": np.bool_}


def load(path, to=None):
    f = open(path, "rb")
    m = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
    try:
        (n,) = struct.unpack("<Q", m[:8])
        header = json.loads(m[8:8 + n])
        base = 8 + n
        out = {}
        for name, e in header.items():
            if name == "__metadata__":
                continue
            begin, end = e["data_offsets"]
            dtype = np.dtype(DTYPES[e["dtype"]])
            view = np.frombuffer(m, dtype=dtype, count=(end - begin) // dtype.itemsize, offset=base + begin)
            out[name] = (view.astype(to) if to is not None else view.copy()).reshape(e["shape"])
            del view  # release the export so the map can close
        return out
    finally:
        m.close()
        f.close()


def bench(label, path, to=None, runs=15):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        load(path, to)
        times.append((time.perf_counter() - t) * 1e3)
    print(f"{label} {statistics.median(times):.3f} ms")


if __name__ == "__main__":
    d = os.environ.get("VTLA_BENCH_DIR", "/tmp")
    bench("numpy_LoadF32", f"{d}/vtla_bench_f32.safetensors")
    bench("numpy_LoadF16AsF32", f"{d}/vtla_bench_f16.safetensors", np.float32)
