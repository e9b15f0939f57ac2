#!/usr/bin/python3
"""Trains a small convolutional encoder with the VIP objective on unlabeled video clips and
exports it for uvd's `torchscript:` encoder (model, JSON sidecar, model card, loss curve).

VIP (Ma et al. 2022, value-implicit pre-training; facebookresearch/vip): the value of reaching
goal g from s is V(s; g) = -||phi(s) - phi(g)||. Per sample, one clip, a window start < end,
s0 in [start, end), s1 = s0 + 1, reward r = -1 (0 when s0 is the window's end), gamma 0.98:

  loss = (1 - gamma) * -V(o_start; o_end) + log mean exp(-(r + gamma V(s1; g) - V(s0; g)))

plus the same second term with s0, s1 taken from other samples of the batch (--negatives, as
VIP's num_negatives). The same random shift is applied to every frame of a sample (VIP's
augmentation: one random crop per sample). `--objective tcn` is R3M's time-contrastive loss
instead: for three frames t0 < t1 < t2 of one clip, phi(t1) must be nearer phi(t0) than
phi(t2) is, and nearer than frames of other clips (InfoNCE on negative distances).

The clips are dataset folders of `uvd-sim generate --clips` (or any folders of episode
folders with frames/ and an index.json): no labels, no subtask boundaries, no object state are
read, only the frames. The network inputs are made by uvd itself (`uvd preprocess` with the
preset the sidecar names), so training and serving see the same numbers.

Examples:
  uvd-sim generate --clips --seeds 480 --seed 7000000 --out clips
  train_progress_encoder.py --clips clips --uvd build/bin/uvd --out models/kitchen-vip.pt
  uvd embed --encoder torchscript:models/kitchen-vip.pt --frames demo/frames --out demo.npy
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path


class TrainError(Exception):
    """A user-facing failure: printed without a stack trace, exit code 2."""


def _torch():
    import torch  # noqa: PLC0415  (lazily, so --help works without torch)

    return torch


def preset_for(input_size: int) -> dict:
    """The preprocessing: frames squashed to input_size^2, /255, ImageNet mean/std."""
    return {"base": "vip", "resize": "squash", "input_size": input_size}


# ----------------------------------------------------------------------------- data


def list_clips(folders: list[str]) -> list[Path]:
    clips = []
    for folder in folders:
        index = Path(folder) / "index.json"
        if not index.is_file():
            raise TrainError(f"--clips {folder}: no index.json (a dataset of `uvd-sim generate`)")
        for entry in json.loads(index.read_text()):
            frames = Path(folder) / entry["folder"] / "frames"
            if not frames.is_dir():
                raise TrainError(f"--clips {folder}: {entry['folder']} has no frames/ folder")
            clips.append(frames)
    if not clips:
        raise TrainError("--clips: no clips")
    return clips


def load_inputs(clips: list[Path], uvd: str, input_size: int, cache: Path, workers: int,
                quiet: bool):
    """Network inputs of every clip (T x 3 x S x S float32), made by `uvd preprocess` (cached,
    `workers` at a time)."""
    from concurrent.futures import ThreadPoolExecutor  # noqa: PLC0415

    import numpy as np  # noqa: PLC0415

    cache.mkdir(parents=True, exist_ok=True)
    preset = json.dumps(preset_for(input_size))

    def one(item):
        i, frames = item
        path = cache / f"{i:05d}_{frames.parent.name}_{input_size}.npy"
        if not path.is_file():
            tmp = path.with_suffix(".tmp.npy")
            run = subprocess.run([uvd, "preprocess", "--preset", preset, "--frames", str(frames),
                                  "--out", str(tmp)], capture_output=True, text=True)
            if run.returncode != 0:
                raise TrainError(f"uvd preprocess {frames}: {run.stderr.strip()}")
            tmp.rename(path)
        return np.load(path)

    arrays = []
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        for array in pool.map(one, enumerate(clips)):
            arrays.append(array)
            if not quiet:
                print(f"\rinputs {len(arrays)}/{len(clips)}", end="", file=sys.stderr, flush=True)
    if not quiet:
        print(file=sys.stderr)
    too_short = [str(c) for c, a in zip(clips, arrays) if a.shape[0] < 3]
    if too_short:
        raise TrainError(f"--clips: clips need at least 3 frames: {too_short[:3]}")
    return arrays


# ----------------------------------------------------------------------------- model


CHANNELS = (16, 32, 64, 64)


def make_encoder(dim: int, input_size: int):
    """Four stride-2 3x3 convolutions (CHANNELS), then two linear layers (256, dim). Small on
    purpose: a training step at batch 32 (128 images of 64 x 64) costs ~0.1 s on two cores."""
    torch = _torch()
    nn = torch.nn
    layers, channels = [], 3
    for width in CHANNELS:
        layers += [nn.Conv2d(channels, width, 3, stride=2, padding=1), nn.ReLU()]
        channels = width
    side = input_size // 16
    return nn.Sequential(*layers, nn.Flatten(), nn.Linear(channels * side * side, 256), nn.ReLU(),
                         nn.Linear(256, dim))


def random_shift(x, pad: int, rng: random.Random):
    """One random translation by up to `pad` pixels (edge-replicated) for the whole batch `x`."""
    torch = _torch()
    if pad == 0:
        return x
    size = x.shape[-1]
    padded = torch.nn.functional.pad(x, (pad, pad, pad, pad), mode="replicate")
    dx, dy = rng.randint(0, 2 * pad), rng.randint(0, 2 * pad)
    return padded[..., dy:dy + size, dx:dx + size]


def sample_vip(arrays, batch: int, max_window: int, pad: int, rng: random.Random):
    """Frames (start, end, s0, s1) for `batch` samples and the rewards, as 4B x 3 x S x S."""
    torch = _torch()
    starts, ends, s0s, s1s, rewards = [], [], [], [], []
    for _ in range(batch):
        clip = arrays[rng.randrange(len(arrays))]
        length = clip.shape[0]
        window = length - 1 if max_window <= 0 else min(max_window, length - 1)
        start = rng.randrange(0, length - 1)
        end = rng.randint(start + 1, min(length - 1, start + window))
        s0 = rng.randint(start, end - 1)
        s1 = min(s0 + 1, end)
        frames = torch.from_numpy(clip[[start, end, s0, s1]])
        frames = random_shift(frames, pad, rng)
        starts.append(frames[0]), ends.append(frames[1]), s0s.append(frames[2])
        s1s.append(frames[3])
        rewards.append(0.0 if s0 == end else -1.0)
    images = torch.stack(starts + ends + s0s + s1s)
    return images, torch.tensor(rewards)


def vip_loss(encoder, images, rewards, gamma: float, negatives: int, rng: random.Random):
    torch = _torch()
    e = encoder(images)
    b = rewards.shape[0]
    e_start, e_goal, e_s0, e_s1 = e[:b], e[b:2 * b], e[2 * b:3 * b], e[3 * b:]

    def value(x, g):
        return -torch.linalg.norm(x - g, dim=-1)

    def log_mean_exp(x):  # VIP's log(eps + mean(exp(x))), without overflow for large x
        return torch.logsumexp(x, dim=0) - math.log(x.shape[0])

    v_start = value(e_start, e_goal)
    v_s0 = value(e_s0, e_goal)
    v_s1 = value(e_s1, e_goal)
    loss = (1 - gamma) * -v_start.mean() + log_mean_exp(-(rewards + gamma * v_s1 - v_s0))
    for _ in range(negatives):
        perm = torch.tensor(rng.sample(range(b), b))
        v_neg0 = value(e_s0[perm], e_goal)
        v_neg1 = value(e_s1[perm], e_goal)
        loss = loss + log_mean_exp(-(-1.0 + gamma * v_neg1 - v_neg0))
    return loss


def sample_tcn(arrays, batch: int, max_window: int, pad: int, rng: random.Random):
    """Frames t0 < t1 < t2 of one clip per sample, as 3B x 3 x S x S."""
    torch = _torch()
    groups = [[], [], []]
    for _ in range(batch):
        clip = arrays[rng.randrange(len(arrays))]
        length = clip.shape[0]
        window = length - 1 if max_window <= 0 else min(max_window, length - 1)
        t0 = rng.randrange(0, length - 2)
        t2 = rng.randint(t0 + 2, min(length - 1, t0 + max(window, 2)))
        t1 = rng.randint(t0 + 1, t2 - 1)
        frames = random_shift(torch.from_numpy(clip[[t0, t1, t2]]), pad, rng)
        for g in range(3):
            groups[g].append(frames[g])
    return torch.stack(groups[0] + groups[1] + groups[2]), None


def tcn_loss(encoder, images, _rewards, _gamma, _negatives, _rng):
    """R3M's time-contrastive term: t1 nearer t0 than t2 and than other clips' t1."""
    torch = _torch()
    e = encoder(images)
    b = e.shape[0] // 3
    e0, e1, e2 = e[:b], e[b:2 * b], e[2 * b:]
    near = -torch.linalg.norm(e0 - e1, dim=-1)
    far = -torch.linalg.norm(e0 - e2, dim=-1)
    shifted = -torch.linalg.norm(e0 - e1.roll(1, 0), dim=-1)
    logits = torch.stack([near, far, shifted], dim=1)
    return torch.nn.functional.cross_entropy(logits, torch.zeros(b, dtype=torch.long))


# ----------------------------------------------------------------------------- evaluation


def embed(encoder, x, batch: int = 256):
    torch = _torch()
    with torch.no_grad():
        return torch.cat([encoder(torch.from_numpy(x[i:i + batch]))
                          for i in range(0, x.shape[0], batch)])


def goal_concordance(encoder, arrays) -> float:
    """Over clips, the fraction of frame pairs i < j whose distance to the clip's last frame
    falls (d_j < d_i): 1 means the distance to the goal falls all along every clip."""
    torch = _torch()
    falls = pairs = 0
    for clip in arrays:
        e = embed(encoder, clip)
        d = torch.linalg.norm(e[:-1] - e[-1], dim=-1)
        diff = d.unsqueeze(0) - d.unsqueeze(1)  # [i, j] = d_j - d_i
        upper = torch.triu(torch.ones_like(diff, dtype=torch.bool), diagonal=1)
        falls += int((diff[upper] < 0).sum())
        pairs += int(upper.sum())
    return falls / max(pairs, 1)


# ----------------------------------------------------------------------------- outputs


def draw_loss_curve(losses: list[float], path: Path, title: str):
    """A plain line plot of the loss (PIL; no plotting library in Debian's default set)."""
    from PIL import Image, ImageDraw  # noqa: PLC0415

    width, height, margin = 640, 360, 48
    image = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(image)
    window = max(1, len(losses) // 100)
    smooth = [sum(losses[max(0, i - window + 1):i + 1]) / len(losses[max(0, i - window + 1):i + 1])
              for i in range(len(losses))]
    lo, hi = min(smooth), max(smooth)
    if hi - lo < 1e-9:
        hi = lo + 1.0
    x0, y0, x1, y1 = margin, margin // 2, width - margin // 2, height - margin
    draw.rectangle([x0, y0, x1, y1], outline="black")
    n = max(1, len(smooth) - 1)
    points = [(x0 + (x1 - x0) * i / n, y1 - (y1 - y0) * (v - lo) / (hi - lo))
              for i, v in enumerate(smooth)]
    if len(points) > 1:
        draw.line(points, fill=(31, 119, 180), width=2)
    draw.text((x0, 4), title, fill="black")
    draw.text((4, y0), f"{hi:.3g}", fill="black")
    draw.text((4, y1 - 10), f"{lo:.3g}", fill="black")
    draw.text((x0, y1 + 6), "0", fill="black")
    draw.text((x1 - 40, y1 + 6), f"{len(losses)} steps", fill="black")
    image.save(path)


def write_sidecar(path: Path, input_size: int, dim: int, objective: str):
    sidecar = {"preset": preset_for(input_size), "input_size": input_size, "output": "embedding",
               "dim": dim, "architecture": f"conv4x{CHANNELS}+fc256+fc{dim}, {objective}"}
    path.with_suffix(".json").write_text(json.dumps(sidecar, indent=2) + "\n")


def save_torchscript(encoder, path: Path, input_size: int, dim: int, objective: str):
    """The model as TorchScript (traced on a batch of two) and its sidecar: the final export and
    the intermediate checkpoints to look at while training goes on."""
    torch = _torch()
    path.parent.mkdir(parents=True, exist_ok=True)
    encoder.eval()
    with torch.no_grad():
        torch.jit.trace(encoder, torch.rand(2, 3, input_size, input_size)).save(str(path))
    write_sidecar(path, input_size, dim, objective)


def export(encoder, out: Path, input_size: int, dim: int, objective: str):
    """The final model (save_torchscript), reloaded and checked against the eager model on a
    batch of three."""
    torch = _torch()
    save_torchscript(encoder, out, input_size, dim, objective)
    reloaded = torch.jit.load(str(out))
    check = torch.rand(3, 3, input_size, input_size)
    with torch.no_grad():
        err = float((reloaded(check) - encoder(check)).abs().max())
    if err > 1e-5:
        raise TrainError(f"export: reloaded TorchScript differs from the model by {err}")


def parity(encoder, out: Path, clip_frames: Path, inputs, uvd: str) -> float:
    """Largest relative L2 error between `uvd embed --encoder torchscript:OUT` and torch."""
    import numpy as np  # noqa: PLC0415

    with tempfile.TemporaryDirectory() as tmp:
        got = Path(tmp) / "e.npy"
        run = subprocess.run([uvd, "embed", "--encoder", f"torchscript:{out}", "--frames",
                              str(clip_frames), "--out", str(got)], capture_output=True, text=True)
        if run.returncode != 0:
            raise TrainError(f"uvd embed: {run.stderr.strip()}")
        ours = np.load(got)
    ref = embed(encoder, inputs).numpy()
    if ours.shape != ref.shape:
        raise TrainError(f"parity: uvd embed gave {ours.shape}, torch {ref.shape}")
    rel = np.linalg.norm(ours - ref, axis=1) / np.maximum(np.linalg.norm(ref, axis=1), 1e-12)
    return float(rel.max())


# ----------------------------------------------------------------------------- main


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__[__doc__.index("Examples:"):])
    p.add_argument("--clips", nargs="+", required=True, help="dataset folders of clips")
    p.add_argument("--uvd", required=True, help="the uvd program (preprocess, embed)")
    p.add_argument("--out", required=True, help="model file (.pt); sidecar, card, curve beside")
    p.add_argument("--objective", choices=["vip", "tcn"], default="vip")
    p.add_argument("--steps", type=int, default=10000)
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--lr", type=float, default=1e-4)
    p.add_argument("--gamma", type=float, default=0.98, help="VIP discount")
    p.add_argument("--negatives", type=int, default=3, help="VIP negative rounds per batch")
    p.add_argument("--max-window", type=int, default=0,
                   help="longest window end - start in frames (0 = the whole clip)")
    p.add_argument("--shift", type=int, default=4, help="random shift augmentation (pixels)")
    p.add_argument("--dim", type=int, default=128)
    p.add_argument("--input-size", type=int, default=64, help="network input side (16k)")
    p.add_argument("--held-out", type=float, default=0.1,
                   help="fraction of clips kept for the concordance check")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    p.add_argument("--cache", help="folder for the network inputs (default OUT.inputs)")
    p.add_argument("--max-rel-err", type=float, default=1e-4,
                   help="fail if uvd's embedding differs from torch's by more")
    p.add_argument("--min-gain", type=float, default=None,
                   help="fail unless held-out concordance beats the untrained network by this")
    p.add_argument("--checkpoint-every", type=int, default=0,
                   help="also export the model every N steps to OUT.steps/N.pt (0 = never)")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    if args.input_size % 16 or args.input_size < 16:
        p.error("--input-size: a multiple of 16")
    if args.steps < 0 or args.batch_size < 2:
        p.error("--steps >= 0 and --batch-size >= 2")
    if not 0 < args.held_out < 1:
        p.error("--held-out: in (0, 1)")
    return args


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    torch = _torch()
    torch.set_num_threads(max(1, args.threads))
    torch.manual_seed(args.seed)
    rng = random.Random(args.seed)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    began = time.time()

    clips = list_clips(args.clips)
    inputs = load_inputs(clips, args.uvd, args.input_size,
                         Path(args.cache) if args.cache else out.with_suffix(".inputs"), args.threads,
                         args.quiet)
    order = list(range(len(clips)))
    random.Random(args.seed + 1).shuffle(order)
    held = max(1, round(len(order) * args.held_out))
    held_ids, train_ids = sorted(order[:held]), sorted(order[held:])
    if not train_ids:
        raise TrainError("--clips: too few clips to hold some out")
    train = [inputs[i] for i in train_ids]
    check = [inputs[i] for i in held_ids]

    encoder = make_encoder(args.dim, args.input_size)
    encoder.eval()
    untrained = goal_concordance(encoder, check)
    sample, loss_fn = (sample_vip, vip_loss) if args.objective == "vip" else (sample_tcn, tcn_loss)
    optimizer = torch.optim.Adam(encoder.parameters(), lr=args.lr)
    losses = []
    encoder.train()
    train_began = time.time()
    for step in range(1, args.steps + 1):
        images, rewards = sample(train, args.batch_size, args.max_window, args.shift, rng)
        loss = loss_fn(encoder, images, rewards, args.gamma, args.negatives, rng)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        losses.append(float(loss))
        if args.checkpoint_every and step % args.checkpoint_every == 0 and step < args.steps:
            save_torchscript(encoder, out.with_suffix(".steps") / f"{step}.pt", args.input_size,
                             args.dim, args.objective)
            encoder.train()
        if not args.quiet and (step % 20 == 0 or step == args.steps):
            rate = step / (time.time() - train_began)
            eta = (args.steps - step) / rate
            recent = sum(losses[-100:]) / len(losses[-100:])
            bar = "#" * int(30 * step / args.steps)
            print(f"\rtrain [{bar:<30}] {step}/{args.steps} loss {recent:.4f} "
                  f"{rate:.1f} steps/s eta {eta:.0f} s", end="", file=sys.stderr, flush=True)
    if not args.quiet and args.steps:
        print(file=sys.stderr)
    train_seconds = time.time() - train_began
    encoder.eval()
    trained = goal_concordance(encoder, check)

    card = {
        "command": " ".join([Path(sys.argv[0]).name] + (sys.argv[1:] if argv is None else argv)),
        "objective": args.objective, "seed": args.seed, "steps": args.steps,
        "batch_size": args.batch_size, "lr": args.lr, "gamma": args.gamma,
        "negatives": args.negatives, "max_window": args.max_window, "shift": args.shift,
        "dim": args.dim, "input_size": args.input_size,
        "data": {"folders": args.clips, "clips": len(clips), "train_clips": len(train_ids),
                 "held_out_clips": len(held_ids),
                 "frames": int(sum(a.shape[0] for a in inputs))},
        "final_loss": (sum(losses[-100:]) / len(losses[-100:])) if losses else None,
        "held_out_goal_concordance": {"untrained": untrained, "trained": trained},
        "train_seconds": round(train_seconds, 1), "threads": args.threads,
        "torch": torch.__version__,
    }
    export(encoder, out, args.input_size, args.dim, args.objective)
    rel = parity(encoder, out, clips[held_ids[0]], inputs[held_ids[0]], args.uvd)
    card["parity_max_rel_err"] = rel
    card["total_seconds"] = round(time.time() - began, 1)
    out.with_suffix(".card.json").write_text(json.dumps(card, indent=2) + "\n")
    if losses:
        draw_loss_curve(losses, out.with_suffix(".loss.png"),
                        f"{args.objective} loss, {args.steps} steps x {args.batch_size}")
        out.with_suffix(".loss.csv").write_text(
            "step,loss\n" + "".join(f"{i + 1},{v:.6g}\n" for i, v in enumerate(losses)))

    print(f"trained {args.steps} steps x {args.batch_size} in {train_seconds:.1f} s on "
          f"{len(train_ids)} clips; final loss {card['final_loss']}")
    print(f"held-out goal concordance: untrained {untrained:.3f}, trained {trained:.3f} "
          f"({len(held_ids)} clips)")
    print(f"parity uvd embed vs torch: max relative error {rel:.2e}")
    print(f"wrote {out} (+ .json sidecar, .card.json, .loss.png)")
    if rel > args.max_rel_err:
        raise TrainError(f"parity: relative error {rel:.2e} > --max-rel-err {args.max_rel_err}")
    if args.min_gain is not None and trained - untrained < args.min_gain:
        raise TrainError(f"held-out goal concordance {trained:.3f} does not beat the untrained "
                         f"network's {untrained:.3f} by --min-gain {args.min_gain}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except TrainError as error:
        print(f"train_progress_encoder: {error}", file=sys.stderr)
        sys.exit(2)
