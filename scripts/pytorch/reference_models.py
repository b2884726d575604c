"""The paper's baselines as PyTorch modules with the state_dict names mite loads (docs/MODELS.md):

  MobileNet V1 / FD-MobileNet  the names of kuangliu/pytorch-cifar's models/mobilenet.py (CIFAR,
                               stem stride 1, head F.avg_pool2d then `linear`), with the width
                               multiplier applied by plain int() as the spec says; FD-MobileNet is
                               the same module with the spec's eleven-block list (the authors'
                               FD variant is not public)
  SqueezeNet                   the names of the paper's CIFAR SqueezeNet (the TTQ repository's
                               vanilla_squeezenet/squeezenet.py): pre-activation Fire modules
                               with squeeze_bn / squeeze / expand1x1_bn / expand1x1 /
                               expand3x3_bn / expand3x3, head classifier = (Dropout, Conv2d, ReLU,
                               AvgPool2d)

MobileNetV3-Small is microbotnet.py's module with MOBILENETV3_SMALL_BLOCKS. Written from those
names and the spec (../shared/specs/microbotnet.md); not a dependency of mite.
"""
import torch
import torch.nn as nn
import torch.nn.functional as F

from microbotnet import initialize_weights

MOBILENET_V1_BLOCKS = [(64, 1), (128, 2), (128, 1), (256, 2), (256, 1), (512, 2)] + [(512, 1)] * 5 + \
    [(1024, 2), (1024, 1)]
FD_MOBILENET_BLOCKS = [(64, 2), (128, 2), (128, 1), (256, 2), (256, 1), (512, 2)] + [(512, 1)] * 4 + [(1024, 1)]


class SeparableBlock(nn.Module):
    """3x3 depthwise, BN, ReLU, 1x1 pointwise, BN, ReLU."""

    def __init__(self, cin, cout, stride):
        super().__init__()
        self.conv1 = nn.Conv2d(cin, cin, 3, stride, 1, groups=cin, bias=False)
        self.bn1 = nn.BatchNorm2d(cin)
        self.conv2 = nn.Conv2d(cin, cout, 1, 1, 0, bias=False)
        self.bn2 = nn.BatchNorm2d(cout)

    def forward(self, x):
        return F.relu(self.bn2(self.conv2(F.relu(self.bn1(self.conv1(x))))))


class CifarMobileNet(nn.Module):
    def __init__(self, width=1.0, input_channels=3, classes=10, blocks=MOBILENET_V1_BLOCKS):
        super().__init__()
        channels = int(32 * width)
        self.conv1 = nn.Conv2d(input_channels, channels, 3, 1, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(channels)
        layers = []
        for c, s in blocks:
            out = int(c * width)
            layers.append(SeparableBlock(channels, out, s))
            channels = out
        self.layers = nn.Sequential(*layers)
        self.linear = nn.Linear(channels, classes)
        initialize_weights(self)

    def forward(self, x):
        x = self.layers(F.relu(self.bn1(self.conv1(x))))
        x = F.avg_pool2d(x, x.shape[-1])
        return self.linear(x.flatten(1))


class Fire(nn.Module):
    def __init__(self, cin, squeeze, expand, residual=False):
        super().__init__()
        self.squeeze_bn = nn.BatchNorm2d(cin)
        self.squeeze = nn.Conv2d(cin, squeeze, 1, bias=False)
        self.expand1x1_bn = nn.BatchNorm2d(squeeze)
        self.expand1x1 = nn.Conv2d(squeeze, expand, 1, bias=False)
        self.expand3x3_bn = nn.BatchNorm2d(squeeze)
        self.expand3x3 = nn.Conv2d(squeeze, expand, 3, padding=1, bias=False)
        self.residual = residual

    def forward(self, x):
        s = self.squeeze(F.relu(self.squeeze_bn(x)))
        out = torch.cat([self.expand1x1(F.relu(self.expand1x1_bn(s))),
                         self.expand3x3(F.relu(self.expand3x3_bn(s)))], 1)
        return out + x if self.residual else out


class SqueezeNet(nn.Module):
    def __init__(self, input_channels=3, classes=10, dropout=0.6):
        super().__init__()
        pool = lambda: nn.MaxPool2d(3, 2, ceil_mode=True)  # noqa: E731
        self.features = nn.Sequential(
            nn.Conv2d(input_channels, 64, 3, 1, 1, bias=False), nn.BatchNorm2d(64), nn.ReLU(inplace=True), pool(),
            Fire(64, 16, 64), Fire(128, 16, 64, True), pool(),
            Fire(128, 32, 128), Fire(256, 32, 128, True), pool(),
            Fire(256, 48, 192), Fire(384, 48, 192, True), Fire(384, 64, 256), Fire(512, 64, 256, True))
        self.classifier = nn.Sequential(nn.Dropout(dropout), nn.Conv2d(512, classes, 1), nn.ReLU(inplace=True),
                                        nn.AvgPool2d(4, 4))
        initialize_weights(self)

    def forward(self, x):
        return self.classifier(self.features(x)).flatten(1)


def build(spec):
    """The module for a mite.model spec (family, width, input_channels, classes, dropout)."""
    from microbotnet import MicroBotNet, MOBILENETV3_SMALL_BLOCKS
    family, w, c, k = spec["family"], spec.get("width", 1.0), spec["input_channels"], spec["classes"]
    dropout = spec.get("dropout", -1)
    if family == "microbotnet":
        return MicroBotNet(w, c, k, dropout if dropout >= 0 else 0.2)
    if family == "mobilenetv3-small":
        return MicroBotNet(w, c, k, dropout if dropout >= 0 else 0.2, MOBILENETV3_SMALL_BLOCKS, 1, False)
    if family == "mobilenet-v1":
        return CifarMobileNet(w, c, k, MOBILENET_V1_BLOCKS)
    if family == "fd-mobilenet":
        return CifarMobileNet(w, c, k, FD_MOBILENET_BLOCKS)
    if family == "squeezenet":
        return SqueezeNet(c, k, dropout if dropout >= 0 else 0.6)
    raise ValueError("unknown family " + family)
