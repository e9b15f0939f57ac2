#!/usr/bin/python3
"""Rebuilds the MobileNetV2 that the npm package nsfwjs ships in PyTorch and exports its
1280-d globally pooled features for uvd's `torchscript:` encoder (model, JSON sidecar, model
card), checked against a reference forward pass of the same weights in TensorFlow.js.

The network: nsfwjs 4.4.0's `MobileNetV2` (Keras 2.2.4 applications MobileNetV2, alpha 1.0,
fine-tuned from ImageNet into a 5-class image classifier) as a TensorFlow.js Layers model,
224 x 224 RGB input, 2.26 M parameters up to the pooling; its weights are uint8-quantised
(value = min + scale * q per tensor, as tfjs's io.decodeWeights). The classifier head (dense
256 -> 128 -> 5) is dropped: the output is the `flatten_1` layer, the 7 x 7 average pooling
of `out_relu` (1280-d). Its preprocessing is nsfwjs's own `infer()`: RGB / 255, nothing else
(no mean, no std; not Keras's x / 127.5 - 1), which the sidecar's preset reproduces.

Steps:
  1. `node deploy/nsfwjs_reference.cjs PREFIX unpack` writes the package's model.json and
     weight shard as plain files (nsfwjs wraps them in JS modules). Or --tfjs-model DIR reads
     a model.json and its shards directly.
  2. The shards are decoded and dequantised; the Keras layer list in model.json is checked,
     layer by layer, against the MobileNetV2 this file builds (class, filters, kernel, strides,
     padding, bias, ReLU6, epsilon, inputs); every weight is used exactly once, shapes checked.
     Keras kernels are H x W x in x out (depthwise: H x W x in x 1), torch's out x in x H x W;
     Keras's stride-2 convolutions follow ZeroPadding2D ((0, 1), (0, 1)) layers: the padding
     is asymmetric (bottom/right only), unlike torchvision's symmetric padding=1.
  3. TorchScript (traced on a batch of two, reloaded, checked), the sidecar, the model card.
  4. Reference: nsfwjs's own loader and `infer(image, "flatten_1")` run by Node on the
     @tensorflow/tfjs CPU backend, on fixed 224 x 224 images (seeded synthetic images, plus
     --images); the relative L2 error of torch against it must be <= --max-ref-err (1e-3).
  5. Parity: `uvd embed --encoder torchscript:OUT` on the same images (PNG) against torch on
     `uvd preprocess`'s inputs, <= --max-rel-err (1e-4); and uvd's preprocessing of those
     images equals nsfwjs's RGB / 255.

The packages come from deploy/install_deps.sh (`npm ci` into /opt/uvd-npm; --npm-prefix or
$UVD_NPM_PREFIX elsewhere). Nothing is downloaded.

Examples:
  import_mobilenet.py --uvd build/bin/uvd --out models/mobilenet.pt
  uvd embed --encoder torchscript:models/mobilenet.pt --frames demo/frames --out demo.npy
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
DEFAULT_PREFIX = os.environ.get("UVD_NPM_PREFIX", "/opt/uvd-npm")
SIDE = 224
DIM = 1280
ENDPOINT = "flatten_1"
NSFWJS_VERSION = "4.4.0"

# (expansion t, output channels c, repeats n, first stride s): MobileNetV2 (Sandler et al. 2018,
# Table 2), as keras.applications.MobileNetV2 builds it for alpha = 1.0.
SETTINGS = ((1, 16, 1, 1), (6, 24, 2, 2), (6, 32, 3, 2), (6, 64, 4, 2), (6, 96, 3, 1),
            (6, 160, 3, 2), (6, 320, 1, 1))
DELIBERATE_ERRORS = ("transpose-depthwise", "symmetric-padding")


class ImportError_(Exception):
    """A user-facing failure: printed without a stack trace, exit code 2."""


def _torch():
    import torch  # noqa: PLC0415  (lazily, so --help works without torch)

    return torch


def preset() -> dict:
    """nsfwjs's infer(): image.toFloat().div(255), resizeBilinear to 224 only if the image is
    not 224 x 224 already; the network takes RGB in [0, 1]."""
    return {"name": "nsfwjs-mobilenetv2", "resize": "squash", "input_size": SIDE,
            "interpolation": "bilinear", "scale": 1.0 / 255.0, "mean": [0.0, 0.0, 0.0],
            "std": [1.0, 1.0, 1.0],
            "source": f"nsfwjs {NSFWJS_VERSION} core.js infer(): RGB / 255, 224 x 224"}


# ----------------------------------------------------------------------------- tfjs files


def unpack_package(node: str, prefix: str, out: Path) -> dict:
    """The package's model.json and shard as plain files in `out` (nsfwjs_reference.cjs)."""
    run = subprocess.run([node, str(HERE / "nsfwjs_reference.cjs"), prefix, "unpack", str(out)],
                         capture_output=True, text=True)
    if run.returncode != 0:
        raise ImportError_(f"unpacking nsfwjs from {prefix}: {run.stderr.strip()}")
    versions = json.loads((out / "package.json").read_text())
    if versions.get("nsfwjs") != NSFWJS_VERSION:
        raise ImportError_(f"--npm-prefix {prefix}: nsfwjs {versions.get('nsfwjs')}, this "
                           f"importer maps {NSFWJS_VERSION} (deploy/install_deps.sh pins it)")
    return versions


