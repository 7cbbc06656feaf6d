"""Rig.render and Rig.playblast: the command line's pictures, from Python."""
import numpy as np
import pytest

import kinema
from conftest import FIGURE, run_cli


def read_png(path):
    """Decodes a PNG with the standard library alone (8-bit RGBA, as Kinema writes it)."""
    import struct
    import zlib
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, chunks, header = 8, [], None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            chunks.append(body)
        at += 12 + length
    width, height, depth, colour = header[:4]
    assert (depth, colour) == (8, 6), "expected 8-bit RGBA"
    raw = np.frombuffer(zlib.decompress(b"".join(chunks)), np.uint8).reshape(height, 1 + 4 * width)
    rows, previous = [], np.zeros(4 * width, np.int32)
    for line in raw:
        kind, row = line[0], line[1:].astype(np.int32)
        out = np.zeros_like(row)
        for x in range(len(row)):
            left = out[x - 4] if x >= 4 else 0
            up, corner = previous[x], previous[x - 4] if x >= 4 else 0
            if kind == 0:
                predicted = 0
            elif kind == 1:
                predicted = left
            elif kind == 2:
                predicted = up
            elif kind == 3:
                predicted = (left + up) // 2
            else:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                predicted = left if pa <= pb and pa <= pc else up if pb <= pc else corner
            out[x] = (row[x] + predicted) & 255
        rows.append(out)
        previous = out
    return np.array(rows, np.uint8).reshape(height, width, 4)


def test_render_draws_what_kinema_render_draws(tmp_path, gpu):
    rig = kinema.load(FIGURE)
    cli_png, python_png = tmp_path / "cli.png", tmp_path / "python.png"
    run_cli("render", FIGURE, "--time", "1.5", "--size", "96x64", "--yaw", "60", "--out", cli_png)
    assert rig.render(str(python_png), time=1.5, size=(96, 64), camera={"yaw": 60}, gpu=gpu) is None
    image = rig.render(time=1.5, size=(96, 64), camera={"yaw": 60}, gpu=gpu)
    assert image.dtype == np.uint8 and image.shape == (64, 96, 4)
    np.testing.assert_array_equal(read_png(python_png), read_png(cli_png))
    np.testing.assert_array_equal(image, read_png(cli_png))
    assert len(np.unique(image.reshape(-1, 4), axis=0)) > 10, "the figure must be drawn, not only the background"


def test_render_options_change_the_picture_and_bad_ones_are_refused(gpu):
    rig = kinema.load(FIGURE)
    shaded = rig.render(size=(48, 48), gpu=gpu)
    assert not np.array_equal(shaded, rig.render(size=(48, 48), weights=True, gpu=gpu))
    assert not np.array_equal(shaded, rig.render(size=(48, 48), bones=False, grid=False, gpu=gpu))
    for camera, message in [({"pitch": 120}, "pitch"), ({"distance": -1}, "distance"), ({"zoom": 2}, "zoom")]:
        with pytest.raises(ValueError, match=message):
            rig.render(size=(48, 48), camera=camera, gpu=gpu)
    with pytest.raises(ValueError, match="size"):
        rig.render(size=(0, 48), gpu=gpu)


def test_playblast_writes_every_frame_of_a_clip(tmp_path, gpu):
    rig = kinema.load(FIGURE)
    folder = tmp_path / "frames"
    wrote = rig.playblast(str(folder) + "/", frames=4, size=(40, 30), gpu=gpu)
    assert wrote and sorted(p.suffix for p in folder.iterdir()) == [".png"] * 4
    gif = rig.playblast(str(tmp_path / "clip.gif"), frames=3, size=(40, 30), gpu=gpu)
    assert (tmp_path / "clip.gif").read_bytes()[:6] == b"GIF89a" and gif.startswith(str(tmp_path / "clip.gif") + " (3 frames")
