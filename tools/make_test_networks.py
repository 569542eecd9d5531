#!/usr/bin/python3
"""Writes the tiny ONNX networks with known weights that src/segmentation/tests use.

  python3 tools/make_test_networks.py src/segmentation/tests/data

tiny_gray_3class.onnx: input (1, 1, 8, 8), one 1x1 convolution to 3 logits
    (v, -v, 0.5) for an input value v, so argmax is 0 where v > 0.5, 1 where
    v < -0.5 and 2 in between.
tiny_rgb_2class.onnx: input (1, 3, 8, 8) in RGB order, logits (R - B, B - R),
    so argmax is 0 where red exceeds blue and 1 otherwise (ties -> 0).
"""
import pathlib
import sys

import torch


def export(module, channels, path):
    module.eval()
    dummy = torch.zeros(1, channels, 8, 8)
    torch.onnx.export(module, dummy, str(path), opset_version=11, input_names=["input"], output_names=["logits"])


def main():
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    with torch.no_grad():
        gray = torch.nn.Conv2d(1, 3, kernel_size=1)
        gray.weight.copy_(torch.tensor([1.0, -1.0, 0.0]).view(3, 1, 1, 1))
        gray.bias.copy_(torch.tensor([0.0, 0.0, 0.5]))
        export(gray, 1, out / "tiny_gray_3class.onnx")

        rgb = torch.nn.Conv2d(3, 2, kernel_size=1, bias=False)
        rgb.weight.copy_(torch.tensor([[1.0, 0.0, -1.0], [-1.0, 0.0, 1.0]]).view(2, 3, 1, 1))
        export(rgb, 3, out / "tiny_rgb_2class.onnx")


if __name__ == "__main__":
    main()
