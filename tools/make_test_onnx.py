#!/usr/bin/env python3
"""Writes the tiny YOLO-shaped ONNX fixtures of tests/unit/vision/CnnDetectorTest.cpp.

Each model maps a 1x3x320x320 input to a known detection tensor, so that the C++ decoding
(layout, letterbox geometry, score, NMS, class map) can be checked exactly:

    input -> GlobalMaxPool -> 1x1 Conv -> Reshape -> output

The 1x1 convolution's bias holds the boxes; its weights make the scores proportional to the
brightest input value, so a white image gives the scores below and a black image gives none.

  tiny-yolo-rows.onnx     [1, N, 5 + C] (YOLOv5 style: cx, cy, w, h, objectness, C class probs)
  tiny-yolo-columns.onnx  [1, 4 + C, N] (YOLOv8 style: cx, cy, w, h, C class scores)
  tiny-yolo.names         the C = 4 class names

Boxes are in network-input pixels of a 640x480 image letterboxed into 320x320 (scale 0.5, 40 px
of padding at the top). Needs python3-onnx (Debian), a development tool only:
    python3 tools/make_test_onnx.py tests/data
"""
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper

INPUT = 320
NAMES = ["cup", "sports ball", "laser", "person"]

# (cx, cy, w, h) in input pixels, objectness, class index, class probability.
# Image boxes (x, y, w, h) in the comments: x_in = x / 2, y_in = y / 2 + 40.
CANDIDATES = [
    ((75.0, 110.0, 50.0, 40.0), 0.9, 0, 0.95),   # cup (100, 100, 100, 80): score 0.855
    ((77.0, 110.0, 50.0, 42.0), 0.8, 0, 0.9),    # the same cup again, weaker: removed by NMS
    ((220.0, 210.0, 40.0, 40.0), 0.7, 1, 1.0),   # sports ball (400, 300, 80, 80): score 0.7
    ((200.0, 165.0, 100.0, 200.0), 0.9, 3, 0.9),  # person: not in the class map, ignored
    ((77.5, 107.5, 5.0, 5.0), 0.6, 2, 1.0),      # laser (150, 130, 10, 10): score 0.6, the best
    ((252.5, 92.5, 5.0, 5.0), 0.5, 2, 0.8),      # a weaker laser elsewhere: score 0.4
    ((15.0, 55.0, 20.0, 20.0), 0.3, 0, 0.5),     # cup below the 0.25 score threshold: 0.15
]


def rows_tensor():
    """[N, 5 + C]; the entries that scale with the input brightness are flagged."""
    values = np.zeros((len(CANDIDATES), 5 + len(NAMES)), dtype=np.float32)
    scaled = np.zeros_like(values, dtype=bool)
    for i, (box, objectness, cls, prob) in enumerate(CANDIDATES):
        values[i, 0:4] = box
        values[i, 4] = objectness
        values[i, 5 + cls] = prob
        scaled[i, 4] = True
    return values, scaled


def columns_tensor():
    """[4 + C, N] without objectness: the class score is objectness x probability."""
    values = np.zeros((4 + len(NAMES), len(CANDIDATES)), dtype=np.float32)
    scaled = np.zeros_like(values, dtype=bool)
    for i, (box, objectness, cls, prob) in enumerate(CANDIDATES):
        values[0:4, i] = box
        values[4 + cls, i] = objectness * prob
        scaled[4 + cls, i] = True
    return values, scaled


def model(values, scaled):
    flat = values.reshape(-1)
    count = flat.size
    # out = bias + W . max(input per channel); scaled entries get value / 3 per channel and no
    # bias, the others a bias only.
    weights = np.zeros((count, 3, 1, 1), dtype=np.float32)
    bias = flat.copy()
    scaled_flat = scaled.reshape(-1)
    weights[scaled_flat, :, 0, 0] = (flat[scaled_flat] / 3.0)[:, None]
    bias[scaled_flat] = 0.0
    shape = np.array([1, *values.shape], dtype=np.int64)
    graph = helper.make_graph(
        [
            helper.make_node("GlobalMaxPool", ["images"], ["pooled"]),
            helper.make_node("Conv", ["pooled", "W", "B"], ["flat"], kernel_shape=[1, 1]),
            helper.make_node("Reshape", ["flat", "shape"], ["output"]),
        ],
        "tiny_yolo",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, INPUT, INPUT])],
        [helper.make_tensor_value_info("output", TensorProto.FLOAT, [int(d) for d in shape])],
        initializer=[
            helper.make_tensor("W", TensorProto.FLOAT, weights.shape, weights.reshape(-1)),
            helper.make_tensor("B", TensorProto.FLOAT, bias.shape, bias),
            helper.make_tensor("shape", TensorProto.INT64, shape.shape, shape),
        ],
    )
    m = helper.make_model(graph, producer_name="lasergrasp make_test_onnx.py",
                          opset_imports=[helper.make_opsetid("", 11)])
    m.ir_version = 7  # what OpenCV 4.6's importer was written against
    onnx.checker.check_model(m)
    return m


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else "tests/data"
    os.makedirs(out_dir, exist_ok=True)
    onnx.save(model(*rows_tensor()), os.path.join(out_dir, "tiny-yolo-rows.onnx"))
    onnx.save(model(*columns_tensor()), os.path.join(out_dir, "tiny-yolo-columns.onnx"))
    with open(os.path.join(out_dir, "tiny-yolo.names"), "w") as f:
        f.write("\n".join(NAMES) + "\n")


if __name__ == "__main__":
    main()