VALUE_BYTES = {"uint8": 1, "uint16": 2, "float16": 2, "float32": 4, "int32": 4}


def read_weights(model_json: Path) -> tuple[dict, dict]:
    """(the Keras model topology, {weight name: float32 array}) from a tfjs Layers model.json
    and its shards. Quantised weights are dequantised as tfjs's io.decodeWeights does:
    value = q * scale + min (uint8/uint16), computed in double and stored as float32."""
    import numpy as np  # noqa: PLC0415

    model = json.loads(model_json.read_text())
    if "modelTopology" not in model or "weightsManifest" not in model:
        raise ImportError_(f"{model_json}: not a tfjs Layers model "
                           "(no modelTopology/weightsManifest)")
    weights = {}
    for group in model["weightsManifest"]:
        data = b"".join((model_json.parent / p).read_bytes() for p in group["paths"])
        offset = 0
        for spec in group["weights"]:
            name, shape, dtype = spec["name"], spec["shape"], spec["dtype"]
            count = int(np.prod(shape)) if shape else 1
            quant = spec.get("quantization")
            stored = quant["dtype"] if quant else dtype
            if stored not in VALUE_BYTES:
                raise ImportError_(f"{model_json}: weight {name}: unsupported dtype {stored}")
            size = count * VALUE_BYTES[stored]
            raw = data[offset:offset + size]
            if len(raw) != size:
                raise ImportError_(f"{model_json}: weight {name}: shards end at byte {len(data)}, "
                                   f"it needs {offset + size}")
            offset += size
            if quant and stored in ("uint8", "uint16"):
                q = np.frombuffer(raw, dtype="<u1" if stored == "uint8" else "<u2")
                values = (q.astype(np.float64) * float(quant["scale"]) + float(quant["min"]))
            elif stored == "float16":
                values = np.frombuffer(raw, dtype="<f2")
            else:
                values = np.frombuffer(raw, dtype="<f4" if stored == "float32" else "<i4")
            if name in weights:
                raise ImportError_(f"{model_json}: weight {name} appears twice")
            weights[name] = values.astype(np.float32).reshape(shape)
        if offset != len(data):
            raise ImportError_(f"{model_json}: {len(data) - offset} bytes of the shards unused")
    return model["modelTopology"], weights


# ----------------------------------------------------------------------------- structure


