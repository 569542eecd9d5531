#!/usr/bin/python3
"""Trains orslam's default IR segmentation network (models/segmenter.onnx).

CPU only (python3-torch from Debian), two threads. Three steps:

  # 1. training and held-out rig sequences from the simulator (seeds never shared)
  tools/train_segmenter.py generate --orslam build/orslam --out /tmp/segdata/train --seeds 1000-1011
  tools/train_segmenter.py generate --orslam build/orslam --out /tmp/segdata/heldout --seeds 9000-9002
  # 2. train for a fixed time budget, export ONNX and the C++ reference check files
  tools/train_segmenter.py train --train /tmp/segdata/train --heldout /tmp/segdata/heldout \
      --minutes 15 --out models/segmenter.onnx --reference src/segmentation/tests/data
  # (re-writes the reference files of an exported model: ... reference --frames DIR --out DIR)
  # 3. held-out DICE through the C++ path: orslam segment --rig SEQ --camera NAME --out DIR

Input convention (must match OnnxSegmenterOptions' defaults in
src/segmentation/onnx_segmenter.h): the uint16 IR image is downsampled to 256x256 by
area averaging (OpenCV INTER_AREA, replicated exactly below), then
x = (log(1 + 0.01 * ir) - 1.3) / 0.6. Output: logits (1, 8, 256, 256), index = orslam label id.
"""
import argparse
import json
import math
import pathlib
import random
import subprocess
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from PIL import Image

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from segmenter_net import SegmenterNet, export_onnx  # noqa: E402

SIZE = 256
IR_SCALE = 0.01
IR_MEAN = 1.3
IR_STD = 0.6
CLASSES = ["background", "or_table", "human", "ceiling_light", "mayo_stand", "sterile_table",
           "patient_side_cart", "other_equipment"]
PRESETS = ["static", "dynamic", "lowlight"]


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        if "-" in part:
            lo, hi = part.split("-")
            seeds.extend(range(int(lo), int(hi) + 1))
        else:
            seeds.append(int(part))
    return seeds


# --------------------------------------------------------------------------- data

