#!/usr/bin/python3
"""Writes the fuzz targets' seed corpora into tests/fuzz/corpus/<target>/: one small valid file
per form each parser takes (encodings, detached data, compressed blocks), so that libFuzzer
starts from inputs that reach every path. Run from anywhere; Debian's python3 with VTK."""
import bz2
import gzip
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(HERE, "corpus")


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


VOX = bytes([0, 1, 2, 1, 0, 3] * 4)  # 4 x 3 x 2 labels
NRRD = "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 4 3 2\nspace: left-posterior-superior\n" \
       "space directions: (1,0,0) (0,1,0) (0,0,2)\nspace origin: (0,0,0)\n"
SEG = "Segment0_ID:=a\nSegment0_Name:=bone\nSegment0_LabelValue:=1\nSegment0_Color:=0.9 0.9 0.8\n"

put("fuzz_nrrd", "raw.nrrd", NRRD.encode() + b"encoding: raw\n" + SEG.encode() + b"\n" + VOX)
put("fuzz_nrrd", "gzip.nrrd", NRRD.encode() + b"encoding: gzip\n\n" + gzip.compress(VOX))
put("fuzz_nrrd", "bzip2.nrrd", NRRD.encode() + b"encoding: bzip2\n\n" + bz2.compress(VOX))
put("fuzz_nrrd", "ascii.nrrd", NRRD + "encoding: ascii\n\n" + " ".join(map(str, VOX)) + "\n")
put("fuzz_nrrd", "hex.nrrd", NRRD + "encoding: hex\n\n" + VOX.hex() + "\n")
put("fuzz_nrrd", "short.nrrd", "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
    "encoding: raw\nbyte skip: -1\n\n" + "\0" * 16)
put("fuzz_nrrd", "layers.nrrd", "NRRD0004\ntype: unsigned char\ndimension: 4\nsizes: 2 2 2 1\n"
    "encoding: raw\nSegment0_LabelValue:=1\nSegment0_Layer:=1\n\n" + "\1\0\0\1")
put("fuzz_nhdr", "single.nhdr", NRRD + "encoding: raw\ndata file: a.raw\n")
put("fuzz_nhdr", "pattern.nhdr", "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 2 2 1\n"
    "encoding: raw\ndata file: slice%03d.raw 1 1 1 2\n")
put("fuzz_nhdr", "list.nhdr", "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 2 2 2\n"
    "encoding: raw\nline skip: 0\ndata file: LIST 2\na.raw\nb.raw\n")
put("fuzz_nhdr", "gzip.nhdr", NRRD + "encoding: gzip\ndata file: a.raw\n")

LEG = "# vtk DataFile Version 3.0\nseed\n%s\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\n" \
      "SPACING 1 1 2\nORIGIN 0 0 0\nPOINT_DATA 24\nSCALARS labels unsigned_char 1\nLOOKUP_TABLE default\n"
put("fuzz_vtk_legacy", "binary.vtk", (LEG % "BINARY").encode() + VOX)
put("fuzz_vtk_legacy", "ascii.vtk", LEG % "ASCII" + " ".join(map(str, VOX)) + "\n")
put("fuzz_vtk_legacy", "colour.vtk", "# vtk DataFile Version 2.0\nc\nASCII\nDATASET STRUCTURED_POINTS\n"
    "DIMENSIONS 2 1 1\nASPECT_RATIO 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 2\nCOLOR_SCALARS c 1\n0 1\n")


def nifti(datatype=2, bitpix=8, data=VOX, qform=1, sform=1):
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, 4, 3, 2, 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, datatype, bitpix)
    struct.pack_into("<8f", h, 76, -1, 1, 1, 2, 1, 1, 1, 1)
    struct.pack_into("<fff", h, 108, 352, 1, 0)
    struct.pack_into("<hh", h, 252, qform, sform)
    struct.pack_into("<6f", h, 256, 0, 0, 0.7071, 1, 2, 3)
    struct.pack_into("<12f", h, 280, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2, 0)
    h[344:348] = b"n+1\0"
    return bytes(h) + data


put("fuzz_nifti", "u8.nii", nifti())
put("fuzz_nifti", "s16.nii", nifti(4, 16, bytes(48), 0, 0))
put("fuzz_nifti_gz", "u8.nii.gz", gzip.compress(nifti()))
put("fuzz_nifti_gz", "f32.nii.gz", gzip.compress(nifti(16, 32, bytes(96), 1, 0)))