def expected_layers() -> list[dict]:
    """The Keras MobileNetV2 (alpha 1.0) layer list up to the pooling, with the config fields
    the torch module below depends on: what model.json must say for the mapping to be right."""
    layers = []

    def add(name, cls, inbound, **config):
        layers.append({"name": name, "class_name": cls, "inbound": inbound, "config": config})
        return name

    pad = {"padding": [[0, 1], [0, 1]]}
    relu6 = {"max_value": 6, "negative_slope": 0, "threshold": 0}
    bn = {"epsilon": 1e-3, "axis": -1, "center": True, "scale": True}
    x = add("input_1", "InputLayer", [], batch_input_shape=[None, SIDE, SIDE, 3])
    x = add("Conv1_pad", "ZeroPadding2D", [x], **pad)
    x = add("Conv1", "Conv2D", [x], filters=32, kernel_size=[3, 3], strides=[2, 2],
            padding="valid", use_bias=False, activation="linear")
    x = add("bn_Conv1", "BatchNormalization", [x], **bn)
    x = add("Conv1_relu", "ReLU", [x], **relu6)
    channels, block = 32, 0
    for t, c, n, s in SETTINGS:
        for i in range(n):
            stride = s if i == 0 else 1
            p = "expanded_conv_" if block == 0 else f"block_{block}_"
            block_in = x
            if t != 1:
                x = add(p + "expand", "Conv2D", [x], filters=channels * t, kernel_size=[1, 1],
                        strides=[1, 1], padding="same", use_bias=False, activation="linear")
                x = add(p + "expand_BN", "BatchNormalization", [x], **bn)
                x = add(p + "expand_relu", "ReLU", [x], **relu6)
            if stride == 2:
                x = add(p + "pad", "ZeroPadding2D", [x], **pad)
            x = add(p + "depthwise", "DepthwiseConv2D", [x], kernel_size=[3, 3],
                    strides=[stride, stride], padding="valid" if stride == 2 else "same",
                    depth_multiplier=1, use_bias=False, activation="linear")
            x = add(p + "depthwise_BN", "BatchNormalization", [x], **bn)
            x = add(p + "depthwise_relu", "ReLU", [x], **relu6)
            x = add(p + "project", "Conv2D", [x], filters=c, kernel_size=[1, 1], strides=[1, 1],
                    padding="same", use_bias=False, activation="linear")
            x = add(p + "project_BN", "BatchNormalization", [x], **bn)
            if stride == 1 and channels == c:
                x = add(p + "add", "Add", [block_in, x])
            channels, block = c, block + 1
    x = add("Conv_1", "Conv2D", [x], filters=DIM, kernel_size=[1, 1], strides=[1, 1],
            padding="valid", use_bias=False, activation="linear")
    x = add("Conv_1_bn", "BatchNormalization", [x], **bn)
    x = add("out_relu", "ReLU", [x], **relu6)
    x = add("average_pooling2d_1", "AveragePooling2D", [x], pool_size=[7, 7], strides=[7, 7],
            padding="valid")
    add(ENDPOINT, "Flatten", [x])
    return layers


def check_structure(topology: dict) -> list[dict]:
    """Every layer of expected_layers() is in model.json, in order, with the same class, the
    same inputs and the same config values; names the first layer and field that differ."""
    try:
        layers = topology["model_config"]["config"]["layers"]
    except (KeyError, TypeError) as error:
        raise ImportError_(f"model.json: modelTopology.model_config.config.layers: {error}")
    expected = expected_layers()
    if len(layers) < len(expected):
        raise ImportError_(f"model.json: {len(layers)} layers, MobileNetV2 up to {ENDPOINT} "
                           f"has {len(expected)}")
    for got, want in zip(layers, expected):
        where = f"model.json: layer {got.get('name')!r}"
        if got.get("name") != want["name"] or got.get("class_name") != want["class_name"]:
            raise ImportError_(f"{where} ({got.get('class_name')}): expected {want['name']!r} "
                               f"({want['class_name']}) here")
        inbound = [node[0] for nodes in got.get("inbound_nodes", []) for node in nodes]
        if inbound != want["inbound"]:
            raise ImportError_(f"{where}: inputs {inbound}, expected {want['inbound']}")
        config = got.get("config", {})
        for field, value in want["config"].items():
            have = config.get(field)
            if field == "epsilon" and isinstance(have, (int, float)):
                ok = abs(have - value) < 1e-9
            else:
                ok = have == value
            if not ok:
                raise ImportError_(f"{where}: config.{field} is {have!r}, the torch module "
                                   f"assumes {value!r}")
    return expected


