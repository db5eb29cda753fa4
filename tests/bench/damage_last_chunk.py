"""Flips one byte inside the /frames chunk that holds the dataset's last row, so that
only the rank that reads that row meets a checksum error.

Usage: damage_last_chunk.py FILE   (FILE is changed in place)
"""
import sys

import h5py

path = sys.argv[1]
with h5py.File(path, "r") as f:
    frames = f["frames"]
    info = frames.id.get_chunk_info_by_coord((frames.shape[0] - 1, 0))
    offset = info.byte_offset + info.size // 2
with open(path, "r+b") as raw:
    raw.seek(offset)
    byte = raw.read(1)
    raw.seek(offset)
    raw.write(bytes([byte[0] ^ 0xFF]))
