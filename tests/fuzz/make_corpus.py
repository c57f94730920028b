#!/usr/bin/env python3
"""Builds tests/fuzz/corpus/<target>/ from the files mvr's own writers produce (make_seeds) and the
regression inputs of tests/regress: `make_corpus.py <make_seeds binary>`. Adds what the writers do
not produce: the NRRD encodings gzip, bzip2, ascii/text and hex, a detached header, NIfTI-2, a
.nii with a scale slope, int16 raw data. Small on purpose (the fuzz run starts from these)."""
import bz2, gzip, json, os, shutil, struct, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
regress = os.path.join(here, "..", "regress")
corpus = os.path.join(here, "corpus")


def put(target, name, data):
    d = os.path.join(corpus, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def main():
    seeds = tempfile.mkdtemp()
    subprocess.run([sys.argv[1], seeds], check=True)
    rd = lambda n: open(os.path.join(seeds, n), "rb").read()
    # (Seeds are rewritten in place; the inputs the suite found, committed next to them, stay.)

    nii = rd("v.nii")
    put("nifti", "v.nii", nii)
    put("nifti", "v.nii.gz", rd("v.nii.gz"))
    slope = bytearray(nii)
    struct.pack_into("<ff", slope, 112, 2.0, -1.0)  # scl_slope, scl_inter
    put("nifti", "slope.nii", bytes(slope))
    # NIfTI-2: the same 3×3×3×2 float volume behind a 540-byte header.
    dims = struct.unpack_from("<8h", nii, 40)
    h2 = bytearray(540)
    struct.pack_into("<i", h2, 0, 540)
    h2[4:12] = b"n+2\0\r\n\x1a\n"
    struct.pack_into("<hh", h2, 12, 16, 32)  # datatype float32, bitpix
    struct.pack_into("<8q", h2, 16, *dims)
    struct.pack_into("<8d", h2, 104, 1, 1, 1, 1, 1, 1, 1, 1)  # pixdim
    struct.pack_into("<q", h2, 168, 544)  # vox_offset
    struct.pack_into("<dd", h2, 176, 1.0, 0.0)  # scl_slope, scl_inter
    data = nii[352:]
    put("nifti", "v2.nii", bytes(h2) + b"\0\0\0\0" + data)
    put("nifti", "v2.nii.gz", gzip.compress(bytes(h2) + b"\0\0\0\0" + data, mtime=0))
    for f in ("crc-error.nii.gz", "deflate-error.nii.gz"):
        put("nifti", f, open(os.path.join(regress, f), "rb").read())

    nrrd = rd("v.nrrd")
    head, raw = nrrd.split(b"\n\n", 1)
    floats = struct.unpack("<%df" % (len(raw) // 4), raw)
    put("nrrd", "raw.nrrd", nrrd)
    enc = lambda e: head.replace(b"encoding: raw", b"encoding: " + e) + b"\n\n"
    put("nrrd", "gzip.nrrd", enc(b"gzip") + gzip.compress(raw, mtime=0))
    put("nrrd", "bzip2.nrrd", enc(b"bzip2") + bz2.compress(raw))
    put("nrrd", "ascii.nrrd", enc(b"ascii") + " ".join("%.9g" % v for v in floats).encode() + b"\n")
    put("nrrd", "hex.nrrd", enc(b"hex") + raw.hex().encode() + b"\n")
    put("nrrd", "short.nrrd", b"NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\n\n"
        + struct.pack(">8h", *range(-4, 4)))
    for f in ("ascii-long-token.nrrd", "ascii-ok.nrrd"):
        put("nrrd", f, open(os.path.join(regress, f), "rb").read())

    det = lambda e, body: head.replace(b"encoding: raw", b"encoding: " + e) + b"\ndata file: data\n----\n" + body
    put("nhdr", "raw.nhdr", det(b"raw", raw))
    put("nhdr", "gzip.nhdr", det(b"gzip", gzip.compress(raw, mtime=0)))
    put("nhdr", "text.nhdr", det(b"text", " ".join("%.9g" % v for v in floats).encode()))
    put("nhdr", "skip.nhdr", det(b"raw", b"junk line\n" + raw).replace(b"data file: data", b"line skip: 1\ndata file: data"))
    put("nhdr", "long-token.nhdr", open(os.path.join(regress, "text-long-token.nhdr"), "rb").read()
        .replace(b"text-long-token.ascii", b"data").rstrip(b"\n") + b"\n----\n"
        + open(os.path.join(regress, "text-long-token.ascii"), "rb").read())

    side = json.loads(rd("v.raw.json"))
    put("raw", "float32.raw", json.dumps(side).encode() + b"\0" + rd("v.raw"))
    s16 = {"size": [2, 2, 2], "dims": 1, "dtype": "int16", "endian": "big"}
    put("raw", "int16.raw", json.dumps(s16).encode() + b"\0" + struct.pack(">8h", *range(8)))

    put("npy", "e.npy", rd("e.npy"))
    put("npy", "m.npy", rd("m.npy"))
    put("csv", "e.csv", rd("e.csv"))
    put("csv", "header.csv", b"x,y\n0.5,1\n-2,3e2\n")
    put("f32", "e.f32", rd("e.f32"))
    # Masks: byte 0 = n - 1 (3×3×3: 2), byte 1 = format (0 npy, 1 nrrd, 2 nii, 3 a bad extension).
    put("mask", "m.npy", b"\x02\x00" + rd("m.npy"))
    put("mask", "m.nrrd", b"\x01\x01" + b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + bytes([0, 1] * 4))
    put("mask", "m.txt", b"\x00\x03x")
    scene = json.loads(rd("scene.json"))
    put("scene", "phantom.json", json.dumps(scene, indent=1).encode())
    small = {"mvr_scene": 1, "volume": {"file": "v.nrrd"}, "embedding": {"file": "e.npy"}}
    put("scene", "minimal.json", json.dumps(small).encode())
    shutil.rmtree(seeds)
    for t in sorted(os.listdir(corpus)):
        files = os.listdir(os.path.join(corpus, t))
        print(t, len(files), "files", sum(os.path.getsize(os.path.join(corpus, t, f)) for f in files), "bytes")


main()
