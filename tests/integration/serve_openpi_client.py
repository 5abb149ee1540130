#!/usr/bin/python3
"""Drives `vtla serve` the way openpi's Python client does, and checks it.

A client in the style of openpi_client.WebsocketClientPolicy (msgpack-numpy framing, metadata on
connect, text frame = server error), on Debian's python3-websockets 10.4 (asyncio API; the sync
client of openpi needs websockets >= 11) and python3-msgpack:

  1. /healthz answers 200 "OK\\n"; a handshake without the API key is refused with 401;
  2. the metadata lists the policy's observation keys, action dim and horizon;
  3. infer() returns "actions" [H, A] equal to `vtla act` (actions_raw) on the same observation
     and seed, and server_timing;
  4. load: CLIENTS concurrent clients x REQUESTS requests each, no failed request; p50/p99 latency
     and throughput printed;
  5. BAD clients sending malformed messages (garbage bytes, a list, a missing and an unexpected
     key, a float image, NaN forces, a text frame, an oversized message) mixed with as many good
     ones: every good request is answered, every bad one refused with a text frame + close 1011
     (1009 for the oversized one) and the server still healthy.

  serve_openpi_client.py VTLA_BINARY VARIANT_YAML WORKDIR [--clients N] [--requests M] [--bad N]
Exit 0 on success, 77 (ctest: skipped) when websockets/msgpack/numpy are missing, 1 on failure.
"""
import argparse
import asyncio
import json
import os
import re
import signal
import struct
import subprocess
import sys
import time
import urllib.error
import urllib.request

try:
    import msgpack
    import numpy as np
    import websockets
except ImportError as e:  # pragma: no cover - depends on the machine
    print(f"SKIP: {e} (install python3-websockets python3-msgpack python3-numpy)")
    sys.exit(77)


# --- openpi's msgpack-numpy framing (the same wire form as openpi_client/msgpack_numpy.py) ---
def pack_array(obj):
    if isinstance(obj, np.ndarray):
        return {b"__ndarray__": True, b"data": obj.tobytes(), b"dtype": obj.dtype.str, b"shape": obj.shape}
    if isinstance(obj, np.generic):
        return {b"__npgeneric__": True, b"data": obj.item(), b"dtype": obj.dtype.str}
    return obj


def unpack_array(obj):
    if b"__ndarray__" in obj:
        return np.ndarray(buffer=obj[b"data"], dtype=np.dtype(obj[b"dtype"]), shape=obj[b"shape"])
    if b"__npgeneric__" in obj:
        return np.dtype(obj[b"dtype"]).type(obj[b"data"])
    return obj


def packb(obj):
    return msgpack.packb(obj, default=pack_array)


def unpackb(data):
    return msgpack.unpackb(data, object_hook=unpack_array)


class WebsocketClientPolicy:
    """openpi_client.WebsocketClientPolicy's behaviour on the asyncio API."""

    def __init__(self, uri, api_key=None):
        self.uri, self.api_key = uri, api_key

    async def connect(self):
        headers = {"Authorization": f"Api-Key {self.api_key}"} if self.api_key else None
        self.ws = await websockets.connect(self.uri, compression=None, max_size=None, extra_headers=headers)
        self.metadata = unpackb(await self.ws.recv())
        return self

    async def infer(self, obs):
        await self.ws.send(packb(obs))
        response = await self.ws.recv()
        if isinstance(response, str):
            raise RuntimeError(f"Error in inference server:\n{response}")
        return unpackb(response)

    async def close(self):
        await self.ws.close()


# --- safetensors (vtla act's files) with numpy + json only ---
DTYPES = {"U8": np.uint8, "F32": np.float32, "F64": np.float64, "BOOL": np.bool_, "I64": np.int64}


def read_safetensors(path):
    with open(path, "rb") as f:
        n = struct.unpack("<Q", f.read(8))[0]
        header = json.loads(f.read(n))
        data = f.read()
    meta = header.pop("__metadata__", {})
    out = {}
    for name, t in header.items():
        b, e = t["data_offsets"]
        out[name] = np.frombuffer(data[b:e], dtype=DTYPES[t["dtype"]]).reshape(t["shape"])
    return out, meta


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def percentile(values, q):
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q / 100.0 * (len(v) - 1))))]


