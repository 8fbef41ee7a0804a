#!/usr/bin/env python3
"""Writes the generated part of the seed and regression corpora (the copied part is listed in
docs/fuzzing.md): small PCD and PLY files in every encoding, and small reproductions of the
defects of issue 14. Run from anywhere; writes beside this script. Deterministic."""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def put(folder, name, data):
    os.makedirs(os.path.join(HERE, folder), exist_ok=True)
    with open(os.path.join(HERE, folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def lzf_literals(raw):
    """Valid LZF made of literal runs only (control byte n-1, then n <= 32 bytes)."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def pcd_header(fields, sizes, types, counts, w, h, data):
    return ("# .PCD v0.7\nVERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT %d\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n" % (
                " ".join(fields), " ".join(map(str, sizes)), " ".join(types), " ".join(map(str, counts)),
                w, h, w * h, data))


rng = random.Random(14)
W, H = 4, 3
pts = [(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(1, 3)) for _ in range(W * H)]
pts[5] = (float("nan"),) * 3
normals = [(0.0, 0.0, -1.0)] * (W * H)

# PCD: x y z in three encodings, then rgb + normals, double x y z with padding.
put("corpus/pcd", "xyz_ascii.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", [1] * 3, W, H, "ascii") +
    "".join("%r %r %r\n" % p for p in pts).replace("nan", "nan"))
raw = b"".join(struct.pack("<3f", *p) for p in pts)
put("corpus/pcd", "xyz_binary.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", [1] * 3, W, H, "binary").encode() + raw)
planar = b"".join(struct.pack("<%df" % (W * H), *[p[a] for p in pts]) for a in range(3))
packed = lzf_literals(planar)
put("corpus/pcd", "xyz_compressed.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", [1] * 3, W, H,
                                                   "binary_compressed").encode() +
    struct.pack("<II", len(packed), len(planar)) + packed)
f6 = "x y z rgb normal_x normal_y normal_z".split()
raw6 = b"".join(struct.pack("<3fI3f", *p, 0xff8040, *n) for p, n in zip(pts, normals))
put("corpus/pcd", "normals_binary.pcd", pcd_header(f6, [4] * 7, "FFFUFFF", [1] * 7, W, H, "binary").encode() + raw6)
planar6 = b"".join(struct.pack("<%d%s" % (W * H, "I" if a == 3 else "f"),
                               *[(p + (0xff8040,) + n)[a] for p, n in zip(pts, normals)]) for a in range(7))
packed6 = lzf_literals(planar6)
put("corpus/pcd", "normals_compressed.pcd", pcd_header(f6, [4] * 7, "FFFUFFF", [1] * 7, W, H,
                                                       "binary_compressed").encode() +
    struct.pack("<II", len(packed6), len(planar6)) + packed6)
put("corpus/pcd", "double_padding_binary.pcd",
    pcd_header("label x _ y z".split(), [4, 8, 1, 8, 8], "UFUFF", [1, 1, 3, 1, 1], W, 1, "binary").encode() +
    b"".join(struct.pack("<Id3sdd", i, *pts[i][:1], b"pad", *pts[i][1:]) for i in range(W)))

# PLY: ascii with normals and a face list, binary little and big endian with lists and colours.
ply_head = ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\n"
            "property uchar blue\nproperty list uchar int flags\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n")
finite = [p for p in pts if p[0] == p[0]]
put("corpus/ply", "normals_ascii.ply", ply_head % ("ascii", len(finite)) +
    "".join("%r %r %r 0 0 -1 10 20 30 2 7 8\n" % p for p in finite) + "3 0 1 2\n")
for order, fmt in (("<", "binary_little_endian"), (">", "binary_big_endian")):
    body = b"".join(struct.pack(order + "6f3BBii", *p, 0, 0, -1, 10, 20, 30, 2, 7, 8) for p in finite)
    body += struct.pack(order + "Biii", 3, 0, 1, 2)
    put("corpus/ply", "normals_%s.ply" % fmt, (ply_head % (fmt, len(finite))).encode() + body)
put("corpus/ply", "double_xyz_be.ply", b"ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\n"
    b"property double y\nproperty double z\nproperty uchar flag\nend_header\n" +
    struct.pack(">3dB3dB", 1.5, -2.0, 3.25, 1, 4.0, 5.0, -6.5, 0))

# Regressions: small reproductions of issue 14's defects.
fields, sizes, types, counts = ["x", "y", "z"], [4] * 3, ["F"] * 3, [1] * 3
left = (1 << 33) - 12
while left >= 8000000:
    fields.append("_"), sizes.append(8), types.append("U"), counts.append(1000000)
    left -= 8000000
while left >= 4000000:
    fields.append("_"), sizes.append(4), types.append("U"), counts.append(1000000)
    left -= 4000000
fields.append("_"), sizes.append(4), types.append("U"), counts.append(left // 4)
wrap = ("VERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH 2147483648\nHEIGHT 1\nPOINTS 2147483648\n"
        "DATA binary\n" % (" ".join(fields), " ".join(map(str, sizes)), " ".join(types), " ".join(map(str, counts))))
put("regressions/pcd", "issue14_points_times_size_wraps.pcd", wrap.encode() + bytes(64))
ascii_head = ("VERSION 0.7\nFIELDS label x y z\nSIZE 4 4 4 4\nTYPE U F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
              "POINTS 2\nDATA ascii\n")
for word in ("COLUMNS", "FIELDS", "DATA", "POINTS"):
    put("regressions/pcd", "issue14_ascii_value_%s.pcd" % word.lower(), ascii_head + "%s 1 2 3\n%s 4 5 6\n" % (word, word))
put("regressions/pcd", "issue14_ascii_points_line.pcd", ascii_head + "POINTS 99999999999\nDATA ascii\n")
# PCL 1.13 took this first line for "POINTS 900000000" and allocated 14 GB for it.
put("regressions/pcd", "issue14_ascii_points_value.pcd", ascii_head + "POINTS 900000000 2 3\n1 4 5 6\n")
bomb = ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\n"
        "DATA binary_compressed\n").encode()
put("regressions/pcd", "issue14_lzf_bomb_100M.pcd", bomb + struct.pack("<II", 4000, 1200000000) + bytes(4000))
put("regressions/pcd", "issue14_lzf_bomb_ratio.pcd",
    bomb.replace(b"100000000", b"300000") + struct.pack("<II", 4000, 3600000) + bytes(4000))
# Both made PCL 1.13's PLYReader abort on an assertion (ply_io.cpp:329 and :298).
put("regressions/ply", "issue14_vertex_list_two_entries.ply",
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
    "property list uchar int extra\nend_header\n1 2 3 2 5 6\n4 5 6 3 1 2 3\n")
put("regressions/ply", "issue14_uchar_after_blue.ply",
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar blue\nproperty uchar quality\nend_header\n1 2 3 30 40\n4 5 6 31 41\n")


# Depth images (issue 18): small 16-bit PNG, TIFF and PGM files with depth-like values (zeros
# for no return), and the NYU sample's top-left corner; regressions for the refusals.
import zlib

DW, DH = 8, 6
depth = [0 if (i * 7) % 11 == 0 else 600 + 13 * i for i in range(DW * DH)]


def png_chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xffffffff)


def png16(w, h, values, bit_depth=16, colour=0, filter_byte=0):
    rows = b"".join(bytes([filter_byte]) + b"".join(struct.pack(">H", v) for v in values[r * w:(r + 1) * w])
                    for r in range(h))
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bit_depth, colour, 0, 0, 0)) +
            png_chunk(b"tEXt", b"Comment\x00depth in mm") + png_chunk(b"IDAT", zlib.compress(rows, 9)) +
            png_chunk(b"IEND", b""))


def tiff(w, h, bits, sample_format, data, big_endian=False, compression=1):
    e = ">" if big_endian else "<"
    entries = [(256, 4, w), (257, 4, h), (258, 3, bits), (259, 3, compression), (262, 3, 1), (273, 4, 0),
               (277, 3, 1), (278, 4, h), (279, 4, len(data)), (339, 3, sample_format)]
    data_at = 8 + 2 + 12 * len(entries) + 4
    out = (b"MM" if big_endian else b"II") + struct.pack(e + "HI", 42, 8) + struct.pack(e + "H", len(entries))
    for tag, kind, value in entries:
        value = data_at if tag == 273 else value
        out += struct.pack(e + "HHI", tag, kind, 1) + (struct.pack(e + "HH", value, 0) if kind == 3 else struct.pack(e + "I", value))
    return out + struct.pack(e + "I", 0) + data


def packbits_literals(raw):
    out = bytearray()
    for i in range(0, len(raw), 128):
        chunk = raw[i:i + 128]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


put("corpus/png", "depth16.png", png16(DW, DH, depth))
put("corpus/png", "depth16_sub_filter.png", png16(DW, DH, depth, filter_byte=1))
put("corpus/png", "one_pixel.png", png16(1, 1, [1234]))
le16 = b"".join(struct.pack("<H", v) for v in depth)
be16 = b"".join(struct.pack(">H", v) for v in depth)
put("corpus/tiff", "depth16_le.tiff", tiff(DW, DH, 16, 1, le16))
put("corpus/tiff", "depth16_be.tiff", tiff(DW, DH, 16, 1, be16, big_endian=True))
put("corpus/tiff", "depth16_packbits.tiff", tiff(DW, DH, 16, 1, packbits_literals(le16), compression=32773))
put("corpus/tiff", "depth_f32.tiff", tiff(DW, DH, 32, 3, b"".join(struct.pack("<f", v / 1000.0) for v in depth)))
put("corpus/pgm", "depth16.pgm", b"P5\n# depth in mm\n%d %d\n65535\n" % (DW, DH) + be16)
put("corpus/pgm", "depth8.pgm", b"P5 %d %d 255\n" % (DW, DH) + bytes(v % 256 for v in depth))
nyu = os.path.join(HERE, "../../../shared/data/external/open3d-rgbd-formats/other_formats/NYU_depth.pgm")
if os.path.exists(nyu):  # 16 x 12 pixels from the middle of the real NYU frame (little-endian disparity)
    with open(nyu, "rb") as f:
        raw_nyu = f.read()[17:]
    corner = b"".join(raw_nyu[(240 + r) * 1280 + 640:(240 + r) * 1280 + 640 + 32] for r in range(12))
    put("corpus/pgm", "nyu_middle_16x12.pgm", b"P5 16 12 65535\n" + corner)

good_png = png16(DW, DH, depth)
huge = bytearray(good_png)
huge[16:24] = struct.pack(">II", 100000, 100000)
huge[29:33] = struct.pack(">I", zlib.crc32(bytes(huge[12:29])) & 0xffffffff)
put("regressions/png", "issue18_huge_declared_size.png", bytes(huge))
put("regressions/png", "issue18_rgb8.png", png16(DW, DH, depth, bit_depth=8, colour=2))
put("regressions/png", "issue18_truncated.png", good_png[:len(good_png) // 2])
put("regressions/tiff", "issue18_u8.tiff", tiff(DW, DH, 8, 1, bytes(DW * DH)))
put("regressions/tiff", "issue18_strip_past_end.tiff", tiff(DW, DH, 16, 1, le16)[:-40])
put("regressions/pgm", "issue18_maxval_0.pgm", b"P5 2 2 0\n" + bytes(4))
put("regressions/pgm", "issue18_short_data.pgm", b"P5 8 6 65535\n" + bytes(20))
put("regressions/pgm", "issue18_huge.pgm", b"P5 4000000000 4000000000 65535\n")
