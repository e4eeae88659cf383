"""stereocast from Python: encode a synthetic pair with its exact δ, read the stream back, and
synthesise the view half-way between the two cameras and both eyes of a head in front of a
desktop monitor. Writes halfway.png, left_eye.png and right_eye.png to the current folder.

Run from a build:  PYTHONPATH=build/python python3 python/examples/encode_and_view.py
"""
import numpy as np
import stereocast

W, H = 320, 240  # the default cameras: f = W, centres (0, 0, 0) and (1, 0, 0), looking along +z


def render_pair_camera(cx):
    """The camera at (cx, 0, 0) looking at a square at depth 3 before a wall at depth 8."""
    x, y = np.meshgrid(np.arange(W) - (W - 1) / 2, np.arange(H) - (H - 1) / 2)
    depth = np.full((H, W), 8.0)
    X, Y = cx + 3.0 * x / W, 3.0 * y / W  # where each ray meets the plane z = 3
    square = (abs(X) < 0.6) & (abs(Y) < 0.5)
    depth[square] = 3.0
    X, Y = cx + depth * x / W, depth * y / W  # the surface point each pixel sees
    rgb = np.stack([128 + 100 * np.sin(9 * X) * np.cos(7 * Y),
                    128 + 100 * np.cos(5 * X + 3 * square),
                    128 + 100 * np.sin(11 * Y + 2 * square)], axis=-1)
    # δ = 1/Z for the default cameras (P = K⁻¹, spec/conventions.md).
    return rgb.round().astype(np.uint8), (1 / depth).astype(np.float32)


left, delta_left = render_pair_camera(0.0)
right, delta_right = render_pair_camera(1.0)
data = stereocast.encode(left, right, delta_left=delta_left, delta_right=delta_right)

stream = stereocast.read_stream(data)
for view in stream.units[0].views:
    print(view.name, view.texture.shape, view.delta.dtype, "C =", view.C)

decoder = stereocast.Decoder()
decoder.push(data)
decoder.close()
assert decoder.next_unit()
halfway = decoder.render(stereocast.View.pinhole(W, H, W, [0.5, 0, 0]))
stereocast.write_image("halfway.png", halfway)

# Both eyes of a head 60 cm in front of the middle of a 960x540 monitor preview.
decoder.set_display('''{"screen": {"origin": [-0.26536, 0.14936, 0], "right": [1, 0, 0],
  "down": [0, -1, 0], "size_m": [0.531, 0.299], "resolution": [960, 540]}}''')
left_eye, right_eye = decoder.render_eyes([0.02, 0, 0.6])
stereocast.write_image("left_eye.png", left_eye)
stereocast.write_image("right_eye.png", right_eye)
print("halfway.png", halfway.shape, "eyes", left_eye.shape, right_eye.shape)
