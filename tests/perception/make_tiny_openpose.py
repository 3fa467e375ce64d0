#!/usr/bin/env python3
"""Writes tiny ONNX networks with OpenPose's output layout, so that the real cv::dnn loading
and decoding path of act::perception::OpenPoseDetector is tested without OpenPose weights.

Each network is one 8x8 convolution with stride 8 (OpenPose's output is at 1/8 of the
input): output channel c of a cell copies input pixel (dy, dx) = divmod(c, 8) of the B
plane of its 8x8 block, so a test image can spell out any heatmaps and PAFs it wants:
heatmap = byte / 255 and PAF = 2 * byte / 255 - 1 (blobFromImage scale 1/255, mean 0).

usage: make_tiny_openpose.py OUT_DIR   (writes tiny_openpose_coco.onnx, _mpi.onnx, _bad.onnx)
"""
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def model(channels, heatmaps, path):
    w = np.zeros((channels, 3, 8, 8), dtype=np.float32)
    b = np.zeros((channels,), dtype=np.float32)
    for c in range(channels):
        dy, dx = divmod(c, 8)
        paf = c >= heatmaps
        w[c, 0, dy, dx] = 2.0 if paf else 1.0
        b[c] = -1.0 if paf else 0.0
    x = helper.make_tensor_value_info("image", TensorProto.FLOAT, ["N", 3, "H", "W"])
    y = helper.make_tensor_value_info("net_output", TensorProto.FLOAT, ["N", channels, "h", "w"])
    conv = helper.make_node("Conv", ["image", "W", "B"], ["net_output"], kernel_shape=[8, 8], strides=[8, 8])
    graph = helper.make_graph([conv], "tiny_openpose", [x], [y],
                              [numpy_helper.from_array(w, "W"), numpy_helper.from_array(b, "B")])
    m = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)], producer_name="act-tests")
    m.ir_version = 7
    onnx.checker.check_model(m)
    onnx.save(m, path)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    model(57, 19, os.path.join(out, "tiny_openpose_coco.onnx"))
    model(44, 16, os.path.join(out, "tiny_openpose_mpi.onnx"))
    model(50, 19, os.path.join(out, "tiny_openpose_bad.onnx"))


if __name__ == "__main__":
    main()
