#!/usr/bin/env python3
"""Writes the fuzz seed corpora fuzz/corpus/<name>/ from the shared CMU clips.

    fuzz/make_corpus.py [CMU_DIR]     (default ../shared/mocap/cmu beside the checkout)

Each seed is a small excerpt, never a whole clip: an ASF without its documentation and
limits, trimmed to a few bones or whole; the first two frames of an AMC; a BVH hierarchy
with two frames; a C3D's header and parameters with two frames. The calibration seeds are written here from the paper-like rig of
tests/perception (no data needed). Re-running overwrites the seeds with the same bytes.
"""
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
cmu = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "shared", "mocap", "cmu")


def read(name):
    with open(os.path.join(cmu, name), "rb") as f:
        return f.read().decode("latin-1").replace("\r\n", "\n")


def read_bytes(name):
    with open(os.path.join(cmu, name), "rb") as f:
        return f.read()


def c3d_excerpt(b, frames=2):
    """Header and parameter blocks of an Intel C3D and its first frames; the frame counts
    (header, POINT:FRAMES, TRIAL:ACTUAL_END_FIELD) rewritten to say so."""
    import struct
    b = bytearray(b)
    points, analog = struct.unpack_from("<HH", b, 2)
    data_block = struct.unpack_from("<H", b, 16)[0]
    struct.pack_into("<H", b, 8, frames)
    for key in (b"ACTUAL_END_FIELD", b"FRAMES"):
        at = b.find(key, 512)
        if at >= 0:  # name, offset word, type, dims, data
            p = at + len(key) + 2
            nd = b[p + 1]
            struct.pack_into("<H", b, p + 2 + nd, frames)
    scale = struct.unpack_from("<f", b, 12)[0]
    word = 4 if scale < 0 else 2
    end = (data_block - 1) * 512 + frames * (4 * points + analog) * word
    out = bytes(b[:end])
    return out + b"\0" * (-len(out) % 512)


def write_bytes(kind, name, data):
    d = os.path.join(here, "corpus", kind)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def write(kind, name, text):
    d = os.path.join(here, "corpus", kind)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "w", newline="") as f:
        f.write(text)


def asf_sections(text):
    """(head before :bonedata, list of bone blocks, hierarchy lines) of an ASF."""
    head, rest = text.split(":bonedata", 1)
    bones_text, hier = rest.split(":hierarchy", 1)
    head = re.sub(r":documentation\n(.*\n)*?(?=:root)", "", head)  # drop the free text
    blocks, cur = [], None
    for l in bones_text.split("\n"):
        if l.strip() == "begin":
            cur = [l]
        elif cur is not None:
            cur.append(l)
            if l.strip() == "end":
                blocks.append("\n".join(cur) + "\n")
                cur = None
    hier_lines = [l for l in hier.split("\n") if l.strip() and l.strip() not in ("begin", "end")]
    return head, blocks, hier_lines


def asf_excerpt(text, keep, limits=True):
    """The ASF with only the bones in `keep` (a set closed under parents)."""
    head, blocks, hier = asf_sections(text)
    out = head + ":bonedata\n"
    for b in blocks:
        name = re.search(r"name (\S+)", b).group(1)
        if name in keep:
            if not limits:
                b = re.sub(r"\n\s*limits[^a-z]*?(?=\n\s*end)", "", b)
            out += b
    out += ":hierarchy\n  begin\n"
    for l in hier:
        f = l.split()
        kids = [k for k in f[1:] if k in keep]
        if (f[0] == "root" or f[0] in keep) and kids:
            out += "    " + " ".join([f[0]] + kids) + "\n"
    return out + "  end\n"


def amc_excerpt(text, frames=2):
    lines = text.split("\n")
    out, seen = [], 0
    for l in lines:
        if re.fullmatch(r"\d+", l.strip()):
            seen += 1
            if seen > frames:
                break
        out.append(l)
    return "\n".join(out).rstrip("\n") + "\n"


def bvh_excerpt(text, frames=2):
    head, motion = text.split("MOTION\n", 1)
    m = motion.split("\n")
    return head + "MOTION\nFrames: %d\n%s\n%s\n" % (frames, m[1], "\n".join(m[2:2 + frames]))


legs = {"lhipjoint", "lfemur", "ltibia", "lfoot"}
arms = {"lowerback", "upperback", "thorax", "lclavicle", "lhumerus", "lradius", "lowerneck", "upperneck", "head"}
a02 = read("02.asf")
write("asf", "02_legs.asf", asf_excerpt(a02, legs))
write("asf", "02_upper.asf", asf_excerpt(a02, arms, limits=False))
write("asf", "131_13joints.asf", asf_excerpt(read("131.asf"), legs | arms | {"rhipjoint", "rfemur", "rtibia",
                                                                              "rclavicle", "rhumerus", "rradius"}))