# ----------------------------------------------------------------------------- torch model


def make_model(deliberate_error: str | None = None):
    """MobileNetV2 features as Keras builds them: stride-2 3x3 convolutions after a
    bottom/right zero pad, ReLU6, BatchNorm eps 1e-3, residual adds where stride is 1 and the
    width is kept; 7 x 7 average pooling and flatten (1280-d at 224 x 224). Module names are
    the Keras layer names (with '_' for '/')."""
    torch = _torch()
    nn = torch.nn
    F = torch.nn.functional
    symmetric = deliberate_error == "symmetric-padding"

    class Stage(nn.Module):
        """conv (optionally after a (0, 1, 0, 1) pad), BatchNorm, optional ReLU6."""

        def __init__(self, cin, cout, kernel, stride, groups, relu):
            super().__init__()
            self.pad = stride == 2 and not symmetric
            padding = 0 if self.pad else kernel // 2
            self.conv = nn.Conv2d(cin, cout, kernel, stride, padding, groups=groups, bias=False)
            self.bn = nn.BatchNorm2d(cout, eps=1e-3)
            self.relu = relu

        def forward(self, x):
            if self.pad:
                x = F.pad(x, (0, 1, 0, 1))
            x = self.bn(self.conv(x))
            return F.relu6(x) if self.relu else x

    class Block(nn.Module):
        def __init__(self, cin, cout, t, stride):
            super().__init__()
            hidden = cin * t
            self.expand = Stage(cin, hidden, 1, 1, 1, True) if t != 1 else None
            self.depthwise = Stage(hidden, hidden, 3, stride, hidden, True)
            self.project = Stage(hidden, cout, 1, 1, 1, False)
            self.residual = stride == 1 and cin == cout

        def forward(self, x):
            y = self.expand(x) if self.expand is not None else x
            y = self.project(self.depthwise(y))
            return x + y if self.residual else y

    class MobileNetV2Features(nn.Module):
        def __init__(self):
            super().__init__()
            self.stem = Stage(3, 32, 3, 2, 1, True)
            blocks, channels = [], 32
            for t, c, n, s in SETTINGS:
                for i in range(n):
                    blocks.append(Block(channels, c, t, s if i == 0 else 1))
                    channels = c
            self.blocks = nn.Sequential(*blocks)
            self.head = Stage(channels, DIM, 1, 1, 1, True)

        def forward(self, x):
            x = self.head(self.blocks(self.stem(x)))
            return torch.flatten(F.avg_pool2d(x, 7, 7), 1)

    return MobileNetV2Features()


def stage_names(model) -> list[tuple[object, str, str, str]]:
    """(stage, kind, Keras conv layer, Keras BN layer) of every Stage, in order."""
    pairs = [(model.stem, "conv", "Conv1", "bn_Conv1")]
    for b, block in enumerate(model.blocks):
        p = "expanded_conv_" if b == 0 else f"block_{b}_"
        if block.expand is not None:
            pairs.append((block.expand, "conv", p + "expand", p + "expand_BN"))
        pairs.append((block.depthwise, "depthwise", p + "depthwise", p + "depthwise_BN"))
        pairs.append((block.project, "conv", p + "project", p + "project_BN"))
    pairs.append((model.head, "conv", "Conv_1", "Conv_1_bn"))
    return pairs