def generate(args):
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    config = out / "sim_overrides.yaml"
    # A low frame rate spreads the few frames over the robot's approach to the table.
    config.write_text(f"fps: {args.fps}\n")
    seeds = parse_seeds(args.seeds)
    for i, seed in enumerate(seeds):
        preset = PRESETS[i % len(PRESETS)] if args.presets == "cycle" else args.presets
        seq = out / f"{preset}_s{seed}"
        if (seq / "rig.yaml").exists():
            continue
        cmd = [args.orslam, "simulate", "--preset", preset, "--seed", str(seed), "--frames", str(args.frames),
               "--width", str(args.width), "--height", str(args.height), "--config", str(config), "--quiet",
               "--out", str(seq)]
        print(" ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


def read_list(path):
    entries = []
    for line in path.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        stamp, rel = line.split()[:2]
        entries.append((float(stamp), path.parent / rel))
    return entries


def area_matrix(src, dst):
    """Rows of weights that average src samples into dst bins: OpenCV's INTER_AREA downscale."""
    scale = src / dst
    weights = np.zeros((dst, src), np.float64)
    for i in range(dst):
        lo, hi = i * scale, (i + 1) * scale
        for j in range(int(math.floor(lo)), min(src, int(math.ceil(hi)))):
            weights[i, j] = max(0.0, min(hi, j + 1) - max(lo, j))
    return (weights / scale).astype(np.float32)


def nearest_index(src, dst):
    return np.minimum((np.arange(dst) * (src / dst)).astype(np.int64), src - 1)  # OpenCV INTER_NEAREST


def load_frames(root, stride=1):
    """IR (float32 counts, 256x256) and labels (uint8, 256x256) of every camera of every sequence."""
    irs, labels, names = [], [], []
    for rig in sorted(pathlib.Path(root).glob("*/rig.yaml")):
        seq = rig.parent
        for cam in sorted((seq / "cameras").iterdir()):
            if not (cam / "ir.txt").exists() or not (cam / "labels.txt").exists():
                continue
            label_by_stamp = dict(read_list(cam / "labels.txt"))
            for k, (stamp, ir_path) in enumerate(read_list(cam / "ir.txt")):
                if k % stride:
                    continue
                label_path = min(label_by_stamp, key=lambda t: abs(t - stamp))
                if abs(label_path - stamp) > 0.02:
                    continue
                ir = np.asarray(Image.open(ir_path), dtype=np.float32)
                lab = np.asarray(Image.open(label_by_stamp[label_path]), dtype=np.uint8)
                rows, cols = area_matrix(ir.shape[0], SIZE), area_matrix(ir.shape[1], SIZE)
                irs.append(rows @ ir @ cols.T)
                labels.append(lab[nearest_index(lab.shape[0], SIZE)][:, nearest_index(lab.shape[1], SIZE)])
                names.append(f"{seq.name}/{cam.name}/{stamp:.6f}")
    if not irs:
        raise SystemExit(f"no frames with ir and labels under {root}")
    return torch.from_numpy(np.stack(irs)[:, None]), torch.from_numpy(np.stack(labels).astype(np.int64)), names


def normalize(ir):
    return (torch.log1p(ir * IR_SCALE) - IR_MEAN) / IR_STD


def gaussian_blur(x, sigma):
    radius = max(1, int(math.ceil(2.5 * sigma)))
    t = torch.arange(-radius, radius + 1, dtype=torch.float32)
    k = torch.exp(-0.5 * (t / sigma) ** 2)
    k = k / k.sum()
    x = F.conv2d(F.pad(x, (radius, radius, 0, 0), mode="reflect"), k.view(1, 1, 1, -1))
    return F.conv2d(F.pad(x, (0, 0, radius, radius), mode="reflect"), k.view(1, 1, -1, 1))


def random_crops(ir, labels, crop, gen):
    """Random crop x crop windows: the network is fully convolutional, and crops cut the
    cost of a training step by (256 / crop)^2 on a shared CPU."""
    if crop >= SIZE:
        return ir, labels
    xs, ys = [], []
    for i in range(ir.shape[0]):
        r, c = torch.randint(0, SIZE - crop + 1, (2,), generator=gen).tolist()
        xs.append(ir[i:i + 1, :, r:r + crop, c:c + crop])
        ys.append(labels[i:i + 1, r:r + crop, c:c + crop])
    return torch.cat(xs), torch.cat(ys)


def augment(ir, labels, gen):
    """Gain, sensor noise, blur and horizontal flips on IR counts."""
    n = ir.shape[0]
    gain = torch.exp(torch.empty(n, 1, 1, 1).uniform_(math.log(0.5), math.log(2.0), generator=gen))
    ir = ir * gain
    shot = torch.empty(n, 1, 1, 1).uniform_(0.0, 3.0, generator=gen)
    read = torch.empty(n, 1, 1, 1).uniform_(0.0, 20.0, generator=gen)
    ir = ir + torch.randn(ir.shape, generator=gen) * torch.sqrt(shot * ir.clamp(min=0) + read ** 2)
    out = []
    for i in range(n):
        x = ir[i:i + 1]
        if torch.rand(1, generator=gen).item() < 0.5:
            x = gaussian_blur(x, 0.4 + 1.4 * torch.rand(1, generator=gen).item())
        out.append(x)
    ir = torch.cat(out).clamp(min=0)
    flip = torch.rand(n, generator=gen) < 0.5
    ir[flip] = ir[flip].flip(-1)
    labels = labels.clone()
    labels[flip] = labels[flip].flip(-1)
    return ir, labels


# --------------------------------------------------------------------------- scores

def dice_scores(model, ir, labels, batch=16):
    model.eval()
    inter = np.zeros(len(CLASSES))
    total = np.zeros(len(CLASSES))
    with torch.no_grad():
        for s in range(0, ir.shape[0], batch):
            pred = model(normalize(ir[s:s + batch])).argmax(1)
            truth = labels[s:s + batch]
            for c in range(len(CLASSES)):
                p, t = pred == c, truth == c
                inter[c] += (p & t).sum().item()
                total[c] += p.sum().item() + t.sum().item()
    model.train()
    return {CLASSES[c]: (2 * inter[c] / total[c] if total[c] else None) for c in range(len(CLASSES))}


# --------------------------------------------------------------------------- training

def train(args):
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    random.seed(args.seed)
    gen = torch.Generator().manual_seed(args.seed)
    t0 = time.time()
    ir, labels, names = load_frames(args.train, args.stride)
    print(f"train: {ir.shape[0]} frames from {args.train} loaded in {time.time() - t0:.0f} s", flush=True)
    held_ir = held_labels = None
    if args.heldout:
        held_ir, held_labels, held_names = load_frames(args.heldout)
        print(f"held-out: {held_ir.shape[0]} frames from {args.heldout}", flush=True)
        overlap = {n.split("/")[0] for n in names} & {n.split("/")[0] for n in held_names}
        if overlap:
            raise SystemExit(f"held-out sequences also in training: {sorted(overlap)}")

    freq = torch.bincount(labels.flatten(), minlength=len(CLASSES)).double()
    freq = freq / freq.sum()
    present = freq > 0
    weights = torch.ones(len(CLASSES), dtype=torch.float64)
    weights[present] = (freq[present].median() / freq[present]).sqrt().clamp(0.25, 5.0)
    print("class frequency:", {c: round(f, 4) for c, f in zip(CLASSES, freq.tolist())}, flush=True)
    criterion = torch.nn.CrossEntropyLoss(weight=weights.float())

    model = SegmenterNet(len(CLASSES))
    optimizer = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=1e-4)
    budget = args.minutes * 60.0
    start = time.time()
    step = 0
    order = []
    model.train()
    while time.time() - start < budget:
        while len(order) < args.batch:
            order += torch.randperm(ir.shape[0], generator=gen).tolist()
        idx = [order.pop() for _ in range(args.batch)]
        x, y = augment(*random_crops(ir[idx], labels[idx], args.crop, gen), gen)
        frac = (time.time() - start) / budget
        lr = args.lr * (min(1.0, (step + 1) / 50) * 0.5 * (1 + math.cos(math.pi * min(frac, 1.0))))
        for group in optimizer.param_groups:
            group["lr"] = lr
        loss = criterion(model(normalize(x)), y)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        step += 1
        if step % 50 == 0:
            print(f"step {step} {time.time() - start:.0f} s loss {loss.item():.4f} lr {lr:.5f}", flush=True)
    train_seconds = time.time() - start
    print(f"trained {step} steps in {train_seconds:.0f} s", flush=True)

    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    model.eval()
    export_onnx(model, out, SIZE)
    summary = {
        "train_dir": str(args.train), "train_sequences": sorted({n.split("/")[0] for n in names}),
        "train_frames": ir.shape[0], "steps": step, "batch": args.batch, "crop": args.crop, "train_seconds": round(train_seconds, 1),
        "threads": args.threads, "lr": args.lr, "seed": args.seed, "classes": CLASSES,
        "input": {"size": SIZE, "transform": "log", "scale": IR_SCALE, "mean": IR_MEAN, "std": IR_STD},
    }
    if held_ir is not None:
        summary["heldout_dir"] = str(args.heldout)
        summary["heldout_frames"] = held_ir.shape[0]
        summary["heldout_dice_256"] = dice_scores(model, held_ir, held_labels)
        print("held-out DICE at 256x256:", summary["heldout_dice_256"], flush=True)
    summary["train_dice_256"] = dice_scores(model, ir[:64], labels[:64])
    out.with_suffix(".train.json").write_text(json.dumps(summary, indent=2) + "\n")
    if args.reference:
        write_reference(model, held_ir if held_ir is not None else ir, pathlib.Path(args.reference))
    print(f"wrote {out} ({out.stat().st_size} bytes)", flush=True)


