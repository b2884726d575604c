"""MicroBotNet as a PyTorch module: the reference structure whose state_dict keys mite loads.

Built from ../shared/specs/microbotnet.md (the authors' MobileNetV3-derived implementation,
restated) and the module/name table of docs/MODELS.md:

  features.0        Sequential(Conv2d 3x3 s2, BatchNorm2d, h_swish)          stem
  features.1..10    InvertedResidual, body `conv = Sequential(...)`:
                      0 Conv2d 1x1 expand, 1 BN, 2 NL,
                      3 Conv2d kxk depthwise, 4 BN, 5 SELayer or Identity, 6 NL,
                      7 Conv2d 1x1 project, 8 BN
                    (without expansion, e == c: 0 depthwise, 1 BN, 2 SE/Identity, 3 NL,
                     4 project, 5 BN)
                    In a residual block (stride 1, c == o) the projection BN is wrapped as
                    Sequential(OrderedDict(lastBN=BN)), as in the authors' code (the TTQ
                    repository's ttq_microbotnet/fd_mobilenet_v3.py), so its names are
                    conv.8.lastBN.* (conv.5.lastBN.* without expansion).
  features.11       Sequential(Conv2d 1x1, BatchNorm2d, h_swish)             last stage
  features.12       AdaptiveAvgPool2d(1)
  features.13       Conv2d(last, 1024, 1, bias=False)
  features.14       h_swish
  classifier        Sequential(Dropout(0.2), Linear(1024, k))

Not a dependency of mite: scripts/pytorch/ is for checking interoperability (Debian 12's
python3-torch, 1.13.1) and is never needed by the build or CI.
"""
from collections import OrderedDict

import torch
import torch.nn as nn
import torch.nn.functional as F


