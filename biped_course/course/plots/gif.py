"""An animated GIF written frame by frame, so that memory holds one frame at a time.

matplotlib's Pillow writer keeps every frame until the end (about 1 MB each for an
8 x 3 inch figure at 100 dpi: 6 GB for a hundred steps at 50 frames a step).  Here each
frame is reduced to a palette of at most 256 colours (the first frame's), encoded by
Pillow as a one-frame GIF, and its image block appended to the file with a local colour
table and its delay (the GIF89a layout: header, logical screen, the NETSCAPE2.0 loop
block, then per frame a graphic control extension and an image).
"""
from __future__ import annotations

import io
import struct

import numpy as np


def _image_block(gif):
    """The image descriptor, colour table and data of a one-frame GIF's bytes.

    Returns the 10-byte descriptor (with the global table moved into it as a local
    one), the table, and the LZW data up to the trailer.
    """
    flags = gif[10]
    table = b""
    pos = 13
    if flags & 0x80:
        size = 3 * 2 ** ((flags & 0x07) + 1)
        table, pos = gif[pos:pos + size], pos + size
    while gif[pos] == 0x21:                          # extensions Pillow wrote: skip them
        pos += 2
        while gif[pos]:
            pos += gif[pos] + 1
        pos += 1
    if gif[pos] != 0x2C:
        raise ValueError("not a GIF image block")
    desc = bytearray(gif[pos:pos + 10])
    if table:
        desc[9] = (desc[9] & 0x40) | 0x80 | (flags & 0x07)   # the local table flag, size
    return bytes(desc), table, gif[pos + 10:].rstrip(b"\x3b")


class GifWriter:
    """Append RGB frames to a looping GIF file.

    Parameters
    ----------
    fh : binary file
        Where the GIF goes (open for writing).
    delay : float
        Time each frame shows [s] (GIF counts in hundredths).
    """

    def __init__(self, fh, delay):
        self.fh = fh
        self.delay = max(2, int(round(delay * 100)))
        self.frames = 0
        self._palette = None
        self._size = None

    def add(self, rgb):
        """Append one frame.

        Parameters
        ----------
        rgb : ndarray, shape (h, w, 3), uint8
            The frame; every frame has the first one's size.

        Returns
        -------
        int
            The bytes the frame took in the file.

        Raises
        ------
        ValueError
            For a frame of another size than the first.
        """
        from PIL import Image
        im = Image.fromarray(np.ascontiguousarray(rgb[..., :3]), "RGB")
        if self._palette is None:
            self._palette = im.quantize(colors=256, dither=Image.Dither.NONE)
            self._size = im.size
            w, h = im.size
            self.fh.write(b"GIF89a" + struct.pack("<HHBBB", w, h, 0, 0, 0))
            self.fh.write(b"\x21\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00")   # loop forever
        elif im.size != self._size:
            raise ValueError(f"frame of size {im.size}, not {self._size}")
        frame = im.quantize(palette=self._palette, dither=Image.Dither.NONE)
        buf = io.BytesIO()
        frame.save(buf, format="GIF", optimize=False)
        desc, table, data = _image_block(buf.getvalue())
        block = (b"\x21\xf9\x04\x00" + struct.pack("<H", self.delay) + b"\x00\x00"
                 + desc + table + data)
        self.fh.write(block)
        self.frames += 1
        return len(block)

    def close(self):
        """End the file (the GIF trailer)."""
        self.fh.write(b"\x3b")
