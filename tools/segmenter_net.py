"""The default segmentation network of orslam: a small U-Net for 256x256 IR images.

Encoder: four stride-2 stages (16, 32, 48, 64 channels; 1/2 .. 1/16 resolution),
the last with a dilated convolution for context. Decoder: bilinear x2 upsampling,
concatenation with the encoder feature of that scale, one 3x3 convolution. The
logits come out at 1/2 resolution and are upsampled x2 in the graph, so the output
is (1, classes, 256, 256). Only Conv, BatchNormalization, Relu, Resize and Concat:
OpenCV 4.6's DNN loads it (opset 11).
"""
import torch
from torch import nn
import torch.nn.functional as F


def conv_bn(cin, cout, stride=1, dilation=1):
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride=stride, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
    )


class SegmenterNet(nn.Module):
    def __init__(self, classes, widths=(16, 32, 48, 64)):
        super().__init__()
        w1, w2, w3, w4 = widths
        self.enc1 = nn.Sequential(conv_bn(1, w1, stride=2), conv_bn(w1, w1))  # 1/2
        self.enc2 = nn.Sequential(conv_bn(w1, w2, stride=2), conv_bn(w2, w2))  # 1/4
        self.enc3 = nn.Sequential(conv_bn(w2, w3, stride=2), conv_bn(w3, w3))  # 1/8
        self.enc4 = nn.Sequential(conv_bn(w3, w4, stride=2), conv_bn(w4, w4, dilation=2))  # 1/16
        self.dec3 = conv_bn(w4 + w3, w3)
        self.dec2 = conv_bn(w3 + w2, w2)
        self.dec1 = conv_bn(w2 + w1, w1)
        self.head = nn.Conv2d(w1, classes, 1)

    @staticmethod
    def up(x):
        return F.interpolate(x, scale_factor=2.0, mode="bilinear", align_corners=False)

    def forward(self, x):
        e1 = self.enc1(x)
        e2 = self.enc2(e1)
        e3 = self.enc3(e2)
        e4 = self.enc4(e3)
        d3 = self.dec3(torch.cat([self.up(e4), e3], 1))
        d2 = self.dec2(torch.cat([self.up(d3), e2], 1))
        d1 = self.dec1(torch.cat([self.up(d2), e1], 1))
        return self.up(self.head(d1))


def export_onnx(model, path, size=256):
    model.eval()
    dummy = torch.zeros(1, 1, size, size)
    torch.onnx.export(model, dummy, str(path), opset_version=11, input_names=["ir"], output_names=["logits"],
                      do_constant_folding=True)