MHA = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementSpacing = 1 1 2\n" \
      "ElementType = MET_UCHAR\n"
put("fuzz_metaimage", "local.mha", MHA.encode() + b"ElementDataFile = LOCAL\n" + VOX)
ZVOX = zlib.compress(VOX)
put("fuzz_metaimage", "zlib.mha", MHA.encode() + b"CompressedData = True\nCompressedDataSize = %d\n"
    b"ElementDataFile = LOCAL\n" % len(ZVOX) + ZVOX)
put("fuzz_metaimage", "beside.mha", MHA + "ElementDataFile = a.raw\n")
put("fuzz_metaimage", "list.mha", MHA + "ElementDataFile = LIST 2\na.raw\nb.raw\n")
put("fuzz_metaimage", "pattern.mha", MHA + "ElementDataFile = slice%03d.raw 1 1 1\n")

try:
    import vtk
    image = vtk.vtkImageData()
    image.SetDimensions(4, 3, 2)
    a = vtk.vtkUnsignedShortArray()
    a.SetName("labels")
    for v in VOX:
        a.InsertNextValue(v)
    image.GetPointData().SetScalars(a)
    for mode, compress in (("Ascii", False), ("Binary", False), ("Binary", True),
                           ("Appended", True), ("Appended", False)):
        w = vtk.vtkXMLImageDataWriter()
        w.SetInputData(image)
        w.SetWriteToOutputString(True)
        getattr(w, "SetDataModeTo" + mode)()
        if not compress:
            w.SetCompressorTypeToNone()
        if mode == "Appended" and not compress:
            w.SetEncodeAppendedData(True)
        w.Write()
        put("fuzz_vti", "%s%s.vti" % (mode.lower(), "_z" if compress else ""), w.GetOutputString())
except ImportError:
    print("make_corpus: no VTK for python3; fuzz_vti gets no seeds")

session = {
    "bsr_viewer_session": 1,
    "scene": {"phantom": True, "labels": "", "intensity": "", "colours": "", "thresholds": [],
              "phantom_dims": "90x110x100", "spacing": "2,2,2", "noise": 0.0},
    "substances": [{"name": "skin", "label": 1, "colour": [0.9, 0.7, 0.6], "character": "normal",
                    "visible": True, "permeable": False, "opacity": 1.0, "ambient": 0.2,
                    "diffuse": 0.7, "specular": 0.3, "specular_exponent": 20.0, "center": 0.5,
                    "window": 1.0}],
    "camera": {"position": [0, -500, 0], "focal_point": [0, 0, 0], "view_up": [0, 0, 1],
               "parallel_scale": 100.0},
    "plane": {"origin": [-100, 0, -100], "point1": [100, 0, -100], "point2": [-100, 0, 100],
              "enabled": True},
    "views": {"bsr": True, "raycast": True, "surface": False},
    "tracking": {"calibration": {"wand": [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]}},
}
put("fuzz_session", "session.json", json.dumps(session, indent=1))
for name in ("ct_like.json", "neuro_mr_head.json"):
    with open(os.path.join(ROOT, "resources", "presets", name)) as f:
        put("fuzz_preset", name, f.read())
put("fuzz_aruco_config", "aruco.json", open(os.path.join(ROOT, "resources", "tracking",
                                                         "aruco_example.json")).read())
put("fuzz_aruco_config", "board.json", json.dumps({
    "video": "a.raw", "intrinsics": "a.raw", "dictionary": "DICT_6X6_250",
    "props": [{"prop": "plane", "id": 4, "length_mm": 30, "board": [2, 3], "separation_mm": 5}],
    "filter": {"min_cutoff_hz": 1.0, "beta": 0.02}, "stale_after_s": 0.5}))
with open(os.path.join(ROOT, "resources", "poses", "demo.csv")) as f:
    put("fuzz_pose_log", "demo.csv", "".join(f.readlines()[:40]))
put("fuzz_colour_table", "itksnap.txt",
    '# ITK-SNAP Label Description File\n0 0 0 0 0 0 0 "Clear Label"\n1 255 0 0 1 1 1 "skin"\n'
    '2 0 255 0 1 1 1 "bone"\n')
put("fuzz_colour_table", "slicer.txt", "# Slicer\n0 Background 0 0 0 0\n1 skin 230 180 150 255\n"
    "2 bone 240 240 220 255\n")
print("make_corpus: wrote", OUT)