def div8(v):
    """The reference _make_divisible(v, 8): n = max(8, int(v + 4) // 8 * 8), +8 if n < 0.9 v."""
    n = max(8, int(v + 4) // 8 * 8)
    if n < 0.9 * v:
        n += 8
    return n


class h_sigmoid(nn.Module):
    def forward(self, x):
        return F.relu6(x + 3.0) / 6.0


class h_swish(nn.Module):
    def forward(self, x):
        return x * F.relu6(x + 3.0) / 6.0


class SELayer(nn.Module):
    """Global average pool -> Linear e->e/4 (no bias) -> ReLU -> Linear e/4->e (no bias) -> h-sigmoid."""

    def __init__(self, channels, reduction=4):
        super().__init__()
        self.avg_pool = nn.AdaptiveAvgPool2d(1)
        self.fc = nn.Sequential(
            nn.Linear(channels, channels // reduction, bias=False),
            nn.ReLU(inplace=True),
            nn.Linear(channels // reduction, channels, bias=False),
            h_sigmoid(),
        )

    def forward(self, x):
        b, c, _, _ = x.size()
        y = self.avg_pool(x).view(b, c)
        y = self.fc(y).view(b, c, 1, 1)
        return x * y


def _nonlinearity(use_hs):
    return h_swish() if use_hs else nn.ReLU(inplace=True)


class InvertedResidual(nn.Module):
    def __init__(self, inp, hidden, oup, kernel, stride, use_se, use_hs, last_bn=True):
        super().__init__()
        self.identity = stride == 1 and inp == oup
        pad = (kernel - 1) // 2
        se = SELayer(hidden) if use_se else nn.Identity()
        project_bn = nn.BatchNorm2d(oup)
        if self.identity and last_bn:
            project_bn = nn.Sequential(OrderedDict([("lastBN", project_bn)]))
        if inp == hidden:
            self.conv = nn.Sequential(
                nn.Conv2d(hidden, hidden, kernel, stride, pad, groups=hidden, bias=False),
                nn.BatchNorm2d(hidden),
                se,  # as with expansion: SE after the depthwise BN, before the nonlinearity
                _nonlinearity(use_hs),
                nn.Conv2d(hidden, oup, 1, 1, 0, bias=False),
                project_bn,
            )
        else:
            self.conv = nn.Sequential(
                nn.Conv2d(inp, hidden, 1, 1, 0, bias=False),
                nn.BatchNorm2d(hidden),
                _nonlinearity(use_hs),
                nn.Conv2d(hidden, hidden, kernel, stride, pad, groups=hidden, bias=False),
                nn.BatchNorm2d(hidden),
                se,  # the spec: SE after the depthwise BN, before the nonlinearity
                _nonlinearity(use_hs),
                nn.Conv2d(hidden, oup, 1, 1, 0, bias=False),
                project_bn,
            )

    def forward(self, x):
        return x + self.conv(x) if self.identity else self.conv(x)


# kernel, expansion, out, SE, h-swish, stride (the spec's table)
MICROBOTNET_BLOCKS = [
    (3, 72, 24, False, False, 2),
    (5, 96, 40, True, True, 2),
    (5, 240, 40, True, True, 1),
    (5, 120, 48, True, True, 1),
    (5, 144, 48, True, True, 1),
    (5, 288, 96, True, True, 2),
] + [(5, 576, 96, True, True, 1)] * 4


# MobileNetV3-Small, CIFAR variant (the spec's baseline): ShowLo/MobileNetV3's mobileNetV3.py
# block list with its CIFAR stem stride 1, and the MicroBotNet head (no last-stage SE, 1024).
MOBILENETV3_SMALL_BLOCKS = [
    (3, 16, 16, True, False, 1),
    (3, 72, 24, False, False, 2),
    (3, 88, 24, False, False, 1),
    (5, 96, 40, True, True, 2),
    (5, 240, 40, True, True, 1),
    (5, 240, 40, True, True, 1),
    (5, 120, 48, True, True, 1),
    (5, 144, 48, True, True, 1),
    (5, 288, 96, True, True, 2),
    (5, 576, 96, True, True, 1),
    (5, 576, 96, True, True, 1),
]


class MicroBotNet(nn.Module):
    """MicroBotNet by default; with MOBILENETV3_SMALL_BLOCKS, stem_stride=1 and last_bn=False the
    MobileNetV3-Small baseline (ShowLo's names have no lastBN)."""

    def __init__(self, width=0.32, input_channels=3, classes=10, dropout=0.2, blocks=MICROBOTNET_BLOCKS,
                 stem_stride=2, last_bn=True):
        super().__init__()
        a = width
        channels = div8(16 * a)
        layers = [nn.Sequential(nn.Conv2d(input_channels, channels, 3, stem_stride, 1, bias=False),
                                nn.BatchNorm2d(channels), h_swish())]
        hidden = channels
        for k, e, o, se, hs, s in blocks:
            out = div8(o * a)
            hidden = div8(e * a)
            layers.append(InvertedResidual(channels, hidden, out, k, s, se, hs, last_bn))
            channels = out
        # The implementation scales the last-stage width twice (the expansion is already scaled).
        last = div8(hidden * a)
        layers.append(nn.Sequential(nn.Conv2d(channels, last, 1, 1, 0, bias=False),
                                    nn.BatchNorm2d(last), h_swish()))
        head = div8(1024 * a) if a > 1.0 else 1024
        layers += [nn.AdaptiveAvgPool2d(1), nn.Conv2d(last, head, 1, 1, 0, bias=False), h_swish()]
        self.features = nn.Sequential(*layers)
        self.classifier = nn.Sequential(nn.Dropout(dropout), nn.Linear(head, classes))
        initialize_weights(self)

    def forward(self, x):
        x = self.features(x)
        return self.classifier(x.flatten(1))


def initialize_weights(model):
    """As the reference code: Kaiming-normal convs, BN (1, 0), linear N(0, 0.01) and zero bias."""
    for m in model.modules():
        if isinstance(m, nn.Conv2d):
            nn.init.kaiming_normal_(m.weight, mode="fan_out")
            if m.bias is not None:
                nn.init.zeros_(m.bias)
        elif isinstance(m, nn.BatchNorm2d):
            nn.init.ones_(m.weight)
            nn.init.zeros_(m.bias)
        elif isinstance(m, nn.Linear):
            nn.init.normal_(m.weight, 0, 0.01)
            if m.bias is not None:
                nn.init.zeros_(m.bias)


def parameter_count(model):
    return sum(p.numel() for p in model.parameters())


if __name__ == "__main__":
    import argparse
    import json

    ap = argparse.ArgumentParser(description="print MicroBotNet's state_dict keys and shapes")
    ap.add_argument("--width", type=float, default=0.32)
    ap.add_argument("--input-channels", type=int, default=3)
    ap.add_argument("--classes", type=int, default=10)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    m = MicroBotNet(args.width, args.input_channels, args.classes)
    sd = m.state_dict()
    if args.json:
        print(json.dumps({"parameters": parameter_count(m),
                          "state": [[k, list(v.shape)] for k, v in sd.items()]}))
    else:
        for k, v in sd.items():
            print(k, list(v.shape), str(v.dtype).replace("torch.", ""))
        print("parameters", parameter_count(m))