async def good_client(uri, key, obs, requests, latencies):
    c = await WebsocketClientPolicy(uri, key).connect()
    for _ in range(requests):
        t0 = time.perf_counter()
        r = await c.infer(obs)
        latencies.append((time.perf_counter() - t0) * 1000.0)
        if r["actions"].ndim != 2:
            raise RuntimeError(f"actions of shape {r['actions'].shape}")
    await c.close()


async def bad_client(uri, key, obs, kind):
    """Sends one malformed message; returns (text frame, close code)."""
    ws = await websockets.connect(uri, compression=None, max_size=None,
                                  extra_headers={"Authorization": f"Api-Key {key}"})
    await ws.recv()  # metadata
    text = None
    try:  # the server may close (1009) while a large message is still being sent
        if kind == "garbage":
            await ws.send(b"\xc1\xff\x00garbage")
        elif kind == "list":
            await ws.send(packb([1, 2, 3]))
        elif kind == "missing":
            await ws.send(packb({k: v for k, v in obs.items() if k != "state"}))
        elif kind == "extra":
            await ws.send(packb(dict(obs, **{"images/side": obs["images/base"]})))
        elif kind == "float_image":
            await ws.send(packb(dict(obs, **{"images/base": obs["images/base"].astype(np.float32)})))
        elif kind == "nan":  # NaN forces, or a NaN state for a policy without touch
            floats = {k: v.copy() for k, v in obs.items() if k.startswith("tactile/")} or {"state": obs["state"].copy()}
            for v in floats.values():
                v.flat[0] = np.nan
            await ws.send(packb(dict(obs, **floats)))
        elif kind == "text":
            await ws.send("not msgpack")
        elif kind == "oversized":
            await ws.send(b"\x00" * (3 << 20))
        while True:
            m = await ws.recv()
            if isinstance(m, str):
                text = m
    except websockets.exceptions.ConnectionClosed as e:
        return text, e.code


BAD_KINDS = ["garbage", "list", "missing", "extra", "float_image", "nan", "text", "oversized"]