def load_weights(model, weights: dict, deliberate_error: str | None = None) -> int:
    """Copies the Keras weights into the torch module; returns how many weights were used.
    Every weight up to the pooling is used exactly once (the head's dense_* are not)."""
    import numpy as np  # noqa: PLC0415

    torch = _torch()
    used = set()

    def take(name, shape):
        if name not in weights:
            raise ImportError_(f"model.json: weight {name} missing")
        value = weights[name]
        if list(value.shape) != list(shape):
            raise ImportError_(f"model.json: weight {name} has shape {list(value.shape)}, "
                               f"expected {list(shape)}")
        used.add(name)
        return value

    for stage, kind, conv, bn in stage_names(model):
        w = stage.conv.weight
        cout, cin_g, kh, kw = w.shape
        if kind == "depthwise":
            # Keras H x W x in x multiplier (1) -> torch in x 1 x H x W
            kernel = take(f"{conv}/depthwise_kernel", [kh, kw, cout, 1])
            torch_kernel = np.transpose(kernel, (2, 3, 0, 1))
            if deliberate_error == "transpose-depthwise":
                torch_kernel = np.transpose(torch_kernel, (0, 1, 3, 2))
        else:
            # Keras H x W x in x out -> torch out x in x H x W
            kernel = take(f"{conv}/kernel", [kh, kw, cin_g, cout])
            torch_kernel = np.transpose(kernel, (3, 2, 0, 1))
        with torch.no_grad():
            w.copy_(torch.from_numpy(np.ascontiguousarray(torch_kernel)))
            stage.bn.weight.copy_(torch.from_numpy(take(f"{bn}/gamma", [cout])))
            stage.bn.bias.copy_(torch.from_numpy(take(f"{bn}/beta", [cout])))
            stage.bn.running_mean.copy_(torch.from_numpy(take(f"{bn}/moving_mean", [cout])))
            stage.bn.running_var.copy_(torch.from_numpy(take(f"{bn}/moving_variance", [cout])))
    rest = sorted(n for n in weights if n not in used and not n.startswith("dense_"))
    if rest:
        raise ImportError_(f"model.json: weights not mapped to the torch module: {rest[:5]}")
    return len(used)


# ----------------------------------------------------------------------------- checks


def synthetic_images(count: int, seed: int):
    """`count` fixed 224 x 224 RGB uint8 images (N x 224 x 224 x 3) with the statistics of
    pictures rather than of noise: smooth colour fields, shapes on them, gradients, a little
    noise; image 3 (mod 4) is plain uniform noise."""
    import numpy as np  # noqa: PLC0415

    torch = _torch()
    rng = np.random.default_rng(seed)
    images = []
    yy, xx = np.mgrid[0:SIDE, 0:SIDE] / (SIDE - 1)
    for i in range(count):
        if i % 4 == 3:
            images.append(rng.integers(0, 256, (SIDE, SIDE, 3), dtype=np.uint8))
            continue
        coarse = torch.from_numpy(rng.random((1, 3, 2 + i % 5, 2 + i % 5)).astype(np.float32))
        field = torch.nn.functional.interpolate(coarse, size=(SIDE, SIDE), mode="bicubic",
                                                align_corners=True)[0].permute(1, 2, 0).numpy()
        image = 0.6 * field + 0.4 * np.stack([xx, yy, 1 - xx], axis=2) * rng.random(3)
        for _ in range(2 + i % 4):  # discs and squares of one colour each
            cx, cy = rng.random(2)
            if rng.random() < 0.5:
                mask = (xx - cx) ** 2 + (yy - cy) ** 2 < (0.05 + 0.25 * rng.random()) ** 2
            else:
                mask = (abs(xx - cx) < 0.15) & (abs(yy - cy) < 0.15)
            image[mask] = rng.random(3)
        image = image + rng.normal(0, 0.02, image.shape)
        images.append(np.clip(image * 255 + 0.5, 0, 255).astype(np.uint8))
    return np.stack(images)


