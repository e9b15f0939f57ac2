#!/usr/bin/python3
"""Unit tests of deploy/export_encoder.py: refusals with clear messages, the Identity rewrite
OpenCV 4.6 needs, and checkpoint loading with wrapper prefixes."""

import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import onnx
import torch
from onnx import TensorProto, helper, numpy_helper

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "deploy", "export_encoder.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import export_encoder  # noqa: E402


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          check=False)


class Refusals(unittest.TestCase):
    def test_vit_as_onnx_fails_with_a_clear_message(self):
        result = run_script("--preset", "clip-vit-b16", "--format", "onnx", "--random-weights",
                            "--out", "/tmp/x.onnx")
        self.assertEqual(result.returncode, 2)
        self.assertIn("Vision Transformer", result.stderr)
        self.assertIn("Expand", result.stderr)
        self.assertIn("torchscript:PATH", result.stderr)
        self.assertNotIn("Traceback", result.stderr)

    def test_missing_vit_package_points_to_the_alternatives(self):
        result = run_script("--preset", "vc1-vitb", "--out", "/tmp/x.pt")
        self.assertEqual(result.returncode, 2)
        self.assertIn("package is not installed", result.stderr)
        self.assertNotIn("Traceback", result.stderr)

    def test_unknown_preset(self):
        result = run_script("--preset", "alexnet", "--random-weights", "--out", "/tmp/x.onnx")
        self.assertEqual(result.returncode, 2)
        self.assertIn("--preset alexnet: unknown", result.stderr)
        self.assertNotIn("Traceback", result.stderr)

    def test_missing_package_points_to_the_alternatives(self):
        # Debian has no `vip` package: the script must say what to do instead.
        result = run_script("--preset", "vip", "--out", "/tmp/x.onnx")
        self.assertEqual(result.returncode, 2)
        self.assertIn("package is not installed", result.stderr)
        self.assertIn("--random-weights", result.stderr)

    def test_parity_needs_the_binary(self):
        result = run_script("--preset", "r3m", "--random-weights", "--out", "/tmp/x.onnx",
                            "--parity-images", "/tmp")
        self.assertEqual(result.returncode, 2)
        self.assertIn("--uvd", result.stderr)


class IdentityRewrite(unittest.TestCase):
    def test_identities_over_initializers_and_outputs_disappear(self):
        weight = numpy_helper.from_array(np.arange(6, dtype=np.float32).reshape(2, 3), "w")
        nodes = [
            helper.make_node("Identity", ["w"], ["w_shared"]),  # what torch emits
            helper.make_node("MatMul", ["x", "w_shared"], ["y"]),
            helper.make_node("Identity", ["y"], ["z"]),
            helper.make_node("Relu", ["z"], ["r"]),
            helper.make_node("Identity", ["r"], ["out"]),  # a graph output
        ]
        graph = helper.make_graph(
            nodes, "g", [helper.make_tensor_value_info("x", TensorProto.FLOAT, [1, 2])],
            [helper.make_tensor_value_info("out", TensorProto.FLOAT, [1, 3])], [weight])
        model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)])
        removed = export_encoder.remove_identity_nodes(model)
        self.assertEqual(removed, 3)
        self.assertFalse([n for n in model.graph.node if n.op_type == "Identity"])
        onnx.checker.check_model(model)
        matmul, relu = model.graph.node
        self.assertEqual(list(matmul.input), ["x", "w_shared"])
        self.assertIn("w_shared", {t.name for t in model.graph.initializer})
        self.assertEqual(list(relu.input), ["y"])
        self.assertEqual(list(relu.output), ["out"])
        self.assertEqual(model.graph.output[0].name, "out")


class Checkpoints(unittest.TestCase):
    def test_wrapper_prefixes_are_stripped(self):
        source = export_encoder.randomize(export_encoder.ARCHITECTURES["r3m"].builder(), seed=5)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "r3m.pt")
            torch.save({"r3m": {"module.convnet." + k: v for k, v in source.state_dict().items()}},
                       path)
            loaded = export_encoder.load_from_checkpoint(
                export_encoder.ARCHITECTURES["r3m"].builder(), path)
            for key, value in source.state_dict().items():
                self.assertTrue(torch.equal(value, loaded.state_dict()[key]), key)
            torch.save({"unrelated": torch.zeros(3)}, path)
            with self.assertRaises(export_encoder.ExportError):
                export_encoder.load_from_checkpoint(export_encoder.ARCHITECTURES["r3m"].builder(), path)


