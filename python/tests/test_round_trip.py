"""python.round_trip: encode a synthetic pair, read the stream back, check what came out."""
import json
import os
import subprocess
import unittest

import numpy as np
import stereocast
from support import BUILD, Scratch


class RoundTrip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Scratch()

    @classmethod
    def tearDownClass(cls):
        cls.s.close()

    def test_pair_with_known_delta(self):
        data = self.s.encode()
        self.assertIsInstance(data, bytes)
        stream = stereocast.read_stream(data)
        self.assertEqual(len(stream.units), 1)
        self.assertEqual(stream.errors, [])
        views = stream.units[0].views
        self.assertEqual([v.name for v in views], ["left", "right"])
        for view, texture, delta, camera in zip(views, (self.s.left, self.s.right),
                                                (self.s.delta_left, self.s.delta_right),
                                                self.s.rig_cameras):
            self.assertEqual(view.texture.dtype, np.uint8)
            self.assertEqual(view.texture.shape, (120, 160, 3))
            np.testing.assert_array_equal(view.texture, texture)  # lossless
            self.assertEqual(view.delta.dtype, np.float32)
            self.assertEqual(view.delta.shape, (120, 160))
            # 16-bit quantisation of the plane's range (spec/bitstream.md §7).
            known = np.isfinite(delta)
            step = (delta[known].max() - delta[known].min()) / 65535
            self.assertLessEqual(np.abs(view.delta[known] - delta[known]).max(), step)
            np.testing.assert_allclose(view.C, camera["C"])
            # P = Rᵀ·K⁻¹ with R = I: U = (1/f, 0, 0), V = (0, 1/f, 0), O = (−cx/f, −cy/f, 1).
            f, cx, cy = camera["K"][0][0], camera["K"][0][2], camera["K"][1][2]
            np.testing.assert_allclose(view.U, [1 / f, 0, 0])
            np.testing.assert_allclose(view.V, [0, 1 / f, 0])
            np.testing.assert_allclose(view.O, [-cx / f, -cy / f, 1])
            self.assertEqual((view.view.width, view.view.height), (160, 120))

    def test_rig_as_json_text_gives_the_same_stream(self):
        with open(self.s.rig) as f:
            text = f.read()
        by_text = stereocast.encode(self.s.left, self.s.right, rig=text,
                                    delta_left=self.s.delta_left, delta_right=self.s.delta_right)
        self.assertEqual(by_text, self.s.encode())

    def test_single_view_with_known_delta(self):
        stream = stereocast.read_stream(
            stereocast.encode(self.s.left, delta_left=self.s.delta_left))
        self.assertEqual([v.name for v in stream.units[0].views], ["left"])

    def test_estimated_delta_and_jpeg(self):
        # No δ given: the encoder estimates it from the pair.
        stream = stereocast.read_stream(
            stereocast.encode(self.s.left, self.s.right, texture="jpeg", jpeg_quality=80))
        view = stream.units[0].views[0]
        self.assertTrue(np.isfinite(view.delta).all())
        self.assertLess(np.abs(view.texture.astype(int) - self.s.left).mean(), 10)

    def test_occlusion_layer(self):
        plain = self.s.encode()
        layered = self.s.encode(occlusion_layer="inpainted")
        self.assertGreater(len(layered), len(plain))
        # stereocast-inspect sees a layer with samples in both views.
        path = self.s.write("layered.scast", layered)
        report = subprocess.run([os.path.join(BUILD, "bitstream/tools/stereocast-inspect"),
                                 "--json", path], capture_output=True, check=True, text=True)
        views = json.loads(report.stdout)["units"][0]["views"]
        self.assertEqual(len(views), 2)
        for view in views:
            self.assertGreater(view["occlusion"]["samples"], 0)
        # read_stream gives each layer as (colour, δ), δ NaN where it has no sample, behind
        # the view's own δ; a stream without layers gives None.
        for view in stereocast.read_stream(layered).units[0].views:
            colour, delta = view.occlusion
            self.assertEqual(colour.shape, (120, 160, 3))
            self.assertEqual(delta.shape, (120, 160))
            present = ~np.isnan(delta)
            self.assertGreater(present.sum(), 0)
            self.assertTrue((delta[present] <= view.delta[present] * 1.001).all())
        self.assertIsNone(stereocast.read_stream(plain).units[0].views[0].occlusion)
        with self.assertRaises(ValueError):
            self.s.encode(occlusion_layer="nearest")

    def test_damage_is_reported_with_its_id_and_offset(self):
        # Two streams one after another; the second one's unit damaged in its middle.
        first = self.s.encode(timestamp=0)
        second = bytearray(self.s.encode(timestamp=3000))
        second[len(second) // 2] ^= 0xFF
        stream = stereocast.read_stream(first + bytes(second))
        self.assertEqual(len(stream.units), 1)
        self.assertGreaterEqual(len(stream.errors), 1)
        error = stream.errors[0]
        self.assertEqual(error.id, "chunk_crc_mismatch")
        self.assertGreaterEqual(error.offset, len(first))


if __name__ == "__main__":
    unittest.main()