def read_images(folder: str):
    """The .png/.jpg files of `folder` (natural order), each 224 x 224 RGB."""
    import numpy as np  # noqa: PLC0415
    import torchvision.io  # noqa: PLC0415

    files = sorted(p for p in Path(folder).iterdir()
                   if p.suffix.lower() in (".png", ".jpg", ".jpeg"))
    if not files:
        raise ImportError_(f"--images {folder}: no .png/.jpg files")
    images = []
    for path in files:
        image = torchvision.io.read_image(str(path), torchvision.io.ImageReadMode.RGB)
        if tuple(image.shape[1:]) != (SIDE, SIDE):
            raise ImportError_(f"--images {path}: {image.shape[2]} x {image.shape[1]}, the "
                               f"reference needs {SIDE} x {SIDE} (no resize on either side)")
        images.append(image.permute(1, 2, 0).numpy())
    return np.stack(images)


def torch_features(model, images):
    """torch's features of N x 224 x 224 x 3 uint8 images, preprocessed as nsfwjs does."""
    torch = _torch()
    x = torch.from_numpy(images).permute(0, 3, 1, 2).float() / 255.0
    with torch.no_grad():
        return model(x).numpy()


def reference_features(node: str, prefix: str, images, tmp: Path):
    """nsfwjs's own features (tfjs CPU backend) of the same images."""
    import numpy as np  # noqa: PLC0415

    raw, out = tmp / "images.u8", tmp / "reference.f32"
    raw.write_bytes(np.ascontiguousarray(images).tobytes())
    run = subprocess.run([node, str(HERE / "nsfwjs_reference.cjs"), prefix, "features", str(raw),
                          str(len(images)), ENDPOINT, str(out)], capture_output=True, text=True)
    if run.returncode != 0:
        raise ImportError_(f"reference forward pass (node): {run.stderr.strip()}")
    info = json.loads(run.stdout.strip().splitlines()[-1])
    return np.fromfile(out, dtype="<f4").reshape(len(images), -1), info


def relative_errors(got, ref):
    import numpy as np  # noqa: PLC0415

    return np.linalg.norm(got - ref, axis=1) / np.maximum(np.linalg.norm(ref, axis=1), 1e-12)


def uvd_parity(uvd: str, out: Path, model, images, tmp: Path) -> dict:
    """`uvd embed --encoder torchscript:OUT` on the images as PNG files against torch on
    `uvd preprocess`'s inputs of the same files; and those inputs against RGB / 255."""
    import numpy as np  # noqa: PLC0415
    import torchvision.io  # noqa: PLC0415

    torch = _torch()
    frames = tmp / "frames"
    frames.mkdir()
    for i, image in enumerate(images):
        torchvision.io.write_png(torch.from_numpy(image).permute(2, 0, 1).contiguous(),
                                 str(frames / f"{i:04d}.png"))
    prep, emb = tmp / "inputs.npy", tmp / "uvd.npy"
    for cmd in ([uvd, "preprocess", "--preset", json.dumps(preset()), "--frames", str(frames),
                 "--out", str(prep)],
                [uvd, "embed", "--encoder", f"torchscript:{out}", "--frames", str(frames), "--out",
                 str(emb)]):
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            raise ImportError_(f"uvd {cmd[1]}: {run.stderr.strip()}")
    inputs = np.load(prep)
    nsfwjs_inputs = images.transpose(0, 3, 1, 2).astype(np.float32) / np.float32(255.0)
    with torch.no_grad():
        ref = model(torch.from_numpy(inputs)).numpy()
    ours = np.load(emb)
    if ours.shape != ref.shape:
        raise ImportError_(f"parity: uvd embed gave {ours.shape}, torch {ref.shape}")
    return {"max_rel_err": float(relative_errors(ours, ref).max()),
            "max_abs_diff": float(np.abs(ours - ref).max()),
            "preprocess_max_abs_diff_vs_rgb_div_255": float(np.abs(inputs - nsfwjs_inputs).max())}


# ----------------------------------------------------------------------------- export