def write_reference(model, ir, folder):
    """An IR image at network resolution with PyTorch's labels and some logits, for the
    C++ test that checks OpenCV DNN reproduces PyTorch on the exported model."""
    folder.mkdir(parents=True, exist_ok=True)
    model.eval()
    ir16 = ir[0, 0].round().clamp(0, 65535).numpy().astype(np.uint16)
    Image.fromarray(ir16).save(folder / "segmenter_reference_ir.png")
    with torch.no_grad():
        x = normalize(torch.from_numpy(ir16.astype(np.float32))[None, None])
        logits = model(x)[0]
    Image.fromarray(logits.argmax(0).numpy().astype(np.uint8)).save(folder / "segmenter_reference_labels.png")
    rng = np.random.default_rng(7)
    with open(folder / "segmenter_reference_logits.txt", "w") as f:
        f.write("# row col logit_0 .. logit_7 (PyTorch, float32)\n")
        for _ in range(64):
            r, c = rng.integers(0, SIZE, 2)
            f.write(f"{r} {c} " + " ".join(f"{v:.6f}" for v in logits[:, r, c].tolist()) + "\n")


def load_exported(path):
    """SegmenterNet with the weights of an exported ONNX file. The export folds each
    BatchNorm into its convolution, so the BatchNorms become identities carrying the
    folded bias. Needs python3-onnx."""
    import onnx
    from onnx import numpy_helper
    graph = onnx.load(str(path)).graph
    init = {t.name: torch.from_numpy(numpy_helper.to_array(t).copy()) for t in graph.initializer}
    convs = [n for n in graph.node if n.op_type == "Conv"]
    model = SegmenterNet(len(CLASSES))
    layers = [m for m in model.modules() if isinstance(m, torch.nn.Conv2d)]
    norms = {id(seq[0]): seq[1] for seq in model.modules()
             if isinstance(seq, torch.nn.Sequential) and len(seq) == 3 and isinstance(seq[1], torch.nn.BatchNorm2d)}
    if len(convs) != len(layers):
        raise SystemExit(f"{path}: {len(convs)} Conv nodes, the network has {len(layers)}")
    with torch.no_grad():
        for node, conv in zip(convs, layers):
            weight, bias = init[node.input[1]], init[node.input[2]]
            conv.weight.copy_(weight)
            if conv.bias is not None:
                conv.bias.copy_(bias)
            else:
                bn = norms[id(conv)]
                bn.weight.fill_(1.0)
                bn.bias.copy_(bias)
                bn.running_mean.zero_()
                bn.running_var.fill_(1.0 - bn.eps)
    return model.eval()


