"""Shared by the python.* tests: the build's tools, and scratch data they make."""
import json
import os
import subprocess
import tempfile

import stereocast

BUILD = os.environ["STEREOCAST_BUILD_DIR"]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def tool(*args):
    """Runs a stereocast tool of the build (path relative to it); returns its exit code."""
    return subprocess.run([os.path.join(BUILD, args[0]), *args[1:]], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE).returncode


class Scratch:
    """A temporary folder holding a synthetic pair with exact δ from stereocast-synth."""

    def __init__(self, scene="occluders", size="160x120"):
        self._dir = tempfile.TemporaryDirectory()
        self.dir = self._dir.name
        self.pair = os.path.join(self.dir, "pair")
        assert tool("samples/stereocast-synth", "pair", "--scene", scene, "--size", size,
                    "-o", self.pair) == 0
        self.left = stereocast.read_image(self.path("pair/left.png"))
        self.right = stereocast.read_image(self.path("pair/right.png"))
        self.delta_left = stereocast.read_delta(self.path("pair/left_delta.exr"))
        self.delta_right = stereocast.read_delta(self.path("pair/right_delta.exr"))
        self.rig = self.path("pair/rig.json")
        with open(self.rig) as f:
            self.rig_cameras = json.load(f)["cameras"]

    def path(self, name):
        return os.path.join(self.dir, name)

    def encode(self, **options):
        return stereocast.encode(self.left, self.right, rig=self.rig, delta_left=self.delta_left,
                                 delta_right=self.delta_right, **options)

    def write(self, name, data):
        with open(self.path(name), "wb") as f:
            f.write(data)
        return self.path(name)

    def close(self):
        self._dir.cleanup()