async def run(args, uri, key, obs, want):
    # 1. Without the key: refused at the handshake.
    try:
        await websockets.connect(uri, compression=None, max_size=None)
        fail("a handshake without the API key was accepted")
    except websockets.exceptions.InvalidStatusCode as e:
        if e.status_code != 401:
            fail(f"handshake without the key: status {e.status_code}, wanted 401")
    # 2, 3. Metadata and parity with `vtla act`.
    c = await WebsocketClientPolicy(uri, key).connect()
    meta = c.metadata
    for k in obs:
        if k != "prompt" and k not in meta["observation"]:
            fail(f"metadata lacks {k}: {sorted(meta['observation'])}")
    if [meta["horizon"], meta["action_dim"]] != list(want.shape):
        fail(f"metadata horizon/action_dim {meta['horizon']}/{meta['action_dim']} vs vtla act {want.shape}")
    r = await c.infer(obs)
    got = r["actions"]
    if got.dtype != np.float32 or got.shape != want.shape or not np.array_equal(got, want):
        fail(f"infer actions {got.dtype} {got.shape} differ from vtla act's {want.dtype} {want.shape}: "
             f"max |diff| {np.abs(got.astype(np.float64) - want).max() if got.shape == want.shape else 'n/a'}")
    if "infer_ms" not in r["server_timing"]:
        fail(f"server_timing lacks infer_ms: {r['server_timing']}")
    r2 = await c.infer(obs)
    if "prev_total_ms" not in r2["server_timing"] or not np.array_equal(r2["actions"], want):
        fail(f"second request: {r2['server_timing']}")
    await c.close()
    print(f"parity: actions {got.shape} equal to vtla act's; metadata {meta['variant']} "
          f"horizon {meta['horizon']} action_dim {meta['action_dim']}; infer_ms {r['server_timing']['infer_ms']:.1f}")

    # 4. Load.
    latencies = []
    t0 = time.perf_counter()
    results = await asyncio.gather(*[good_client(uri, key, obs, args.requests, latencies) for _ in range(args.clients)],
                                   return_exceptions=True)
    wall = time.perf_counter() - t0
    errors = [e for e in results if isinstance(e, Exception)]
    if errors or len(latencies) != args.clients * args.requests:
        fail(f"load: {len(errors)} clients failed ({errors[:1]}), {len(latencies)} of {args.clients * args.requests} answered")
    print(f"load: {args.clients} clients x {args.requests} requests: 0 failed, latency p50 {percentile(latencies, 50):.1f} ms "
          f"p99 {percentile(latencies, 99):.1f} ms, throughput {len(latencies) / wall:.1f} requests/s ({wall:.1f} s)")

    # 5. Malformed messages mixed with good clients.
    if args.bad:
        good_latencies = []
        tasks = [good_client(uri, key, obs, args.bad_requests, good_latencies) for _ in range(args.bad)]
        kinds = [BAD_KINDS[i % len(BAD_KINDS)] for i in range(args.bad)]
        tasks += [bad_client(uri, key, obs, kind) for kind in kinds]
        results = await asyncio.gather(*tasks, return_exceptions=True)
        good_errors = [e for e in results[: args.bad] if isinstance(e, Exception)]
        if good_errors or len(good_latencies) != args.bad * args.bad_requests:
            fail(f"mixed: good clients failed: {good_errors[:2]}")
        for kind, res in zip(kinds, results[args.bad:]):
            if isinstance(res, Exception):
                fail(f"mixed: bad client '{kind}' raised {res!r}")
            text, code = res
            want_code = 1009 if kind == "oversized" else 1011
            if code != want_code or (kind != "oversized" and not text):
                fail(f"mixed: bad client '{kind}': text {text!r}, close code {code} (wanted {want_code})")
        print(f"mixed: {args.bad} good clients x {args.bad_requests} requests all answered; {args.bad} malformed "
              f"({', '.join(sorted(set(kinds)))}) refused with text + 1011 (oversized: 1009)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("vtla")
    ap.add_argument("variant")
    ap.add_argument("workdir")
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--requests", type=int, default=5)
    ap.add_argument("--bad", type=int, default=8)
    ap.add_argument("--bad-requests", type=int, default=3)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=300, help="seconds for all client checks together")
    args = ap.parse_args()
    os.makedirs(args.workdir, exist_ok=True)
    obs_file, chunk_file = os.path.join(args.workdir, "obs.safetensors"), os.path.join(args.workdir, "chunk.safetensors")
    common = [args.variant, "--random-init", "--seed", str(args.seed), "--threads", str(args.threads)]
    subprocess.run([args.vtla, "act", *common, "--example-obs", obs_file], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([args.vtla, "act", *common, "--obs", obs_file, "--out", chunk_file], check=True, stdout=subprocess.DEVNULL)
    tensors, meta = read_safetensors(obs_file)
    obs = {k: v[0] for k, v in tensors.items() if k.startswith(("images/", "tactile/")) or k == "state"}
    obs["prompt"] = meta["prompt"]
    want = read_safetensors(chunk_file)[0]["actions_raw"][0]

    key = "test-key"
    server = subprocess.Popen([args.vtla, "serve", *common, "--host", "127.0.0.1", "--port", "0", "--api-key", key,
                               "--max-message-mb", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        m = re.search(r"ws://127\.0\.0\.1:(\d+)", line)
        if not m:
            fail(f"vtla serve did not start: {line!r} {server.stderr.read()[:2000] if server.poll() is not None else ''}")
        port = int(m.group(1))
        print(line.strip())
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=10) as r:
            body = r.read().decode()
            if r.status != 200 or body != "OK\n":
                fail(f"/healthz: {r.status} {body!r}")
        asyncio.run(asyncio.wait_for(run(args, f"ws://127.0.0.1:{port}", key, obs, want), timeout=args.timeout))
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=10) as r:
            if r.status != 200:
                fail("/healthz after the malformed clients")
    finally:
        server.send_signal(signal.SIGTERM)
        try:
            out, err = server.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
            fail("vtla serve did not stop on SIGTERM")
    if server.returncode != 0 or "stopped (SIGTERM)" not in out:
        fail(f"vtla serve exit {server.returncode}: {out[-500:]} {err[-1000:]}")
    print(out.strip().splitlines()[-1])
    refused_lines = [l for l in err.splitlines() if "refused:" in l]
    if args.bad and len(refused_lines) < args.bad - args.bad // len(BAD_KINDS):  # the oversized ones are dropped, not refused
        fail(f"expected a log line per refused request, got {len(refused_lines)}:\n{err[-2000:]}")
    print("ok")


if __name__ == "__main__":
    main()