class VitStateDicts(unittest.TestCase):
    """The ViTs take the real checkpoints' keys and shapes, so --checkpoint loads them."""

    def test_dinov2_keys_and_shapes(self):
        # facebookresearch/dinov2 DinoVisionTransformer (vit_base, patch 14, img_size 518).
        state = export_encoder.ARCHITECTURES["dinov2-vitb14"].builder().state_dict()
        self.assertEqual(tuple(state["pos_embed"].shape), (1, 37 * 37 + 1, 768))
        self.assertEqual(tuple(state["patch_embed.proj.weight"].shape), (768, 3, 14, 14))
        block = sorted(k[len("blocks.11."):] for k in state if k.startswith("blocks.11."))
        self.assertEqual(block, sorted(
            ["attn.proj.bias", "attn.proj.weight", "attn.qkv.bias", "attn.qkv.weight",
             "ls1.gamma", "ls2.gamma", "mlp.fc1.bias", "mlp.fc1.weight", "mlp.fc2.bias",
             "mlp.fc2.weight", "norm1.bias", "norm1.weight", "norm2.bias", "norm2.weight"]))
        self.assertNotIn("blocks.12.norm1.weight", state)

    def test_clip_vit_keys_and_shapes(self):
        # openai/CLIP model.py VisionTransformer for ViT-B/32.
        state = export_encoder.ARCHITECTURES["clip-vit-b32"].builder().state_dict()
        self.assertEqual(tuple(state["conv1.weight"].shape), (768, 3, 32, 32))
        self.assertEqual(tuple(state["positional_embedding"].shape), (50, 768))
        self.assertEqual(tuple(state["proj"].shape), (768, 512))
        for key in ("class_embedding", "ln_pre.weight", "ln_post.bias",
                    "transformer.resblocks.11.attn.in_proj_weight",
                    "transformer.resblocks.11.attn.out_proj.weight",
                    "transformer.resblocks.11.mlp.c_fc.weight",
                    "transformer.resblocks.11.mlp.c_proj.bias", "transformer.resblocks.11.ln_2.bias"):
            self.assertIn(key, state)

    def test_a_dinov2_checkpoint_with_extra_keys_and_a_prefix_loads(self):
        architecture = export_encoder.ARCHITECTURES["dinov2-vitb14"]
        source = export_encoder.randomize(architecture.builder(), seed=2)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "dinov2.pth")
            state = {"backbone." + k: v for k, v in source.state_dict().items()}
            state["backbone.mask_token"] = torch.zeros(1, 768)
            torch.save(state, path)
            loaded = export_encoder.load_from_checkpoint(architecture.builder(), path).eval()
        x = torch.rand(2, 3, 224, 224)
        with torch.no_grad():
            self.assertTrue(torch.equal(loaded(x), source.eval()(x)))


class ClipAttentionPool(unittest.TestCase):
    def test_the_4d_rewrite_equals_clips_attention_pooling(self):
        model = export_encoder.randomize(export_encoder.clip_modified_resnet(), seed=1).eval()
        pool = model.attnpool
        x = torch.randn(3, 2048, 7, 7)

        def clip_reference(x):  # CLIP model.py AttentionPool2d.forward
            x = x.flatten(start_dim=2).permute(2, 0, 1)
            x = torch.cat([x.mean(dim=0, keepdim=True), x], dim=0)
            x = x + pool.positional_embedding[:, None, :]
            out, _ = torch.nn.functional.multi_head_attention_forward(
                query=x[:1], key=x, value=x, embed_dim_to_check=x.shape[-1],
                num_heads=pool.num_heads, q_proj_weight=pool.q_proj.weight,
                k_proj_weight=pool.k_proj.weight, v_proj_weight=pool.v_proj.weight,
                in_proj_weight=None,
                in_proj_bias=torch.cat([pool.q_proj.bias, pool.k_proj.bias, pool.v_proj.bias]),
                bias_k=None, bias_v=None, add_zero_attn=False, dropout_p=0,
                out_proj_weight=pool.c_proj.weight, out_proj_bias=pool.c_proj.bias,
                use_separate_proj_weight=True, training=False, need_weights=False)
            return out.squeeze(0)

        with torch.no_grad():
            ours, reference = pool(x), clip_reference(x)
        self.assertLess(float((ours - reference).norm() / reference.norm()), 1e-5)
        # Same parameter names as CLIP's visual.attnpool, so real weights load unchanged.
        self.assertEqual(sorted(k for k in pool.state_dict()),
                         sorted(["positional_embedding"] + [f"{p}_proj.{t}" for p in "kqvc"
                                                            for t in ("weight", "bias")]))


class Presets(unittest.TestCase):
    def test_torch_preprocessing_of_a_constant_image(self):
        preset = {"resize": "shorter_side_crop", "resize_size": 256, "input_size": 224,
                  "interpolation": "bilinear", "bgr": False, "scale": 1 / 255.0,
                  "mean": [0.485, 0.456, 0.406], "std": [0.229, 0.224, 0.225]}
        image = np.full((300, 400, 3), 128, dtype=np.uint8)
        x = export_encoder.torch_preprocess(image, preset)
        self.assertEqual(tuple(x.shape), (3, 224, 224))
        self.assertAlmostEqual(float(x[0, 10, 10]), (128 / 255 - 0.485) / 0.229, places=5)

    def test_natural_order(self):
        names = ["f10.png", "f2.png", "f1.png"]
        self.assertEqual(sorted(names, key=export_encoder.natural_key),
                         ["f1.png", "f2.png", "f10.png"])


if __name__ == "__main__":
    unittest.main()
