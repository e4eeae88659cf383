"""python.errors: bad input raises, with the library's message."""
import os
import unittest

import numpy as np
import stereocast
from support import SOURCE, Scratch


class Errors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.s = Scratch()

    @classmethod
    def tearDownClass(cls):
        cls.s.close()

    def test_bad_arrays_are_value_errors(self):
        with self.assertRaisesRegex(ValueError, "left: expected an HxWx3 uint8 array"):
            stereocast.encode(np.zeros((120, 160), np.uint8), self.s.right)
        with self.assertRaisesRegex(ValueError, "delta_left: expected an HxW float32"):
            stereocast.encode(self.s.left, delta_left=np.zeros((120, 160, 1), np.float32))
        with self.assertRaisesRegex(ValueError, "texture must be"):
            stereocast.encode(self.s.left, delta_left=self.s.delta_left, texture="png")
        with self.assertRaisesRegex(ValueError, "reconstruction must be"):
            stereocast.Decoder(reconstruction="voxels")

    def test_library_errors_carry_its_message(self):
        with self.assertRaisesRegex(stereocast.Error, "^size_mismatch: right image is 160x60"):
            stereocast.encode(self.s.left, self.s.right[:60])
        with self.assertRaisesRegex(stereocast.Error, "^invalid_argument: a single view needs"):
            stereocast.encode(self.s.left)
        with self.assertRaisesRegex(stereocast.Error, "^io_error: .*no_such_rig.json"):
            stereocast.encode(self.s.left, self.s.right, rig="no_such_rig.json")
        with self.assertRaisesRegex(stereocast.Error, "^parse_error: rig"):
            stereocast.encode(self.s.left, self.s.right, rig='{"cameras": 3}')
        with self.assertRaisesRegex(stereocast.Error, "^corrupt_stream"):
            stereocast.read_stream(b"not a stream at all")
        with self.assertRaisesRegex(stereocast.Error, "^invalid_argument"):
            stereocast.View([0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], 0, 10)
        self.assertTrue(issubclass(stereocast.Error, RuntimeError))

    def test_decoder_misuse_and_bad_poses(self):
        decoder = stereocast.Decoder()
        with self.assertRaisesRegex(stereocast.Error, "next_unit"):
            decoder.render(stereocast.View.pinhole(16, 16, 16, [0, 0, 0]))
        # Pushed bytes that are not a stream: no unit, and the damage says why.
        decoder.push(b"garbage!" * 4)
        decoder.close()
        self.assertFalse(decoder.next_unit())
        self.assertEqual([(e.id, e.offset) for e in decoder.take_errors()], [("bad_signature", 0)])
        not_a_stream = stereocast.Decoder()
        not_a_stream.read_file(os.path.join(SOURCE, "README.md"))
        with self.assertRaisesRegex(stereocast.Error, "^corrupt_stream: .*README.md"):
            not_a_stream.next_unit()
        with self.assertRaisesRegex(stereocast.Error, "^io_error"):
            stereocast.Decoder().read_file(self.s.dir)  # a directory
        good = stereocast.Decoder()
        good.push(self.s.encode())
        good.close()
        self.assertTrue(good.next_unit())
        with self.assertRaisesRegex(stereocast.Error, "set_display"):
            good.render_eyes([0, 0, 0.6])
        good.set_display(os.path.join(SOURCE, "samples/displays/desktop_preview.json"))
        with self.assertRaisesRegex(stereocast.Error, "^eye_behind_screen"):
            good.render_eyes([0, 0, -0.5])
        with self.assertRaisesRegex(stereocast.Error, "rotation"):
            good.render_eyes([0, 0, 0.6], np.diag([1.0, 1.0, 2.0]))


if __name__ == "__main__":
    unittest.main()
