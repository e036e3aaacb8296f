#!/usr/bin/env python3
"""Writes tests/data/tiny_replay: a 2-second session in REPLAY_FORMAT.md, made without
any Wayword code (plain Python, its own PNG writer), so the reader is tested on a
directory this project did not write. Formatting mimics the TUM RGB-D files
(comment headers, unsynchronised depth and colour stamps, 6-decimal timestamps).

    python3 tests/data/make_tiny_replay.py [OUT_DIR]
"""
import math
import os
import struct
import sys
import zlib

RGB_W, RGB_H = 64, 48
DEPTH_W, DEPTH_H = 32, 24
T0 = 1305031102.175304


def png(path, width, height, rows, bit_depth, colour_type):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + row for row in rows)
    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def rgb_rows(k):
    rows = []
    for v in range(RGB_H):
        row = bytearray()
        for u in range(RGB_W):
            # A dark word-like bar on a light plate that moves with the frame index.
            ink = 20 <= v < 28 and (u + 3 * k) % 16 < 10
            row += bytes((40, 40, 40) if ink else ((u * 4) % 256, (v * 5) % 256, (k * 20 + 128) % 256))
        rows.append(bytes(row))
    return rows


def depth_rows(k):
    rows = []
    for v in range(DEPTH_H):
        row = bytearray()
        for u in range(DEPTH_W):
            metres = 1.5 + 0.01 * u + 0.02 * k
            raw = 0 if (u + v) % 11 == 0 else int(round(metres * 5000))  # 0 = no reading
            row += struct.pack(">H", raw)
        rows.append(bytes(row))
    return rows


def pose(t):
    # Walking along x at 0.5 m/s, yawing slowly; camera looks along +x (optical z).
    yaw = 0.1 * t
    # R_world_camera = Rz(yaw) * R0 where R0 maps optical (x right, y down, z fwd) to world x fwd, z up.
    r0 = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    c, s = math.cos(yaw), math.sin(yaw)
    rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    r = [[sum(rz[i][k] * r0[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    w = math.sqrt(max(0.0, 1 + r[0][0] + r[1][1] + r[2][2])) / 2
    x = (r[2][1] - r[1][2]) / (4 * w)
    y = (r[0][2] - r[2][0]) / (4 * w)
    z = (r[1][0] - r[0][1]) / (4 * w)
    return (0.5 * t, 0.02 * math.sin(2 * t), 1.4 + 0.01 * math.sin(11 * t)), (x, y, z, w)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "tiny_replay")
    os.makedirs(os.path.join(out, "rgb"), exist_ok=True)
    os.makedirs(os.path.join(out, "depth"), exist_ok=True)

    with open(os.path.join(out, "rgb.txt"), "w") as f:
        f.write("# color images\n# file: 'tiny_replay'\n# timestamp filename\n")
        for k in range(10):
            t = T0 + 0.2 * k
            name = "rgb/%.6f.png" % t
            png(os.path.join(out, name), RGB_W, RGB_H, rgb_rows(k), 8, 2)
            f.write("%.6f %s\n" % (t, name))
    with open(os.path.join(out, "depth.txt"), "w") as f:
        f.write("# depth maps\n# file: 'tiny_replay'\n# timestamp filename\n")
        for k in range(10):
            t = T0 + 0.2 * k + 0.013
            name = "depth/%.6f.png" % t
            png(os.path.join(out, name), DEPTH_W, DEPTH_H, depth_rows(k), 16, 0)
            f.write("%.6f %s\n" % (t, name))
    with open(os.path.join(out, "odometry.txt"), "w") as f:
        f.write("# VIO T_world_camera\n# timestamp tx ty tz qx qy qz qw\n")
        for k in range(60):
            t = k / 30.0
            (tx, ty, tz), (qx, qy, qz, qw) = pose(t)
            f.write("%.6f %.4f %.4f %.4f %.6f %.6f %.6f %.6f\n" % (T0 + t, tx * 1.01, ty, tz, qx, qy, qz, qw))
    with open(os.path.join(out, "groundtruth.txt"), "w") as f:
        f.write("# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n")
        for k in range(60):
            t = k / 30.0
            (tx, ty, tz), (qx, qy, qz, qw) = pose(t)
            f.write("%.6f  %.4f  %.4f  %.4f  %.6f  %.6f  %.6f  %.6f\n" % (T0 + t, tx, ty, tz, qx, qy, qz, qw))
    with open(os.path.join(out, "imu.txt"), "w") as f:
        f.write("# timestamp ax ay az gx gy gz\n")
        for k in range(400):
            t = k / 200.0
            f.write("%.6f %.5f %.5f %.5f %.6f %.6f %.6f\n" % (T0 + t, 0.01 * math.sin(t), -9.80665, 0.02, 0.0, 0.1, 0.001 * k % 3))
    with open(os.path.join(out, "lexicon.txt"), "w") as f:
        for word in "FOUR SCORE AND SEVEN YEARS AGO OUR FATHERS BROUGHT FORTH THIS CONTINENT NEW NATION CONCEIVED LIBERTY DEDICATED THE PROPOSITION THAT ALL MEN ARE CREATED EQUAL".split():
            f.write(word + "\n")
        f.write("ROOM 213\n")
    with open(os.path.join(out, "words.txt"), "w") as f:
        f.write("# t TEXT u0 v0 u1 v1 u2 v2 u3 v3\n")
        f.write("%.6f FOUR 10 20 40 20 40 28 10 28\n" % T0)
        f.write("%.6f ROOM_213 12.5 20 44.5 20.25 44 28 12 28\n" % (T0 + 0.2))
    with open(os.path.join(out, "landmarks_gt.txt"), "w") as f:
        f.write("# TEXT x y z nx ny nz w h\n")
        f.write("FOUR 2.0 0.0 1.5 -1 0 0 0.4 0.12\n")
        f.write("ROOM_213 3.0 0.5 1.6 -1 0 0 0.5 0.1\n")
    with open(os.path.join(out, "calibration.yaml"), "w") as f:
        f.write("""%YAML:1.0
---
# Intrinsics of a 64x48 colour camera and a 32x24 depth camera.
rgb:
   width: 64
   height: 48
   fx: 52.5
   fy: 52.5
   cx: 31.5
   cy: 23.5
   distortion: [ 0.1, -0.05, 0., 0., 0.01 ]
depth:
   width: 32
   height: 24
   fx: 26.0
   fy: 26.0
   cx: 15.5
   cy: 11.5
   scale: 5000.
T_rgb_depth: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0.025, 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]
T_camera_imu: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 0., -1., 0., 0.01, 0., 0., -1., 0.002, 1., 0., 0., -0.005, 0., 0., 0., 1. ]
""")


if __name__ == "__main__":
    main()