write("asf", "constructed.asf",
      ":version 1.10\n:name test\n:units\n  mass 1.0\n  length 0.45\n  angle rad\n:root\n  order RZ RY RX TX TY TZ\n"
      "  axis ZYX\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n  begin\n    id 1\n    name a\n"
      "    direction 1 0 0\n    length 2\n    axis 0.1 0.2 0.3 ZXY\n    dof rz rx\n    limits (-inf inf)\n"
      "           (-3.14 3.14)\n  end\n  begin\n    id 2\n    name b\n    direction 0 2 0\n    length 1\n"
      "    axis 0 0 0 XYZ\n  end\n:hierarchy\n  begin\n    root a\n    a b\n  end\n")
for clip in ("02_01", "35_17", "60_01", "135_06", "131_04"):
    write("amc", clip + "_2frames.amc", amc_excerpt(read(clip + ".amc")))
write("bvh", "131_01_2frames.bvh", bvh_excerpt(read("131_01.bvh")))
write("bvh", "60_01_scaled_2frames.bvh", bvh_excerpt(read("60_01_scaled.bvh")))
write_bytes("c3d", "85_02_2frames.c3d", c3d_excerpt(read_bytes("85_02.c3d")))
write_bytes("c3d", "135_02_2frames.c3d", c3d_excerpt(read_bytes("135_02.c3d")))
write("bvh", "constructed.bvh",
      "HIERARCHY\nROOT hip\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT a\n  {\n    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n"
      "      OFFSET 0 1 0\n    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: .0083333\n0 1 0 10 20 30 1 2 3\n"
      "0 1 0 -.5 +2 3e1 4 5 6\n")

mat = lambda r, c, data: "!!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ %s ]\n" % (r, c, ", ".join(data))
K1 = ["462.", "0.", "371.", "0.", "461.", "243.", "0.", "0.", "1."]
K2 = ["458.", "0.", "380.", "0.", "459.", "236.", "0.", "0.", "1."]
D1 = ["-0.28", "0.09", "4.0e-04", "-3.0e-04", "0."]
D2 = ["-0.27", "0.08", "-2.0e-04", "5.0e-04", "0."]
R = ["9.9992350107736894e-01", "-3.0239151627159395e-03", "-1.1993662087355611e-02", "2.9759158387121054e-03",
     "9.9998750017604066e-01", "-4.0178870807868021e-03", "1.2005661918356569e-02", "3.9818875877839256e-03",
     "9.9992000112666024e-01"]
T = ["-0.2497", "0.0021", "-0.0013"]
write("calibration", "rig.yml", "%YAML:1.0\n---\nimage_size: [ 752, 480 ]\nK1: " + mat(3, 3, K1) + "D1: " + mat(1, 5, D1)
      + "K2: " + mat(3, 3, K2) + "D2: " + mat(1, 5, D2) + "R: " + mat(3, 3, R) + "T: " + mat(3, 1, T))
write("calibration", "intrinsics_mm.yml", "%YAML:1.0\n---\nimage_width: 752\nimage_height: 480\nM1: " + mat(3, 3, K1)
      + "distCoeffs1: " + mat(1, 5, D1) + "M2: " + mat(3, 3, K2) + "distCoeffs2: " + mat(1, 5, D2)
      + "R: " + mat(3, 3, R) + "T: " + mat(3, 1, ["-249.7", "2.1", "-1.3"]))
xmat = lambda name, r, c, data: ('<%s type_id="opencv-matrix">\n  <rows>%d</rows>\n  <cols>%d</cols>\n  <dt>d</dt>\n'
                                 '  <data>\n    %s</data></%s>\n' % (name, r, c, " ".join(data), name))
write("calibration", "rig.xml", '<?xml version="1.0"?>\n<opencv_storage>\n<image_size>\n  752 480</image_size>\n'
      + xmat("K1", 3, 3, K1) + xmat("D1", 1, 5, D1) + xmat("K2", 3, 3, K2) + xmat("D2", 1, 5, D2)
      + xmat("R", 3, 3, R) + xmat("T", 3, 1, T) + "</opencv_storage>\n")
jmat = lambda r, c, data: '{ "type_id": "opencv-matrix", "rows": %d, "cols": %d, "dt": "d", "data": [ %s ] }' % (
    r, c, ", ".join(x + "0" if x.endswith(".") else x for x in data))
write("calibration", "rig.json", '{\n  "image_size": [ 752, 480 ],\n  "K1": ' + jmat(3, 3, K1) + ',\n  "D1": '
      + jmat(1, 5, D1) + ',\n  "K2": ' + jmat(3, 3, K2) + ',\n  "D2": ' + jmat(1, 5, D2) + ',\n  "R": '
      + jmat(3, 3, R) + ',\n  "T": ' + jmat(3, 1, T) + "\n}\n")
print("fuzz/make_corpus.py: seeds in", os.path.join(here, "corpus"))
