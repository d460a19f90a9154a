#!/usr/bin/env python3
"""Writes the small seed inputs of fuzz/corpus/<target>/ (run from anywhere; overwrites them).

Tiny valid files of every format a reader takes, so that the fuzzers start from each code path
(the repository's real captures are megabytes: slow seeds). The larger real inputs that are small
enough are referenced as seed folders in fuzz/targets.txt instead of copied.
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def put(target, name, data):
    os.makedirs(os.path.join(HERE, target), exist_ok=True)
    with open(os.path.join(HERE, target, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


# A 3x2 organized cloud with one hole, in front of the camera.
POINTS = [(-0.1, -0.05, 0.8), (0.0, -0.05, 0.81), (0.1, -0.05, float("nan")),
          (-0.1, 0.05, 0.79), (0.0, 0.05, 0.8), (0.1, 0.05, 0.82)]


def pcd_header(fields, size, typ, width, height, data):
    return (f"# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS {fields}\n"
            f"SIZE {size}\nTYPE {typ}\nCOUNT {' '.join('1' for _ in fields.split())}\n"
            f"WIDTH {width}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\n"
            f"POINTS {width * height}\nDATA {data}\n")


def lzf_literals(raw):
    """LZF with literal runs only (a valid stream PCL's decompressor reads)."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def pcd_seeds():
    ascii_rows = "".join(f"{x} {y} {z}\n" for x, y, z in POINTS)
    put("pcd", "organized_ascii.pcd", pcd_header("x y z", "4 4 4", "F F F", 3, 2, "ascii") + ascii_rows)
    put("pcd", "unorganized_ascii_rgb.pcd",
        pcd_header("x y z rgb", "4 4 4 4", "F F F F", 6, 1, "ascii") +
        "".join(f"{x} {y} {z} 4.2108e+06\n" for x, y, z in POINTS))
    binary = b"".join(struct.pack("<fff", *p) for p in POINTS)
    put("pcd", "organized_binary.pcd",
        pcd_header("x y z", "4 4 4", "F F F", 3, 2, "binary").encode() + binary)
    # binary_compressed: each field's values together (x..., y..., z...), LZF-compressed, behind
    # the compressed and the raw size.
    soa = b"".join(struct.pack("<" + "f" * len(POINTS), *[p[k] for p in POINTS]) for k in range(3))
    packed = lzf_literals(soa)
    put("pcd", "organized_binary_compressed.pcd",
        pcd_header("x y z", "4 4 4", "F F F", 3, 2, "binary_compressed").encode() +
        struct.pack("<II", len(packed), len(soa)) + packed)


def png(width, height, depth16):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    rows = b"".join(b"\0" + b"".join(struct.pack(">H", v) for v in depth16[r * width:(r + 1) * width])
                    for r in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def tiff(width, height, depth16):
    """A little-endian baseline TIFF: one strip of 16-bit grey."""
    pixels = b"".join(struct.pack("<H", v) for v in depth16)
    entries = [(256, 3, 1, width), (257, 3, 1, height), (258, 3, 1, 16), (259, 3, 1, 1),
               (262, 3, 1, 1), (273, 4, 1, 0), (277, 3, 1, 1), (278, 3, 1, height),
               (279, 4, 1, len(pixels)), (284, 3, 1, 1)]
    ifd_offset = 8
    data_offset = ifd_offset + 2 + 12 * len(entries) + 4
    ifd = struct.pack("<H", len(entries))
    for tag, typ, count, value in entries:
        if tag == 273:
            value = data_offset
        ifd += struct.pack("<HHI", tag, typ, count) + (
            struct.pack("<HH", value, 0) if typ == 3 else struct.pack("<I", value))
    return b"II*\0" + struct.pack("<I", ifd_offset) + ifd + struct.pack("<I", 0) + pixels


def image_seeds():
    depth = [800, 810, 0, 790, 800, 820, 805, 0, 0, 815, 800, 790]
    put("depth_png", "4x3.png", png(4, 3, depth))
    put("depth_tiff", "4x3.tiff", tiff(4, 3, depth))


def camera_seeds():
    put("camera_yaml", "full.yaml",
        "width: 640\nheight: 480\nfx: 525.0\nfy: 525.0\ncx: 319.5\ncy: 239.5\ndepth_scale: 0.001\n"
        "X_WC:\n  translation: [0.5, 0.0, 1.2]\n  quaternion: [0.0, 1.0, 0.0, 0.0]\n")
    put("camera_yaml", "minimal.yaml", "fx: 570.3\nfy: 570.3\ncx: 320\ncy: 240\n")


def ply_seeds():
    verts = [(0, 0, 0), (0.05, 0, 0), (0, 0.04, 0), (0, 0, 0.03), (0.05, 0.04, 0.03)]
    header = "ply\nformat {fmt} 1.0\ncomment seed\nelement vertex 5\nproperty float x\n" \
             "property float y\nproperty float z\nproperty uchar red\nelement face 2\n" \
             "property list uchar int vertex_indices\nend_header\n"
    body = "".join(f"{x} {y} {z} 200\n" for x, y, z in verts) + "3 0 1 2\n3 0 1 3\n"
    faces_le = b"".join(struct.pack("<Biii", 3, *f) for f in [(0, 1, 2), (0, 1, 3)])
    faces_be = b"".join(struct.pack(">Biii", 3, *f) for f in [(0, 1, 2), (0, 1, 3)])
    le = header.format(fmt="binary_little_endian").encode() + b"".join(
        struct.pack("<fffB", *v, 200) for v in verts) + faces_le
    be = header.format(fmt="binary_big_endian").encode() + b"".join(
        struct.pack(">fffB", *v, 200) for v in verts) + faces_be
    dbl = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
           "property double z\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0.02\n")
    for target in ("ply", "mesh_ply"):
        put(target, "ascii.ply", header.format(fmt="ascii") + body)
        put(target, "binary_le.ply", le)
        put(target, "binary_be.ply", be)
        put(target, "ascii_double.ply", dbl)


if __name__ == "__main__":
    pcd_seeds()
    image_seeds()
    camera_seeds()
    ply_seeds()