def reference(args):
    """Re-writes the reference check files for an exported model (PyTorch side)."""
    ir, _, _ = load_frames(args.frames)
    write_reference(load_exported(args.model), ir, pathlib.Path(args.out))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate", help="simulate rig sequences for training or held-out scoring")
    g.add_argument("--orslam", default="build/orslam")
    g.add_argument("--out", required=True)
    g.add_argument("--seeds", required=True, help="e.g. 1000-1029 or 9000,9001")
    g.add_argument("--presets", default="cycle", help="a preset name, or cycle through static/dynamic/lowlight")
    g.add_argument("--frames", type=int, default=8)
    g.add_argument("--fps", type=float, default=0.75)
    g.add_argument("--width", type=int, default=640)
    g.add_argument("--height", type=int, default=360)
    t = sub.add_parser("train", help="train, export ONNX and write the reference check files")
    t.add_argument("--train", required=True)
    t.add_argument("--heldout")
    t.add_argument("--out", default="models/segmenter.onnx")
    t.add_argument("--reference", help="folder for the C++ OpenCV-vs-PyTorch check files")
    t.add_argument("--minutes", type=float, default=15.0)
    t.add_argument("--batch", type=int, default=16)
    t.add_argument("--crop", type=int, default=128, help="training crop size (256 = whole images)")
    t.add_argument("--lr", type=float, default=3e-3)
    t.add_argument("--threads", type=int, default=2)
    t.add_argument("--stride", type=int, default=1, help="use every n-th frame")
    t.add_argument("--seed", type=int, default=0)
    r = sub.add_parser("reference", help="write the reference check files of an exported model")
    r.add_argument("--model", default="models/segmenter.onnx")
    r.add_argument("--frames", required=True, help="rig sequences; the first IR frame is the reference input")
    r.add_argument("--out", required=True)
    args = parser.parse_args()
    {"generate": generate, "train": train, "reference": reference}[args.command](args)


if __name__ == "__main__":
    main()
