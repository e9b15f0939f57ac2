#!/usr/bin/python3
"""Exports a frozen visual encoder for uvd (ONNX for ResNets, TorchScript for ViTs), writes its
JSON sidecar and checks parity.

Models (--preset; the preprocessing numbers live in one place, uvd's C++ preset table, printed
by `uvd preprocess --list-presets`; this script only knows the architectures and which preset
each was trained with; --preprocess picks another, e.g. dinov2-native):

  vip            ResNet-50, fc = Linear(2048, 1024)         onnx  (package `vip`, load_vip())
  r3m            ResNet-50, fc = Identity, 2048-d           onnx  (package `r3m`)
  liv            CLIP ModifiedResNet-50 tower, 1024-d       onnx  (package `liv`, load_liv())
  clip-rn50      CLIP ModifiedResNet-50 tower, 1024-d       onnx  (package `clip`, "RN50")
  resnet50       torchvision ResNet-50, pooled 2048-d       onnx  (torchvision ImageNet weights)
  dinov2-vitl14  DINOv2 ViT-L/14 CLS, 1024-d, preset dinov2 torchscript (torch.hub cache)
  dinov2-vitb14  DINOv2 ViT-B/14 CLS, 768-d, preset dinov2  torchscript (torch.hub cache)
  vc1-vitb       VC-1 ViT-B/16 CLS, 768-d, preset vc1       torchscript (package `vc_models`)
  vc1-vitl       VC-1 ViT-L/16 CLS, 1024-d, preset vc1      torchscript (package `vc_models`)
  clip-vit-b32   CLIP ViT-B/32 tower, 512-d, preset clip-vit torchscript (package `clip`)
  clip-vit-b16   CLIP ViT-B/16 tower, 512-d                 torchscript (package `clip`)
  clip-vit-l14   CLIP ViT-L/14 tower, 768-d                 torchscript (package `clip`)
  vit-b16        torchvision ViT-B/16 CLS, 768-d            torchscript (torchvision weights)

Weights come from the model's own package when it is installed (and its weights are cached;
nothing is downloaded here), from --checkpoint FILE, or, with --random-weights, from a seeded
random initialisation of the same architecture (for tests). ViTs are TorchScript only: OpenCV
4.6 dnn cannot import ViT ONNX exports. uvd loads an .onnx as `onnx:PATH` and a .pt as
`torchscript:PATH`, each with the sidecar PATH.json.

Examples:
  export_encoder.py --preset vip --random-weights --out /tmp/vip.onnx
  export_encoder.py --preset vip --random-weights --out /tmp/vip.onnx \\
      --parity-images DIR --uvd build/bin/uvd --max-rel-err 1e-4
  export_encoder.py --preset dinov2-vitl14 --checkpoint dinov2_vitl14.pth --out models/dino.pt
  export_encoder.py --preset vip --random-weights --bench-torch 1,16
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
import warnings
from collections import OrderedDict
from pathlib import Path



class ExportError(Exception):
    """A user-facing failure: printed without a stack trace, exit code 2."""


# ----------------------------------------------------------------------------- architectures


def _torch():
    import torch  # noqa: PLC0415  (imported lazily so --help works without torch)

    return torch


def clip_modified_resnet(layers=(3, 4, 6, 3), output_dim=1024, heads=32, input_resolution=224,
                         width=64):
    """CLIP's ModifiedResNet (state-dict compatible with clip's model.visual for RN50)."""
    torch = _torch()
    nn = torch.nn

    class Bottleneck(nn.Module):
        expansion = 4

        def __init__(self, inplanes, planes, stride=1):
            super().__init__()
            self.conv1 = nn.Conv2d(inplanes, planes, 1, bias=False)
            self.bn1 = nn.BatchNorm2d(planes)
            self.relu1 = nn.ReLU(inplace=True)
            self.conv2 = nn.Conv2d(planes, planes, 3, padding=1, bias=False)
            self.bn2 = nn.BatchNorm2d(planes)
            self.relu2 = nn.ReLU(inplace=True)
            self.avgpool = nn.AvgPool2d(stride) if stride > 1 else nn.Identity()
            self.conv3 = nn.Conv2d(planes, planes * 4, 1, bias=False)
            self.bn3 = nn.BatchNorm2d(planes * 4)
            self.relu3 = nn.ReLU(inplace=True)
            self.downsample = None
            if stride > 1 or inplanes != planes * 4:
                self.downsample = nn.Sequential(OrderedDict([
                    ("-1", nn.AvgPool2d(stride)),
                    ("0", nn.Conv2d(inplanes, planes * 4, 1, stride=1, bias=False)),
                    ("1", nn.BatchNorm2d(planes * 4)),
                ]))

        def forward(self, x):
            identity = x
            out = self.relu1(self.bn1(self.conv1(x)))
            out = self.relu2(self.bn2(self.conv2(out)))
            out = self.avgpool(out)
            out = self.bn3(self.conv3(out))
            if self.downsample is not None:
                identity = self.downsample(x)
            return self.relu3(out + identity)

    class AttentionPool2d(nn.Module):
        """CLIP's attention pooling (same parameters and result), written with 4-D tensors only:
        1x1 convolutions for the projections, grouped 1x1 convolutions to sum and to expand per
        head, global pooling for the sums over positions. OpenCV 4.6 dnn mis-shapes the
        original's (HW+1, N, C) token sequence for batches > 1."""

        def __init__(self, spacial_dim, embed_dim, num_heads, out_dim):
            super().__init__()
            self.positional_embedding = nn.Parameter(
                torch.randn(spacial_dim ** 2 + 1, embed_dim) / embed_dim ** 0.5)
            self.k_proj = nn.Linear(embed_dim, embed_dim)
            self.q_proj = nn.Linear(embed_dim, embed_dim)
            self.v_proj = nn.Linear(embed_dim, embed_dim)
            self.c_proj = nn.Linear(embed_dim, out_dim)
            self.num_heads = num_heads
            head = embed_dim // num_heads
            self.register_buffer("head_sum", torch.ones(num_heads, head, 1, 1), persistent=False)
            self.register_buffer("head_expand", torch.ones(embed_dim, 1, 1, 1), persistent=False)

        def folded_constants(self):
            """Projection weights as 1x1 kernels and the positional terms folded into biases:
            W p_0 + b for the mean token, W p_j + b per position as a (1, C, H, W) map.
            Frozen (plain tensors) while exporting, so the graph holds them as initializers."""
            if getattr(self, "frozen", None) is not None:
                return self.frozen
            pos = self.positional_embedding
            c = pos.shape[1]
            side = int(round(math.sqrt(pos.shape[0] - 1)))
            out = {}
            for name in ("q", "k", "v"):
                linear = getattr(self, name + "_proj")
                out[name + "_w"] = linear.weight.reshape(c, c, 1, 1)
                out[name + "_b0"] = linear.bias + linear.weight @ pos[0]
            heads = self.num_heads
            head = c // heads
            bias_k = (pos[1:] @ self.k_proj.weight.t() + self.k_proj.bias).t()  # C x HW
            bias_v = (pos[1:] @ self.v_proj.weight.t() + self.v_proj.bias).t()
            # q . (W_k p_j + b_k) summed per head, for every position j: one 1x1 convolution
            # from C channels to heads * HW channels (block-diagonal over heads).
            score = torch.zeros(heads, side * side, c)
            for h in range(heads):
                score[h, :, h * head:(h + 1) * head] = bias_k[h * head:(h + 1) * head].t()
            out["score_bias_w"] = score.reshape(heads * side * side, c, 1, 1)
            # sum_j a_hj (W_v p_j + b_v)_c: a grouped H x W convolution of the attention maps.
            out["value_bias_w"] = bias_v.reshape(c, 1, side, side)
            return out

        def forward(self, x):
            n, c, h, w = x.shape
            F = torch.nn.functional
            groups = self.num_heads
            scale = 1.0 / math.sqrt(c // groups)

            folded = self.folded_constants()
            weight = {name: folded[name + "_w"] for name in ("q", "k", "v")}
            token_bias = {name: folded[name + "_b0"] for name in ("q", "k", "v")}

            def spread(t):  # (N, K, 1, 1) -> (N, K, H, W) without broadcasting
                return F.interpolate(t, size=(h, w), mode="nearest")

            m = F.adaptive_avg_pool2d(x, 1)  # the mean token (before its positional term)
            q = F.conv2d(m, weight["q"], token_bias["q"])
            k_0 = F.conv2d(m, weight["k"], token_bias["k"])
            v_0 = F.conv2d(m, weight["v"], token_bias["v"])
            k_s = F.conv2d(x, weight["k"])  # positional terms: score_bias_w, value_bias_w
            v_s = F.conv2d(x, weight["v"])
            s_bias = F.conv2d(q, folded["score_bias_w"]).reshape(-1, groups, h, w)
            s_s = (F.conv2d(spread(q) * k_s, self.head_sum, groups=groups) + s_bias) * scale
            s_0 = F.conv2d(q * k_0, self.head_sum, groups=groups) * scale
            top = torch.maximum(F.adaptive_max_pool2d(s_s, 1), s_0)  # softmax, stabilised
            e_s = torch.exp(s_s - spread(top))
            e_0 = torch.exp(s_0 - top)
            denominator = F.adaptive_avg_pool2d(e_s, 1) * (h * w) + e_0
            attention = e_s / spread(denominator)  # N, heads, H, W
            a_s = F.conv2d(attention, self.head_expand, groups=groups)
            a_0 = F.conv2d(e_0 / denominator, self.head_expand, groups=groups)
            pooled = (F.adaptive_avg_pool2d(a_s * v_s, 1) * (h * w) + a_0 * v_0
                      + F.conv2d(attention, folded["value_bias_w"], groups=groups))
            return self.c_proj(torch.flatten(pooled, 1))

    class ModifiedResNet(nn.Module):
        def __init__(self):
            super().__init__()
            self.conv1 = nn.Conv2d(3, width // 2, 3, stride=2, padding=1, bias=False)
            self.bn1 = nn.BatchNorm2d(width // 2)
            self.relu1 = nn.ReLU(inplace=True)
            self.conv2 = nn.Conv2d(width // 2, width // 2, 3, padding=1, bias=False)
            self.bn2 = nn.BatchNorm2d(width // 2)
            self.relu2 = nn.ReLU(inplace=True)
            self.conv3 = nn.Conv2d(width // 2, width, 3, padding=1, bias=False)
            self.bn3 = nn.BatchNorm2d(width)
            self.relu3 = nn.ReLU(inplace=True)
            self.avgpool = nn.AvgPool2d(2)
            self._inplanes = width
            self.layer1 = self._make_layer(width, layers[0])
            self.layer2 = self._make_layer(width * 2, layers[1], stride=2)
            self.layer3 = self._make_layer(width * 4, layers[2], stride=2)
            self.layer4 = self._make_layer(width * 8, layers[3], stride=2)
            self.attnpool = AttentionPool2d(input_resolution // 32, width * 32, heads, output_dim)

        def _make_layer(self, planes, blocks, stride=1):
            modules = [Bottleneck(self._inplanes, planes, stride)]
            self._inplanes = planes * Bottleneck.expansion
            modules += [Bottleneck(self._inplanes, planes) for _ in range(1, blocks)]
            return nn.Sequential(*modules)

        def forward(self, x):
            x = self.relu1(self.bn1(self.conv1(x)))
            x = self.relu2(self.bn2(self.conv2(x)))
            x = self.relu3(self.bn3(self.conv3(x)))
            x = self.avgpool(x)
            x = self.layer4(self.layer3(self.layer2(self.layer1(x))))
            return self.attnpool(x)

    return ModifiedResNet()


def torchvision_resnet50(head_dim):
    """torchvision ResNet-50; fc = Identity (head_dim 0) or Linear(2048, head_dim)."""
    torch = _torch()
    import torchvision  # noqa: PLC0415

    model = torchvision.models.resnet50(weights=None)
    model.fc = torch.nn.Linear(2048, head_dim) if head_dim else torch.nn.Identity()
    return model


def timm_style_vit(embed_dim, depth, heads, patch, grid, layerscale, pos_offset):
    """The ViT of DINOv2 (DinoVisionTransformer) and VC-1 (timm VisionTransformer, MAE): the
    same state-dict keys (patch_embed.proj, cls_token, pos_embed, blocks.N.{norm1, attn.qkv,
    attn.proj, ls1.gamma, norm2, mlp.fc1, mlp.fc2, ls2.gamma}, norm); returns the CLS token
    after the final LayerNorm. `grid` is the stored position grid side (DINOv2: 37, from its
    518-pixel training size, interpolated to the input at run time as its
    interpolate_pos_encoding does, bicubic with offset `pos_offset`; VC-1: 14, no
    interpolation)."""
    torch = _torch()
    nn = torch.nn
    functional = torch.nn.functional

    class LayerScale(nn.Module):
        def __init__(self, dim):
            super().__init__()
            self.gamma = nn.Parameter(torch.full((dim,), 1e-5))

        def forward(self, x):
            return x * self.gamma

    class Attention(nn.Module):
        def __init__(self, dim, num_heads):
            super().__init__()
            self.num_heads = num_heads
            self.scale = (dim // num_heads) ** -0.5
            self.qkv = nn.Linear(dim, dim * 3)
            self.proj = nn.Linear(dim, dim)

        def forward(self, x):
            b, n, c = x.shape
            qkv = self.qkv(x).reshape(b, n, 3, self.num_heads, c // self.num_heads)
            q, k, v = qkv.permute(2, 0, 3, 1, 4).unbind(0)
            attn = ((q * self.scale) @ k.transpose(-2, -1)).softmax(dim=-1)
            return self.proj((attn @ v).transpose(1, 2).reshape(b, n, c))

    class Mlp(nn.Module):
        def __init__(self, dim):
            super().__init__()
            self.fc1 = nn.Linear(dim, 4 * dim)
            self.act = nn.GELU()
            self.fc2 = nn.Linear(4 * dim, dim)

        def forward(self, x):
            return self.fc2(self.act(self.fc1(x)))

    class Block(nn.Module):
        def __init__(self, dim):
            super().__init__()
            self.norm1 = nn.LayerNorm(dim, eps=1e-6)
            self.attn = Attention(dim, heads)
            self.ls1 = LayerScale(dim) if layerscale else nn.Identity()
            self.norm2 = nn.LayerNorm(dim, eps=1e-6)
            self.mlp = Mlp(dim)
            self.ls2 = LayerScale(dim) if layerscale else nn.Identity()

        def forward(self, x):
            x = x + self.ls1(self.attn(self.norm1(x)))
            return x + self.ls2(self.mlp(self.norm2(x)))

    class PatchEmbed(nn.Module):
        def __init__(self):
            super().__init__()
            self.proj = nn.Conv2d(3, embed_dim, patch, stride=patch)

        def forward(self, x):
            return self.proj(x).flatten(2).transpose(1, 2)

    class VisionTransformer(nn.Module):
        def __init__(self):
            super().__init__()
            self.patch_embed = PatchEmbed()
            self.cls_token = nn.Parameter(torch.zeros(1, 1, embed_dim))
            self.pos_embed = nn.Parameter(torch.zeros(1, grid * grid + 1, embed_dim))
            self.blocks = nn.Sequential(*[Block(embed_dim) for _ in range(depth)])
            self.norm = nn.LayerNorm(embed_dim, eps=1e-6)

        def position_embedding(self, side):
            if side == grid:
                return self.pos_embed
            patches = self.pos_embed[:, 1:].reshape(1, grid, grid, embed_dim).permute(0, 3, 1, 2)
            scale = (side + pos_offset) / grid
            patches = functional.interpolate(patches, scale_factor=(scale, scale),
                                             mode="bicubic", align_corners=False)
            patches = patches.permute(0, 2, 3, 1).reshape(1, side * side, embed_dim)
            return torch.cat([self.pos_embed[:, :1], patches], dim=1)

        def forward(self, x):
            side = int(x.shape[-1]) // patch  # a constant when traced: the input is fixed
            x = self.patch_embed(x)
            x = torch.cat([self.cls_token.expand(x.shape[0], -1, -1), x], dim=1)
            x = self.blocks(x + self.position_embedding(side))
            return self.norm(x)[:, 0]

    return VisionTransformer()


def clip_vision_transformer(width, layers, heads, patch, output_dim, input_resolution=224):
    """CLIP's VisionTransformer (state-dict compatible with clip's model.visual for ViT-B/32,
    ViT-B/16 and ViT-L/14): the projected CLS token."""
    torch = _torch()
    nn = torch.nn

    class QuickGELU(nn.Module):
        def forward(self, x):
            return x * torch.sigmoid(1.702 * x)

    class ResidualAttentionBlock(nn.Module):
        def __init__(self):
            super().__init__()
            self.attn = nn.MultiheadAttention(width, heads)
            self.ln_1 = nn.LayerNorm(width)
            self.mlp = nn.Sequential(OrderedDict([
                ("c_fc", nn.Linear(width, width * 4)),
                ("gelu", QuickGELU()),
                ("c_proj", nn.Linear(width * 4, width)),
            ]))
            self.ln_2 = nn.LayerNorm(width)

        def forward(self, x):
            y = self.ln_1(x)
            x = x + self.attn(y, y, y, need_weights=False)[0]
            return x + self.mlp(self.ln_2(x))

    class Transformer(nn.Module):
        def __init__(self):
            super().__init__()
            self.resblocks = nn.Sequential(*[ResidualAttentionBlock() for _ in range(layers)])

        def forward(self, x):
            return self.resblocks(x)

    class VisionTransformer(nn.Module):
        def __init__(self):
            super().__init__()
            scale = width ** -0.5
            grid = input_resolution // patch
            self.conv1 = nn.Conv2d(3, width, patch, stride=patch, bias=False)
            self.class_embedding = nn.Parameter(scale * torch.randn(width))
            self.positional_embedding = nn.Parameter(scale * torch.randn(grid * grid + 1, width))
            self.ln_pre = nn.LayerNorm(width)
            self.transformer = Transformer()
            self.ln_post = nn.LayerNorm(width)
            self.proj = nn.Parameter(scale * torch.randn(width, output_dim))

        def forward(self, x):
            x = self.conv1(x).flatten(2).permute(0, 2, 1)
            cls = self.class_embedding + torch.zeros(x.shape[0], 1, x.shape[-1], dtype=x.dtype)
            x = torch.cat([cls, x], dim=1) + self.positional_embedding
            x = self.transformer(self.ln_pre(x).permute(1, 0, 2)).permute(1, 0, 2)
            return self.ln_post(x[:, 0, :]) @ self.proj

    return VisionTransformer()


def torchvision_vit_b16():
    """torchvision ViT-B/16 with heads = Identity: the 768-d CLS token after its final norm."""
    torch = _torch()
    import torchvision  # noqa: PLC0415

    model = torchvision.models.vit_b_16(weights=None)
    model.heads = torch.nn.Identity()
    return model


class Architecture:
    """One exportable model: its layers, embedding dim, the uvd preset it was trained with, and
    whether it is a Vision Transformer (TorchScript only: OpenCV 4.6 dnn cannot import it)."""

    def __init__(self, description, builder, dim, preset, vit=False):
        self.description, self.builder, self.dim = description, builder, dim
        self.preset, self.vit = preset, vit


ARCHITECTURES = {
    "vip": Architecture("resnet50+fc1024", lambda: torchvision_resnet50(1024), 1024, "vip"),
    "r3m": Architecture("resnet50", lambda: torchvision_resnet50(0), 2048, "r3m"),
    "liv": Architecture("clip-modified-resnet50", clip_modified_resnet, 1024, "liv"),
    "clip-rn50": Architecture("clip-modified-resnet50", clip_modified_resnet, 1024, "clip-rn50"),
    "resnet50": Architecture("resnet50", lambda: torchvision_resnet50(0), 2048, "resnet50"),
    # DINOv2 (dinov2/hub/backbones.py: img_size 518, patch 14, layerscale; its position grid
    # is interpolated with offset 0.1), as the UVD authors' code loads it (ViT-L/14 by default).
    "dinov2-vitl14": Architecture("dinov2-vit-l14", lambda: timm_style_vit(
        1024, 24, 16, 14, 37, True, 0.1), 1024, "dinov2", vit=True),
    "dinov2-vitb14": Architecture("dinov2-vit-b14", lambda: timm_style_vit(
        768, 12, 12, 14, 37, True, 0.1), 768, "dinov2", vit=True),
    # VC-1 (eai-vc conf/model/vc1_vit*.yaml: timm ViT, MAE-trained, img_size 224, use_cls).
    "vc1-vitb": Architecture("vc1-vit-b16", lambda: timm_style_vit(
        768, 12, 12, 16, 14, False, 0.0), 768, "vc1", vit=True),
    "vc1-vitl": Architecture("vc1-vit-l16", lambda: timm_style_vit(
        1024, 24, 16, 16, 14, False, 0.0), 1024, "vc1", vit=True),
    "clip-vit-b32": Architecture("clip-vit-b32", lambda: clip_vision_transformer(
        768, 12, 12, 32, 512), 512, "clip-vit", vit=True),
    "clip-vit-b16": Architecture("clip-vit-b16", lambda: clip_vision_transformer(
        768, 12, 12, 16, 512), 512, "clip-vit", vit=True),
    "clip-vit-l14": Architecture("clip-vit-l14", lambda: clip_vision_transformer(
        1024, 24, 16, 14, 768), 768, "clip-vit", vit=True),
    "vit-b16": Architecture("torchvision-vit-b16", torchvision_vit_b16, 768, "vit-b16", vit=True),
}
VIT_PRESETS = tuple(k for k, a in ARCHITECTURES.items() if a.vit)
RESNET_PRESETS = tuple(k for k, a in ARCHITECTURES.items() if not a.vit)


def randomize(model, seed):
    """Seeded random weights, BatchNorm statistics included (so no layer is an identity)."""
    torch = _torch()
    generator = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for module in model.modules():
            if isinstance(module, (torch.nn.Conv2d, torch.nn.Linear)):
                fan_in = module.weight[0].numel()
                module.weight.copy_(torch.randn(module.weight.shape, generator=generator)
                                    * math.sqrt(2.0 / fan_in))
                if module.bias is not None:
                    module.bias.copy_(torch.randn(module.bias.shape, generator=generator) * 0.01)
            elif isinstance(module, torch.nn.BatchNorm2d):
                c = module.num_features
                module.weight.copy_(0.5 + 0.5 * torch.rand(c, generator=generator))
                module.bias.copy_(0.1 * torch.randn(c, generator=generator))
                module.running_mean.copy_(0.1 * torch.randn(c, generator=generator))
                module.running_var.copy_(0.5 + torch.rand(c, generator=generator))
            elif isinstance(module, torch.nn.LayerNorm):
                c = module.normalized_shape[0]
                module.weight.copy_(0.8 + 0.4 * torch.rand(c, generator=generator))
                module.bias.copy_(0.05 * torch.randn(c, generator=generator))
        # Parameters outside Conv2d/Linear/norm layers: position and class embeddings, CLIP's
        # projection and packed attention projection, DINOv2's layer scales.
        for name, param in model.named_parameters():
            leaf = name.rsplit(".", 1)[-1]
            if leaf in ("positional_embedding", "pos_embed", "pos_embedding", "class_embedding",
                        "cls_token", "class_token"):
                param.copy_(torch.randn(param.shape, generator=generator) / param.shape[-1] ** 0.5)
            elif leaf in ("proj", "in_proj_weight"):
                param.copy_(torch.randn(param.shape, generator=generator)
                            * math.sqrt(1.0 / param.shape[-1 if leaf == "in_proj_weight" else 0]))
            elif leaf == "in_proj_bias":
                param.copy_(torch.randn(param.shape, generator=generator) * 0.01)
            elif leaf == "gamma":
                param.copy_(0.1 + 0.1 * torch.rand(param.shape, generator=generator))
    return model


def load_from_checkpoint(model, path):
    """Loads a state dict whose keys may carry a wrapper prefix (module.convnet., visual., ...)."""
    torch = _torch()
    state = torch.load(path, map_location="cpu")
    for key in ("vip", "r3m", "liv", "state_dict", "model"):
        if isinstance(state, dict) and key in state and isinstance(state[key], dict):
            state = state[key]
    wanted = set(model.state_dict().keys())
    best = None
    for prefix in ("", "module.convnet.", "convnet.", "module.model.visual.", "model.visual.",
                   "visual.", "module.", "backbone.", "encoder."):
        stripped = {k[len(prefix):]: v for k, v in state.items() if k.startswith(prefix)}
        if wanted <= set(stripped):
            best = {k: stripped[k] for k in wanted}
            break
    if best is None:
        raise ExportError(f"--checkpoint {path}: no key prefix maps it onto the architecture")
    model.load_state_dict(best)
    return model


def load_from_package(preset):
    """The model through its own package; raises ExportError if the package is missing."""
    try:
        if preset == "vip":
            from vip import load_vip  # noqa: PLC0415

            return load_vip().module.convnet
        if preset == "r3m":
            from r3m import load_r3m  # noqa: PLC0415

            return load_r3m("resnet50").module.convnet
        if preset == "liv":
            from liv import load_liv  # noqa: PLC0415

            return load_liv().module.model.visual.float()
        if preset == "clip-rn50":
            import clip  # noqa: PLC0415

            return clip.load("RN50", device="cpu", jit=False)[0].visual.float()
        if preset == "resnet50":
            import torchvision  # noqa: PLC0415

            model = torchvision.models.resnet50(
                weights=torchvision.models.ResNet50_Weights.IMAGENET1K_V2)
            model.fc = _torch().nn.Identity()
            return model
        if preset.startswith("dinov2-"):
            # torch.hub's copy of facebookresearch/dinov2, if it was fetched before (the hub
            # model's forward is the CLS token after the final norm); nothing is downloaded.
            torch = _torch()
            repo = os.path.join(torch.hub.get_dir(), "facebookresearch_dinov2_main")
            if not os.path.isdir(repo):
                raise ImportError(f"no torch.hub copy of facebookresearch/dinov2 in {repo}")
            return torch.hub.load(repo, "dinov2_" + preset.split("-")[1], source="local")
        if preset.startswith("vc1-"):
            from vc_models.models.vit import model_utils  # noqa: PLC0415

            name = model_utils.VC1_BASE_NAME if preset == "vc1-vitb" else model_utils.VC1_LARGE_NAME
            return model_utils.load_model(name)[0]
        if preset.startswith("clip-vit-"):
            import clip  # noqa: PLC0415

            name = {"clip-vit-b32": "ViT-B/32", "clip-vit-b16": "ViT-B/16",
                    "clip-vit-l14": "ViT-L/14"}[preset]
            return clip.load(name, device="cpu", jit=False)[0].visual.float()
        if preset == "vit-b16":
            import torchvision  # noqa: PLC0415

            model = torchvision.models.vit_b_16(
                weights=torchvision.models.ViT_B_16_Weights.IMAGENET1K_V1)
            model.heads = _torch().nn.Identity()
            return model
    except ImportError as e:
        raise ExportError(f"preset {preset}: its package is not installed ({e}); pass "
                          "--checkpoint FILE or --random-weights") from None
    except Exception as e:  # network or cache failures of the package's own loader
        raise ExportError(f"preset {preset}: the package could not load its weights ({e}); "
                          "pass --checkpoint FILE or --random-weights") from None
    raise ExportError(f"preset {preset}: unknown")


def build_model(args):
    architecture = ARCHITECTURES[args.preset]
    description, builder, dim = architecture.description, architecture.builder, architecture.dim
    if args.random_weights:
        model = randomize(builder(), args.seed)
        weights = f"random(seed={args.seed})"
    elif args.checkpoint:
        model = load_from_checkpoint(builder(), args.checkpoint)
        weights = f"checkpoint:{os.path.basename(args.checkpoint)}"
    else:
        model = load_from_package(args.preset)
        weights = "package"
    return model.eval(), description, dim, weights


# ----------------------------------------------------------------------------- ONNX


def remove_identity_nodes(model):
    """Rewrites away Identity nodes (OpenCV 4.6 dnn rejects those torch emits over shared
    initializers): an Identity of an initializer becomes a copy of that initializer, any other
    Identity is bypassed. Returns the number of nodes removed."""
    from onnx import numpy_helper  # noqa: PLC0415

    graph = model.graph
    initializers = {t.name: t for t in graph.initializer}
    graph_outputs = {o.name for o in graph.output}
    rename = {}
    removed = 0
    for node in list(graph.node):
        if node.op_type != "Identity":
            continue
        source, target = node.input[0], node.output[0]
        source = rename.get(source, source)
        if source in initializers:
            copy = numpy_helper.from_array(numpy_helper.to_array(initializers[source]), target)
            graph.initializer.append(copy)
            initializers[target] = copy
        elif target in graph_outputs:
            # Keep the graph output's name: make the producer write it directly.
            for producer in graph.node:
                for i, name in enumerate(producer.output):
                    if name == source:
                        producer.output[i] = target
            rename[source] = target
        else:
            rename[target] = source
        graph.node.remove(node)
        removed += 1
    for node in graph.node:
        for i, name in enumerate(node.input):
            while name in rename and rename[name] != name:
                name = rename[name]
            node.input[i] = name
    return removed


def export_torchscript(model, path, input_size):
    """Traces the model on a batch of two, freezes it and saves it; checks that the saved
    module takes another batch size and gives the eager model's embeddings. Returns the
    largest relative difference seen."""
    torch = _torch()
    generator = torch.Generator().manual_seed(0)
    with torch.no_grad(), warnings.catch_warnings():
        # Shapes read as Python numbers become constants: right here, the input size is fixed.
        warnings.simplefilter("ignore", torch.jit.TracerWarning)
        traced = torch.jit.trace(model, torch.rand(2, 3, input_size, input_size,
                                                   generator=generator), check_trace=False)
        frozen = torch.jit.freeze(traced.eval())
        torch.jit.save(frozen, str(path))
        loaded = torch.jit.load(str(path))
        probe = torch.rand(3, 3, input_size, input_size, generator=generator)
        ours, theirs = loaded(probe), model(probe)
    rel = float((ours - theirs).norm() / theirs.norm().clamp_min(1e-30))
    if ours.shape != theirs.shape or not rel < 1e-5:
        raise ExportError(f"TorchScript export of {path} differs from the eager model "
                          f"(shape {tuple(ours.shape)} vs {tuple(theirs.shape)}, rel {rel:.2e})")
    return rel


def export_onnx(model, path, input_size, opset):
    torch = _torch()
    import onnx  # noqa: PLC0415

    dummy = torch.zeros(1, 3, input_size, input_size)
    pools = [m for m in model.modules() if hasattr(m, "folded_constants")]
    with torch.no_grad():
        for pool in pools:
            pool.frozen = {k: v.detach().clone() for k, v in pool.folded_constants().items()}
        torch.onnx.export(model, dummy, str(path), input_names=["input"],
                          output_names=["embedding"], opset_version=opset,
                          dynamic_axes={"input": {0: "batch"}, "embedding": {0: "batch"}},
                          do_constant_folding=True)
    for pool in pools:
        pool.frozen = None
    graph = onnx.load(str(path))
    removed = remove_identity_nodes(graph)
    onnx.checker.check_model(graph)
    onnx.save(graph, str(path))
    return removed


# ----------------------------------------------------------------------------- parity


def natural_key(name):
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


def image_files(folder):
    files = [p for p in Path(folder).iterdir()
             if p.is_file() and p.suffix.lower() in (".png", ".jpg", ".jpeg")]
    if not files:
        raise ExportError(f"--parity-images {folder}: no .png/.jpg/.jpeg files")
    return sorted(files, key=lambda p: natural_key(p.name))


def decode_rgb(path):
    """uint8 HWC RGB, decoded by PIL (same libjpeg-turbo/libpng as OpenCV on Debian)."""
    import numpy as np  # noqa: PLC0415
    from PIL import Image  # noqa: PLC0415

    with Image.open(path) as image:
        return np.asarray(image.convert("RGB")).copy()


def torch_preprocess(rgb, preset):
    """The preset applied with torchvision, the reference pipeline (float, antialiased)."""
    torch = _torch()
    from torchvision.transforms import InterpolationMode  # noqa: PLC0415
    from torchvision.transforms import functional as F  # noqa: PLC0415

    x = torch.from_numpy(rgb).permute(2, 0, 1).float()
    scale = preset["scale"]
    x = x / 255.0 if abs(scale * 255.0 - 1.0) < 1e-6 else x * scale
    mode = (InterpolationMode.BICUBIC if preset["interpolation"] == "bicubic"
            else InterpolationMode.BILINEAR)
    size = preset["input_size"]
    if preset["resize"] == "squash":
        x = F.resize(x, [size, size], interpolation=mode, antialias=True)
    else:
        x = F.resize(x, preset["resize_size"], interpolation=mode, antialias=True)
        x = F.center_crop(x, [size, size])
    if preset["bgr"]:
        x = x.flip(0)
    mean = torch.tensor(preset["mean"]).view(3, 1, 1)
    std = torch.tensor(preset["std"]).view(3, 1, 1)
    if preset["bgr"]:
        mean, std = mean.flip(0), std.flip(0)
    return (x - mean) / std


def run_uvd(uvd, *args):
    result = subprocess.run([uvd, *args], capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise ExportError(f"{uvd} {' '.join(args)} failed ({result.returncode}): "
                          f"{result.stderr.strip()}")
    return result.stdout


def uvd_preset(uvd, name):
    for preset in json.loads(run_uvd(uvd, "preprocess", "--list-presets")):
        if preset["name"] == name:
            return preset
    raise ExportError(f"{uvd}: has no preset '{name}'")


def parity(args, model, encoder_spec, preset_name):
    """Embeds the same decoded images with torch and with `uvd embed`; returns the report."""
    torch = _torch()
    import numpy as np  # noqa: PLC0415

    files = image_files(args.parity_images)
    preset = uvd_preset(args.uvd, preset_name)
    with tempfile.TemporaryDirectory() as tmp:
        ours_path = os.path.join(tmp, "ours.npy")
        run_uvd(args.uvd, "embed", "--encoder", encoder_spec, "--frames",
                str(args.parity_images), "--out", ours_path, "--quiet")
        ours = np.load(ours_path)
        # The resize alone, in 0..255 units: the preset without scale and normalisation.
        raw = dict(preset, scale=1.0, mean=[0.0, 0.0, 0.0], std=[1.0, 1.0, 1.0], bgr=False)
        raw_ours_path = os.path.join(tmp, "raw.npy")
        run_uvd(args.uvd, "preprocess", "--preset", json.dumps({k: raw[k] for k in raw
                                                                  if k != "name"}),
                "--frames", str(args.parity_images), "--out", raw_ours_path)
        raw_ours = np.load(raw_ours_path)
    rows = []
    resize_max = 0.0
    with torch.no_grad():
        for i, path in enumerate(files):
            rgb = decode_rgb(path)
            theirs = model(torch_preprocess(rgb, preset)[None]).numpy()[0]
            rel = float(np.linalg.norm(ours[i] - theirs) / max(np.linalg.norm(theirs), 1e-30))
            raw_theirs = torch_preprocess(rgb, raw).numpy()
            diff = float(np.abs(raw_ours[i] - raw_theirs).max())
            resize_max = max(resize_max, diff)
            rows.append({"file": path.name, "size": f"{rgb.shape[1]}x{rgb.shape[0]}",
                         "rel_l2": rel, "resize_max_abs_diff": diff,
                         "norm": float(np.linalg.norm(theirs))})
    return {"preset": preset_name, "images": len(files), "rows": rows,
            "max_rel_l2": max(r["rel_l2"] for r in rows), "resize_max_abs_diff": resize_max}


# ----------------------------------------------------------------------------- benchmark


def bench_torch(model, input_size, batch_sizes, threads, seconds):
    """Frames per second of the torch model on random inputs (what uvd's benchmark compares)."""
    torch = _torch()
    torch.set_num_threads(threads)
    results = {}
    with torch.no_grad():
        for batch in batch_sizes:
            x = torch.rand(batch, 3, input_size, input_size)
            model(x)  # warm-up
            frames, start = 0, time.perf_counter()
            while True:
                model(x)
                frames += batch
                elapsed = time.perf_counter() - start
                if elapsed >= seconds:
                    break
            results[str(batch)] = frames / elapsed
    return results


# ----------------------------------------------------------------------------- main


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--preset", required=True, help=" | ".join(ARCHITECTURES))
    parser.add_argument("--preprocess",
                        help="uvd preset to write in the sidecar instead of the model's own "
                             "(e.g. dinov2-native)")
    parser.add_argument("--squash", action="store_true",
                        help="use the '-squash' variant (frames squashed to 224x224)")
    parser.add_argument("--format", choices=("onnx", "torchscript"),
                        help="default: onnx for ResNets, torchscript for ViTs")
    parser.add_argument("--out", help="model path to write (the sidecar goes next to it, .json)")
    weights = parser.add_mutually_exclusive_group()
    weights.add_argument("--random-weights", action="store_true",
                         help="seeded random weights of the same architecture (tests)")
    weights.add_argument("--checkpoint", help="state dict file with the real weights")
    parser.add_argument("--seed", type=int, default=0, help="seed for --random-weights")
    parser.add_argument("--opset", type=int, default=13, help="ONNX opset")
    parser.add_argument("--parity-images", help="folder of PNG/JPEG images for the parity report")
    parser.add_argument("--uvd", help="the uvd binary (needed for the parity report)")
    parser.add_argument("--max-rel-err", type=float,
                        help="fail (exit 1) if a parity embedding's relative L2 error exceeds it")
    parser.add_argument("--max-resize-diff", type=float,
                        help="fail (exit 1) if the resize differs from torchvision by more "
                             "(0..255 units)")
    parser.add_argument("--report", help="write the parity report as JSON here")
    parser.add_argument("--bench-torch", metavar="BATCHES",
                        help="print torch frames/s as JSON for these batch sizes, e.g. 1,16")
    parser.add_argument("--bench-threads", type=int, default=os.cpu_count() or 1,
                        help="torch threads for --bench-torch")
    parser.add_argument("--bench-seconds", type=float, default=3.0,
                        help="time per batch size for --bench-torch")
    args = parser.parse_args(argv)
    if args.preset not in ARCHITECTURES:
        raise ExportError(f"--preset {args.preset}: unknown; choose from "
                          + ", ".join(ARCHITECTURES))
    architecture = ARCHITECTURES[args.preset]
    if args.format is None:
        args.format = "torchscript" if architecture.vit else "onnx"
    if architecture.vit and args.format == "onnx":
        raise ExportError(
            f"--preset {args.preset} is a Vision Transformer: OpenCV 4.6 dnn cannot import "
            "ViT ONNX exports (its Expand layer rejects the broadcast of the class token). "
            "Export it as TorchScript (the default for ViTs) and load it as torchscript:PATH")
    if not args.out and not args.bench_torch:
        raise ExportError("--out is required unless --bench-torch is given")
    if args.parity_images and not args.uvd:
        raise ExportError("--parity-images needs --uvd (the uvd binary)")
    return args


def main(argv):
    args = parse_args(argv)
    model, description, dim, weights = build_model(args)
    preset_name = (args.preprocess or ARCHITECTURES[args.preset].preset) + (
        "-squash" if args.squash else "")
    input_size = 224

    if args.bench_torch:
        batches = [int(b) for b in args.bench_torch.split(",")]
        print(json.dumps({"preset": args.preset, "threads": args.bench_threads,
                          "frames_per_second": bench_torch(model, input_size, batches,
                                                           args.bench_threads,
                                                           args.bench_seconds)}))
        if not args.out:
            return 0

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    sidecar = {
        "preset": preset_name,
        "input_size": input_size,
        "input": "input",
        "output": "embedding",
        "dim": dim,
        "architecture": description,
        "weights": weights,
        "exported_by": "deploy/export_encoder.py",
        "torch": _torch().__version__,
        "format": args.format,
    }
    if args.format == "onnx":
        removed = export_onnx(model, out, input_size, args.opset)
        sidecar["opset"] = args.opset
        done = f"{removed} Identity nodes rewritten, onnx.checker ok"
    else:
        rel = export_torchscript(model, out, input_size)
        done = f"traced and frozen, reloaded output vs eager rel {rel:.1e}"
    sidecar_path = out.with_suffix(".json")
    sidecar_path.write_text(json.dumps(sidecar, indent=2) + "\n")
    print(f"exported {out} ({out.stat().st_size / 1e6:.1f} MB, {done}) and {sidecar_path}",
          file=sys.stderr)

    if not args.parity_images:
        return 0
    report = parity(args, model, f"{args.format}:{out}", preset_name)
    if args.report:
        Path(args.report).write_text(json.dumps(report, indent=2) + "\n")
    print(f"parity on {report['images']} images, preset {preset_name}:", file=sys.stderr)
    print(f"  {'file':<24} {'size':>10} {'rel L2':>10} {'resize max':>11} {'|e|':>10}",
          file=sys.stderr)
    for row in report["rows"]:
        print(f"  {row['file']:<24} {row['size']:>10} {row['rel_l2']:>10.2e} "
              f"{row['resize_max_abs_diff']:>11.2e} {row['norm']:>10.3g}", file=sys.stderr)
    print(f"  max relative L2 error {report['max_rel_l2']:.3e}; resize max |diff| vs "
          f"torchvision {report['resize_max_abs_diff']:.3e} (0..255 units)", file=sys.stderr)
    failed = False
    if args.max_rel_err is not None and report["max_rel_l2"] > args.max_rel_err:
        print(f"FAIL: relative L2 error {report['max_rel_l2']:.3e} > {args.max_rel_err}",
              file=sys.stderr)
        failed = True
    if args.max_resize_diff is not None and report["resize_max_abs_diff"] > args.max_resize_diff:
        print(f"FAIL: resize difference {report['resize_max_abs_diff']:.3e} > "
              f"{args.max_resize_diff}", file=sys.stderr)
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except ExportError as error:
        print(f"export_encoder: error: {error}", file=sys.stderr)
        sys.exit(2)
