#!/usr/bin/python3
"""Writes the seed corpora of tests/fuzz/corpus/ from the repository's configs and fixtures, plus
a few hand-made edge cases per target. Run from anywhere: /usr/bin/python3 tests/fuzz/make_corpus.py
(needs python3-msgpack for the wire seeds). corpus/episode/ is written by the fuzz build's
make_episode_seeds (scripts/fuzz seeds). Existing seed files are overwritten, others are kept."""
import json
import pathlib
import re
import struct

import msgpack

FUZZ = pathlib.Path(__file__).resolve().parent
ROOT = FUZZ.parent.parent
CORPUS = FUZZ / "corpus"
SEP = b"\n--8<--\n"  # fuzz_support.hpp: kFileSeparator


def put(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def read(rel):
    return (ROOT / rel).read_bytes()


def safetensors(tensors, metadata=None, pad=True):
    """tensors: [(name, dtype, shape, bytes)] -> a file as the reference writer lays it out."""
    header, blob = {}, b""
    for name, dtype, shape, data in sorted(tensors):
        header[name] = {"dtype": dtype, "shape": shape, "data_offsets": [len(blob), len(blob) + len(data)]}
        blob += data
    if metadata:
        header["__metadata__"] = metadata
    h = json.dumps(header, separators=(",", ":")).encode()
    if pad:
        h += b" " * (-len(h) % 8)
    return struct.pack("<Q", len(h)) + h + blob


def f64(values):
    return struct.pack("<%dd" % len(values), *values)


def f32(values):
    return struct.pack("<%df" % len(values), *values)


# --- safetensors ---
put("safetensors", "numpy_written.safetensors", read("tests/fixtures/safetensors/numpy_written.safetensors"))
put("safetensors", "empty.safetensors", safetensors([]))
put("safetensors", "dtypes.safetensors", safetensors([
    ("a.f16", "F16", [2], b"\x00\x3c\x00\xc0"), ("b.bf16", "BF16", [1, 2], b"\x80\x3f\x00\x40"),
    ("c.i64", "I64", [1], struct.pack("<q", -5)), ("d.u8", "U8", [3], b"\x01\x02\x03"),
    ("e.bool", "BOOL", [2], b"\x00\x01"), ("f.i8", "I8", [0, 4], b""), ("g.f64", "F64", [], f64([1.5])),
    ("h.i32", "I32", [1, 1, 1], struct.pack("<i", 7))], {"format": "pt", "note": "edge"}))
put("safetensors", "unpadded.safetensors", safetensors([("w", "F32", [2, 2], f32([1, 2, 3, 4]))], pad=False))

# --- config: child / base / scales/tiny.yaml ---
def cfg(name, *files):
    put("config", name, SEP.join(f if isinstance(f, bytes) else f.encode() for f in files))

cfg("inherit.yaml", read("tests/fixtures/config/inherit/child.yaml"), read("tests/fixtures/config/inherit/base.yaml"))
variant = read("configs/variants/omnivtla.yaml").replace(
    b"base: [../scales/tiny.yaml, families/pi0_gripper.yaml]", b"base: [scales/tiny.yaml, base.yaml]")
cfg("variant_on_scale.yaml", variant, read("configs/variants/families/pi0_gripper.yaml"), read("configs/scales/tiny.yaml"))
cfg("cycle.yaml", "base: base.yaml\na: 1\n", "base: child.yaml\nb: 2\n")
cfg("list_bases.yaml", "base: [base.yaml, scales/tiny.yaml]\npolicy: {name: multi}\n",
    read("tests/fixtures/config/inherit/left.yaml"), "scale: tiny\npresets: {p: {type: x, width: 4}}\n")
cfg("missing_base.yaml", read("tests/fixtures/config/missing_base.yaml"))
cfg("duplicate_key.yaml", read("tests/fixtures/config/duplicate_key.yaml"))
cfg("malformed.yaml", read("tests/fixtures/config/malformed.yaml"))
cfg("effector.yaml", "base: base.yaml\nend_effector:\n  type: end_effector.parallel_gripper\n  ik_restarts: 3\n",
    "end_effector: {urdf: robots/x.urdf, state: joint, workspace_min: [0, 0, 0], workspace_max: [1, 1, 1]}\n")
cfg("anchors.yaml", "a: &x {k: [1, 2, 3]}\nb: *x\nc: !!str 5\nd: 'quoted'\ne: .inf\nf: ~\ng: [yes, no, 0x10]\n")

# --- urdf ---
for name in ["ur5.urdf", "ur5_gripper.urdf", "parallel_gripper.urdf", "dexterous_hand.urdf"]:
    put("urdf", name, read("configs/robots/" + name))
put("urdf", "fixture_robot.urdf", read("tests/fixtures/config/sub/robot.urdf"))
put("urdf", "joint_kinds.urdf", """<robot name="kinds">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1" rpy="0 1.57 0"/>
    <axis xyz="1 0 0"/><limit lower="-0.1" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 1 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="j4" type="floating"><parent link="c"/><child link="d"/></joint>
</robot>
""")

# --- layout ---
for name in ["paxini_gripper.yaml", "paxini_hand.yaml"]:
    put("layout", name, read("configs/sensors/" + name))
put("layout", "canvas_layer.yaml", """name: edge
sensor: {model: paxini, resolution: 0.5, fx_range: [-1, 1], fy_range: [-1, 1], fz_range: [0, 2], noise_std: 0.1}
image: {mode: per_frame, interpolation: linear, size: 16}
canvas: [4, 8]
pads:
  - {name: a, grid: [2, 3], pitch_mm: 1.0, at: [0, 0], layer_mm: 0.2}
  - {name: b, grid: [1, 1], pitch_mm: 2.5, at: [3, 7]}
""")
put("layout", "base_chain.yaml", "base: paxini_gripper.yaml\nname: derived\n")

# --- forces_csv ---
put("forces_csv", "gripper_press.csv", read("tests/fixtures/tactile/gripper_press.csv"))
put("forces_csv", "hand_grasp.csv", read("tests/fixtures/tactile/hand_grasp.csv"))
put("forces_csv", "gripper_all_zero_crlf.csv", "pad,taxel,fx,fy,fz\r\n" + "".join(
    "%s,%d,0,0,%s\r\n" % (pad, t, "1e-3" if t % 7 == 0 else "0") for pad in ["left_pad", "right_pad"] for t in range(54)))

# --- objtac: meta.yaml / trial_0/tactile.safetensors / trial_0/video_timestamps.safetensors ---
meta_one = b"""name: ceramic mug
material: ceramic
roughness: smooth
hardness: rigid
description: a white ceramic mug with a handle
"""
ts = [0.0, 1 / 60, 2 / 60, 3 / 60]
tactile = safetensors([("timestamps", "F64", [4], f64(ts)), ("forces", "F32", [4, 2, 3], f32([0.5] * 24))],
                      {"format": "vtla-objtac", "version": "1", "units": "N"})
video_ts = safetensors([("timestamps", "F64", [3], f64([0.0, 1 / 30, 2 / 30]))], {"format": "vtla-objtac", "version": "1"})
put("objtac", "trial.bin", SEP.join([meta_one, tactile, video_ts]))
put("objtac", "meta_only.yaml", meta_one)
put("objtac", "meta_bad_label.yaml", meta_one.replace(b"ceramic\n", b"cheese\n", 1))

# --- task ---
for p in sorted((ROOT / "configs/tasks").glob("*.yaml")):
    put("task", p.name, p.read_bytes())

# --- wire: openpi-style requests (msgpack-numpy, bin keys as Python packs them) ---
def nd(dtype, shape, data):
    return {b"__ndarray__": True, b"data": data, b"dtype": dtype, b"shape": list(shape)}

put("wire", "libero.msgpack", msgpack.packb({
    "observation/image": nd("|u1", [2, 2, 3], bytes(range(12))),
    "observation/wrist_image": nd("|u1", [2, 2, 3], bytes(12)),
    "observation/state": nd("<f4", [8], f32([0.1] * 8)),
    "prompt": "pick up the can"}))
put("wire", "nested.msgpack", msgpack.packb({
    "images": {"cam_high": nd("|u1", [3, 2, 2], bytes(12))},
    "tactile": {"gripper": nd("<f8", [2, 3], f64([0.0] * 6))},
    "state": nd(">i8", [1], struct.pack(">q", 3)),
    "flag": {b"__npgeneric__": True, b"data": 1, b"dtype": "<i8"},
    "list": [None, True, 1.5, -7, b"raw", [], {}]}))
put("wire", "scalars.msgpack", msgpack.packb([2**63 - 1, -2**63, 1e308, float("nan"), "x" * 40], use_single_float=False))