def export(model, out: Path) -> None:
    torch = _torch()
    out.parent.mkdir(parents=True, exist_ok=True)
    model.eval()
    with torch.no_grad():
        torch.jit.trace(model, torch.rand(2, 3, SIDE, SIDE)).save(str(out))
        reloaded = torch.jit.load(str(out))
        check = torch.rand(3, 3, SIDE, SIDE)
        err = float((reloaded(check) - model(check)).abs().max())
    if err > 1e-5:
        raise ImportError_(f"export: reloaded TorchScript differs from the model by {err}")
    sidecar = {"preset": preset(), "input_size": SIDE, "output": "embedding", "dim": DIM,
               "architecture": f"MobileNetV2 1.0 (nsfwjs {NSFWJS_VERSION}), {ENDPOINT}: 7x7 "
                               "average pooling of out_relu"}
    out.with_suffix(".json").write_text(json.dumps(sidecar, indent=2) + "\n")


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__[__doc__.index("Examples:"):])
    p.add_argument("--out", required=True, help="model file (.pt); sidecar and card beside it")
    p.add_argument("--uvd", required=True, help="the uvd program (preprocess, embed)")
    p.add_argument("--npm-prefix", default=DEFAULT_PREFIX,
                   help="where install_deps.sh put nsfwjs and @tensorflow/tfjs "
                        "(default $UVD_NPM_PREFIX or /opt/uvd-npm)")
    p.add_argument("--node", default="node", help="the Node.js program")
    p.add_argument("--tfjs-model", help="read this model.json and its shards instead of the "
                                        "package's (the reference pass still uses the package)")
    p.add_argument("--images", help="also check on these 224 x 224 .png/.jpg frames")
    p.add_argument("--synthetic", type=int, default=6, help="seeded synthetic check images")
    p.add_argument("--seed", type=int, default=0, help="seed of the synthetic images")
    p.add_argument("--max-ref-err", type=float, default=1e-3,
                   help="fail if torch differs from the tfjs reference by more (relative L2)")
    p.add_argument("--max-rel-err", type=float, default=1e-4,
                   help="fail if uvd's embedding differs from torch's by more (relative L2)")
    p.add_argument("--threads", type=int, default=min(2, os.cpu_count() or 1))
    p.add_argument("--deliberate-error", choices=DELIBERATE_ERRORS,
                   help="for the test: map the weights wrong on purpose (the depthwise kernels "
                        "transposed, or torchvision's symmetric padding); the reference check "
                        "must then fail")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    if args.synthetic < 0 or (args.synthetic == 0 and not args.images):
        p.error("--synthetic: >= 1 unless --images gives the check images")
    if not Path(args.out).suffix == ".pt":
        p.error("--out: a .pt file (the sidecar is OUT with .json)")
    return args


