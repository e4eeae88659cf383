"""python.decoder: the Decoder's views and eyes are stereocast-dec's, bit for bit."""
import os
import unittest

import numpy as np
import stereocast
from support import SOURCE, Scratch, tool

HALFWAY = """{"cameras": [{"name": "halfway", "width": 160, "height": 120, "C": [0.5, 0, 0],
  "K": [[160, 0, 79.5], [0, 160, 59.5], [0, 0, 1]], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]}"""
DISPLAY = os.path.join(SOURCE, "samples/displays/desktop_preview.json")
HEAD = [0.03, -0.01, 0.55]  # in front of the screen, off centre


class DecoderMatchesTool(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Scratch()
        cls.data = cls.s.encode()
        cls.stream = cls.s.write("pair.scast", cls.data)

    @classmethod
    def tearDownClass(cls):
        cls.s.close()

    def decoder(self, **options):
        decoder = stereocast.Decoder(**options)
        decoder.push(self.data)
        decoder.close()
        self.assertTrue(decoder.next_unit())
        return decoder

    def test_camera_view_equals_stereocast_dec(self):
        cams = self.s.write("halfway.json", HALFWAY.encode())
        self.assertEqual(tool("decoder/stereocast-dec", self.stream, "--cameras", cams, "-o",
                              self.s.path("dec")), 0)
        expected = stereocast.read_image(self.s.path("dec/halfway.png"))
        view = stereocast.View.pinhole(160, 120, 160, [0.5, 0, 0])
        got = self.decoder().render(view)
        self.assertEqual((got.shape, got.dtype), ((120, 160, 3), np.uint8))
        np.testing.assert_array_equal(got, expected)
        # The same camera as C, U, V, O.
        np.testing.assert_array_equal(
            self.decoder().render(view.C, view.U, view.V, view.O, 160, 120), expected)

    def test_keep_freed_memory_changes_no_result(self):
        view = stereocast.View.pinhole(160, 120, 160, [0.5, 0, 0])
        before = self.decoder().render(view)
        self.assertIsNone(stereocast.keep_freed_memory())
        np.testing.assert_array_equal(self.decoder().render(view), before)

    def test_eyes_equal_stereocast_dec(self):
        track = self.s.write("head.csv", ("0 %g %g %g 1 0 0 0\n" % tuple(HEAD)).encode())
        self.assertEqual(tool("decoder/stereocast-dec", self.stream, "--display", DISPLAY,
                              "--track", track, "-o", self.s.path("eyes")), 0)
        decoder = self.decoder()
        decoder.set_display(DISPLAY)
        left, right = decoder.render_eyes(HEAD)
        self.assertEqual(left.shape, (540, 960, 3))
        np.testing.assert_array_equal(left, stereocast.read_image(self.s.path("eyes/000000_left.png")))
        np.testing.assert_array_equal(right,
                                      stereocast.read_image(self.s.path("eyes/000000_right.png")))
        # An identity rotation given explicitly changes nothing.
        np.testing.assert_array_equal(decoder.render_eyes(HEAD, np.eye(3))[0], left)

    def test_real_time_with_bilinear_read_back_equals_stereocast_dec(self):
        cams = self.s.write("halfway_rt.json", HALFWAY.encode())
        self.assertEqual(tool("decoder/stereocast-dec", self.stream, "--cameras", cams,
                              "--real-time", "--colour", "bilinear", "-o", self.s.path("rtb")), 0)
        expected = stereocast.read_image(self.s.path("rtb/halfway.png"))
        view = stereocast.View.pinhole(160, 120, 160, [0.5, 0, 0])
        got = self.decoder(real_time=True, colour="bilinear").render(view)
        np.testing.assert_array_equal(got, expected)
        # The colour option is not ignored beside real_time.
        self.assertFalse(np.array_equal(self.decoder(real_time=True).render(view), got))
        with self.assertRaises(ValueError):
            stereocast.Decoder(colour="nearest")

    def test_file_input_pieces_and_threads_agree(self):
        view = stereocast.View.pinhole(160, 120, 160, [0.25, 0.1, 0])
        expected = self.decoder().render(view)
        from_file = stereocast.Decoder(threads=2)
        from_file.read_file(self.stream)
        self.assertTrue(from_file.next_unit())
        np.testing.assert_array_equal(from_file.render(view), expected)
        self.assertFalse(from_file.next_unit())
        self.assertTrue(from_file.done)
        pieces = stereocast.Decoder()
        for i in range(0, len(self.data), 1000):
            pieces.push(self.data[i:i + 1000])
        pieces.close()
        self.assertTrue(pieces.next_unit())
        np.testing.assert_array_equal(pieces.render(view), expected)

    def test_layers_and_references(self):
        decoder = self.decoder()
        colour, delta, holes = decoder.render_layers(stereocast.View.pinhole(160, 120, 160, [0.5, 0, 0]))
        self.assertEqual((delta.shape, delta.dtype), ((120, 160), np.float32))
        self.assertEqual((holes.shape, holes.dtype), ((120, 160), np.bool_))
        self.assertLess(holes.mean(), 0.2)
        self.assertEqual([r.name for r in decoder.references], ["left", "right"])
        self.assertEqual(decoder.unit_position, 0)


if __name__ == "__main__":
    unittest.main()