def main(argv=None) -> int:
    import numpy as np  # noqa: PLC0415

    args = parse_args(sys.argv[1:] if argv is None else argv)
    torch = _torch()
    torch.set_num_threads(max(1, args.threads))
    began = time.time()
    out = Path(args.out)

    def say(text):
        if not args.quiet:
            print(text, file=sys.stderr, flush=True)

    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        if args.tfjs_model:
            model_json, versions = Path(args.tfjs_model), {}
            if not model_json.is_file():
                raise ImportError_(f"--tfjs-model {model_json}: no such file")
        else:
            versions = unpack_package(args.node, args.npm_prefix, tmp / "tfjs")
            model_json = tmp / "tfjs" / "model.json"
        topology, weights = read_weights(model_json)
        check_structure(topology)
        model = make_model(args.deliberate_error)
        used = load_weights(model, weights, args.deliberate_error)
        model.eval()
        params = sum(int(np.prod(v.shape)) for n, v in weights.items() if not n.startswith("dense_")
                     and not n.endswith(("moving_mean", "moving_variance")))
        say(f"mapped {used} weights ({params:,} parameters up to {ENDPOINT}) from "
            f"{model_json.name}")
        export(model, out)

        images = synthetic_images(args.synthetic, args.seed) if args.synthetic else None
        if args.images:
            extra = read_images(args.images)
            images = extra if images is None else np.concatenate([images, extra])
        say(f"reference forward pass (nsfwjs on tfjs, node) on {len(images)} images ...")
        ref, info = reference_features(args.node, args.npm_prefix, images, tmp)
        mine = torch_features(model, images)
        ref_rel = float(relative_errors(mine, ref).max())
        ref_abs = float(np.abs(mine - ref).max())
        parity = uvd_parity(args.uvd, out, model, images, tmp)
        shards = {p.name: sha256(p) for p in sorted(model_json.parent.glob("*.bin"))}

    ref_versions = info.get("versions", {})
    card = {
        "command": " ".join([Path(sys.argv[0]).name] + (sys.argv[1:] if argv is None else argv)),
        "network": "MobileNetV2 1.0 (Keras applications), nsfwjs's MobileNetV2 model: fine-tuned "
                   "from ImageNet to classify images as drawing/hentai/neutral/porn/sexy",
        "output": f"{ENDPOINT}: 7x7 average pooling of out_relu, {DIM}-d; the dense head dropped",
        "preprocessing": "RGB / 255 (nsfwjs infer()); 224 x 224 (uvd squashes other sizes)",
        "source": {"npm_prefix": None if args.tfjs_model else args.npm_prefix,
                   "model_json": str(args.tfjs_model) if args.tfjs_model else
                   "node_modules/nsfwjs/dist/models/mobilenet_v2/model.min.js",
                   "versions": versions or info.get("versions"),
                   "shards_sha256": shards},
        "weights_mapped": used, "parameters": params,
        "quantization": "uint8 per tensor, value = q * scale + min (tfjs io.decodeWeights)",
        "reference": {"what": f"nsfwjs.load('MobileNetV2') + infer(image, '{ENDPOINT}') on "
                              f"@tensorflow/tfjs {ref_versions.get('@tensorflow/tfjs')} "
                              f"({info.get('backend')} backend, node {ref_versions.get('node')})",
                      "images": int(len(images)), "synthetic": args.synthetic, "seed": args.seed,
                      "extra_images": args.images, "max_rel_err": ref_rel, "max_abs_diff": ref_abs,
                      "max_abs_value": float(np.abs(ref).max())},
        "parity_uvd_embed_vs_torch": parity,
        "torch": torch.__version__,
        "model_sha256": sha256(out),
        "seconds": round(time.time() - began, 1),
    }
    if args.deliberate_error:
        card["deliberate_error"] = args.deliberate_error
    out.with_suffix(".card.json").write_text(json.dumps(card, indent=2) + "\n")

    print(f"reference (nsfwjs on tfjs) vs torch: max relative error {ref_rel:.2e}, max abs diff "
          f"{ref_abs:.2e} (|ref| <= {card['reference']['max_abs_value']:.3g}), "
          f"{len(images)} images")
    print(f"parity uvd embed vs torch: max relative error {parity['max_rel_err']:.2e}; uvd's "
          f"inputs vs RGB/255: max abs diff {parity['preprocess_max_abs_diff_vs_rgb_div_255']:.2e}")
    failure = None
    if ref_rel > args.max_ref_err:
        failure = (f"reference: torch differs from nsfwjs on tfjs by a relative error of "
                   f"{ref_rel:.2e} > --max-ref-err {args.max_ref_err}: the weights or the layers "
                   f"are mapped wrong")
    elif parity["max_rel_err"] > args.max_rel_err:
        failure = (f"parity: relative error {parity['max_rel_err']:.2e} > --max-rel-err "
                   f"{args.max_rel_err}")
    elif parity["preprocess_max_abs_diff_vs_rgb_div_255"] > 1e-6:
        failure = "parity: uvd's preprocessing of 224 x 224 images is not RGB / 255"
    if failure:
        for path in (out, out.with_suffix(".json"), out.with_suffix(".card.json")):
            path.unlink(missing_ok=True)
        raise ImportError_(f"{failure} (removed {out} and its sidecar and card)")
    print(f"wrote {out} (+ .json sidecar, .card.json)")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except ImportError_ as error:
        print(f"import_mobilenet: {error}", file=sys.stderr)
        sys.exit(2)
